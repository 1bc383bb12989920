# Tests of cyclik::planners (OMPL adapters). They use the main demo's scene, found through
# CYCLIK_DEMO_DATA_DIR like the models through CYCLIK_MODELS_DIR.
cyclik_add_test(cyclik_planners_test
  SOURCES
    state_space_test.cpp
    goal_sampler_test.cpp
    planning_test.cpp
    motion_plan_request_test.cpp
    planning_goals_test.cpp
    path_simplifier_test.cpp
    whole_robot_planning_test.cpp
  LIBRARIES cyclik::planners)
target_compile_definitions(cyclik_planners_test PRIVATE
  CYCLIK_DEMO_DATA_DIR="${PROJECT_SOURCE_DIR}/demos/data")
cyclik_add_test(cyclik_constraint_test
  SOURCES constraint_test.cpp
  LIBRARIES cyclik::planners)
cyclik_add_test(cyclik_sphere_planning_test
  SOURCES sphere_tier_test.cpp
  LIBRARIES cyclik::planners)
target_compile_definitions(cyclik_sphere_planning_test PRIVATE
  CYCLIK_DEMO_DATA_DIR="${PROJECT_SOURCE_DIR}/demos/data"
  CYCLIK_COLLISION_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/collision/data")
