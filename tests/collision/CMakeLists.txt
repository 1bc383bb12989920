# Tests of cyclik::collision (the URDF geometry reader it builds on: tests/urdf).
cyclik_add_test(cyclik_collision_test
  SOURCES
    acm_test.cpp
    closed_chain_collision_test.cpp
    collision_free_ik_test.cpp
    mesh_test.cpp
    moveit_scene_test.cpp
    query_test.cpp
    robot_loader_test.cpp
    robots_test.cpp
    scene_test.cpp
    sphere_check_test.cpp
    sphere_cover_test.cpp
    sphere_mbm_test.cpp
    sphere_motion_test.cpp
    urdf_collision_model_test.cpp
    whole_robot_test.cpp
  LIBRARIES cyclik::collision cyclik::urdf tinyxml::tinyxml)
# Its own executable: it interposes the C allocator to count allocations.
cyclik_add_test(cyclik_collision_no_allocation_test
  SOURCES no_allocation_test.cpp
  LIBRARIES cyclik::collision cyclik::urdf)
