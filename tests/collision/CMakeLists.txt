# Tests of cyclik::collision (and of the URDF geometry reader of cyclik::urdf it builds on).
cyclik_add_test(cyclik_collision_test
  SOURCES
    acm_test.cpp
    closed_chain_collision_test.cpp
    collision_free_ik_test.cpp
    mesh_test.cpp
    query_test.cpp
    robots_test.cpp
    scene_test.cpp
    urdf_geometry_test.cpp
  LIBRARIES cyclik::collision)
# Its own executable: it interposes the C allocator to count allocations.
cyclik_add_test(cyclik_collision_no_allocation_test
  SOURCES no_allocation_test.cpp
  LIBRARIES cyclik::collision)
