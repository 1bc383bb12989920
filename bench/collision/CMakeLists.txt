# The collision benchmark and the collision-free IK check of issue 5 (both on the Franka Panda
# of ../shared/robots; they exit with a message when it is absent).
get_filename_component(_cyclik_shared_robots "${PROJECT_SOURCE_DIR}/../shared/robots" ABSOLUTE)

add_executable(collision_bench collision_bench.cpp)
target_link_libraries(collision_bench PRIVATE cyclik::collision benchmark::benchmark cyclik_warnings)

add_executable(collision_free_ik_check collision_free_ik_check.cpp)
target_link_libraries(collision_free_ik_check PRIVATE cyclik::collision cyclik_warnings)

foreach(_target collision_bench collision_free_ik_check)
  target_include_directories(${_target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/collision)
  target_compile_definitions(${_target} PRIVATE
    CYCLIK_SHARED_ROBOTS_DIR="${_cyclik_shared_robots}")
endforeach()
