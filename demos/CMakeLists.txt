# Numbered single-feature programs; CI runs each of them.
add_executable(01_ik_cartesian_goal 01_ik_cartesian_goal.cpp)
target_link_libraries(01_ik_cartesian_goal PRIVATE cyclik::urdf cyclik_warnings)
if(CYCLIK_BUILD_COLLISION)
  cyclik_add_collision_demo(02_collision_check)
endif()
