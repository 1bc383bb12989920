# The paper's experiment (Table III, Figs. 4-6): a library shared by the program and its test.
if(CYCLIK_BUILD_PAPER_EXPERIMENT)
  add_library(cyclik_paper_experiment STATIC paper/experiment.cpp)
  target_include_directories(cyclik_paper_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/paper)
  target_link_libraries(cyclik_paper_experiment PUBLIC cyclik::kinematics PRIVATE cyclik_warnings)
  find_package(Threads REQUIRED)
  target_link_libraries(cyclik_paper_experiment PUBLIC Threads::Threads)

  add_executable(paper_experiment paper/paper_experiment.cpp)
  target_link_libraries(paper_experiment PRIVATE cyclik_paper_experiment cyclik::urdf cyclik_warnings)
  target_compile_definitions(paper_experiment PRIVATE CYCLIK_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
endif()
if(NOT CYCLIK_BUILD_BENCHMARKS)
  return()
endif()

# Google Benchmark programs.
find_package(benchmark REQUIRED)
add_executable(kinematics_bench kinematics_bench.cpp)
target_link_libraries(kinematics_bench PRIVATE cyclik::urdf benchmark::benchmark cyclik_warnings)
target_compile_definitions(kinematics_bench PRIVATE CYCLIK_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

# The peer comparison against Orocos KDL (Debian's liborocos-kdl-dev, for this program only).
find_package(orocos_kdl QUIET)
if(orocos_kdl_FOUND)
  add_executable(ik_compare ik_compare.cpp)
  target_include_directories(ik_compare SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(ik_compare PRIVATE cyclik::urdf ${orocos_kdl_LIBRARIES} cyclik_warnings)
  target_compile_definitions(ik_compare PRIVATE CYCLIK_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
    CYCLIK_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/models/third_party")
else()
  message(STATUS "cyclik: Orocos KDL not found, ik_compare is not built (apt install liborocos-kdl-dev)")
endif()

if(CYCLIK_BUILD_COLLISION)
  add_subdirectory(collision)
endif()
if(CYCLIK_BUILD_PLANNERS)
  add_subdirectory(planners)
endif()
if(TARGET cyclik::batch)
  add_subdirectory(batch)
endif()
