cmake_minimum_required(VERSION 3.21)  # PROJECT_IS_TOP_LEVEL
project(cyclik VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Cyclic coordinate descent inverse kinematics for motion planning")

# Tests, demos and benchmarks are built by default only when cyclik is the top-level project, not
# when it is added to another one with add_subdirectory() or FetchContent.
option(CYCLIK_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(CYCLIK_BUILD_DEMOS "Build the demos" ${PROJECT_IS_TOP_LEVEL})
option(CYCLIK_BUILD_TOOLS "Build the cyclik command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(CYCLIK_BUILD_BENCHMARKS "Build the benchmark and comparison programs" ${PROJECT_IS_TOP_LEVEL})
option(CYCLIK_BUILD_PAPER_EXPERIMENT "Build the paper's experiment (bench/paper) and its test"
       ${CYCLIK_BUILD_TESTS})
option(CYCLIK_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(CYCLIK_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang only)" OFF)
# The standard BUILD_SHARED_LIBS chooses shared or static libraries; shared unless set when
# cyclik is the top-level project, the parent project's choice otherwise.
if(PROJECT_IS_TOP_LEVEL)
  option(BUILD_SHARED_LIBS "Build shared libraries (OFF: static)" ON)
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(cyclikDependencies)
include(cyclikWarnings)
include(cyclikFuzzing)
include(cyclikPython)

add_subdirectory(src)
if(CYCLIK_BUILD_PLANNERS)
  add_subdirectory(planners)  # cyclik::planners, the OMPL adapters (their own include/ and src/)
  add_subdirectory(src/batch)  # cyclik::batch, jobs in chunks (reachability maps, plan sets)
endif()
if(CYCLIK_BUILD_BENCHMARKS OR CYCLIK_BUILD_PAPER_EXPERIMENT)
  add_subdirectory(bench)
endif()

if(CYCLIK_BUILD_DEMOS)
  add_subdirectory(demos)
endif()
if(CYCLIK_BUILD_TESTS)
  enable_testing()
endif()
if(CYCLIK_BUILD_PLANNERS)
  add_subdirectory(viewer)  # the path viewer page of `cyclik view` and the Python module
  add_subdirectory(python)  # the Python module cyclik (pybind11), when found
endif()
if(CYCLIK_BUILD_TOOLS)
  add_subdirectory(tools/cyclik)
endif()
if(CYCLIK_BUILD_TESTS)
  add_subdirectory(tests)
  if(TARGET cyclik_tool)
    add_subdirectory(viewer/tests)  # the page writer, and `cyclik view`'s page in Chromium
  endif()
endif()
if(CYCLIK_BUILD_COLLISION AND (CYCLIK_BUILD_TESTS OR CYCLIK_BUILD_FUZZERS))
  add_subdirectory(fuzz)  # the fuzz targets; with the tests, the replay of their inputs
endif()

# Package: find_package(cyclik [COMPONENTS kinematics urdf]) from an install tree.
include(CMakePackageConfigHelpers)
set(CYCLIK_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cyclik)
install(EXPORT cyclikTargets NAMESPACE cyclik:: DESTINATION ${CYCLIK_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/cyclikConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cyclikConfig.cmake INSTALL_DESTINATION ${CYCLIK_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cyclikConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cyclikConfig.cmake ${PROJECT_BINARY_DIR}/cyclikConfigVersion.cmake
  cmake/cyclikImportedTargets.cmake DESTINATION ${CYCLIK_INSTALL_CMAKEDIR})
install(DIRECTORY include/cyclik DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
