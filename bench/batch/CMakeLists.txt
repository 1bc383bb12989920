# The reachability map's throughput on threads (chunks/s, solves/s, rejected fraction) and its
# projected time for a full map.
find_package(Threads REQUIRED)
add_executable(reach_bench reach_bench.cpp)
target_link_libraries(reach_bench PRIVATE cyclik::batch Threads::Threads cyclik_warnings)
target_compile_definitions(reach_bench PRIVATE
  CYCLIK_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/models/third_party")
