# cyclik::planners: the OMPL 1.5.2 adapters (joint state space, validity checker, Cartesian goal
# samplers, setup helper, constraints). The only component that includes OMPL headers; it keeps
# them in its own include directory, planners/include.
cyclik_library(planners
  src/joint_state_space.cpp
  src/state_validity_checker.cpp
  src/certified_motion_validator.cpp
  src/goal_sampler.cpp
  src/planning_setup.cpp
  src/constraints.cpp
  src/motion_plan_request.cpp
  src/multi_goal_rrt_connect.cpp
  src/path_simplifier.cpp
  src/path_check.cpp
  src/plan_statistics.cpp
)
target_include_directories(cyclik_planners PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cyclik_planners PUBLIC cyclik::collision cyclik::urdf ompl::ompl Threads::Threads
  PRIVATE yaml-cpp)
# src/yaml: the YAML reading shared with cyclik::collision (MotionPlanRequest, header-only).
target_include_directories(cyclik_planners PRIVATE ${PROJECT_SOURCE_DIR}/src/yaml)
install(DIRECTORY include/cyclik DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# For demos/CMakeLists.txt: a demo program NAME.cpp on cyclik::planners.
function(cyclik_add_planners_demo name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE cyclik::planners cyclik_warnings)
endfunction()
