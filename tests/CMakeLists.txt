find_package(GTest REQUIRED)
include(GoogleTest)

# Models and data are found through compile definitions, never the working directory. The
# third-party robots (models/third_party) are in the repository: no test skips for want of them.
set(_cyclik_test_definitions
  CYCLIK_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  CYCLIK_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/models/third_party"
  CYCLIK_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

set(_cyclik_tests_dir ${CMAKE_CURRENT_SOURCE_DIR})
function(cyclik_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gmock GTest::gtest_main
                        cyclik_warnings)
  target_include_directories(${name} PRIVATE ${_cyclik_tests_dir} ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ${_cyclik_test_definitions})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

cyclik_add_test(cyclik_kinematics_test
  SOURCES kinematics/kinematics_test.cpp kinematics/ik_test.cpp kinematics/solver_test.cpp
  LIBRARIES cyclik::kinematics)
cyclik_add_test(cyclik_no_allocation_test
  SOURCES kinematics/no_allocation_test.cpp
  LIBRARIES cyclik::kinematics)
cyclik_add_test(cyclik_urdf_test
  SOURCES urdf/urdf_loader_test.cpp urdf/urdf_ik_test.cpp urdf/urdf_geometry_test.cpp
    urdf/srdf_test.cpp
  LIBRARIES cyclik::urdf console_bridge::console_bridge)

# The public headers name no internal type and include neither FCL nor (outside the planners'
# OMPL adapters) OMPL: check_public_headers.cmake, with its allow-list.
add_test(NAME cyclik_public_headers
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_public_headers.cmake)

# The installed package works for a consumer: install this build into a scratch prefix, then
# configure, build and run tests/cmake_export against it with find_package(cyclik), each
# consumer without LD_LIBRARY_PATH.
add_test(NAME cyclik_cmake_export
  COMMAND ${CMAKE_COMMAND} -DCYCLIK_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cmake_export
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_export/run_consumer.cmake)
set_tests_properties(cyclik_cmake_export PROPERTIES TIMEOUT 300)

if(CYCLIK_BUILD_PAPER_EXPERIMENT)
  cyclik_add_test(cyclik_paper_experiment_test
    SOURCES paper/paper_experiment_test.cpp
    LIBRARIES cyclik_paper_experiment cyclik::urdf)
endif()

if(CYCLIK_BUILD_COLLISION)
  add_subdirectory(collision)
endif()
if(CYCLIK_BUILD_PLANNERS)
  add_subdirectory(planners)
  add_subdirectory(batch)
endif()
add_subdirectory(demos)  # each demo run once
if(TARGET cyclik_tool)
  add_subdirectory(tools)
endif()
