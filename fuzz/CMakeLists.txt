# Fuzzing (fuzz/README.md). The entry points are one library; with CYCLIK_BUILD_FUZZERS each
# target is a libFuzzer program, and in every test build ctest runs each file of the seed
# corpus (fuzz/corpus/<target>) and of the regression inputs (fuzz/regressions/<target>)
# through the same entry point: success or cyclik::Error, no crash, no hang.
set(_cyclik_fuzz_targets urdf_model urdf_geometry scene mesh srdf moveit_scene
    motion_plan_request)

add_library(cyclik_fuzz_entry_points STATIC entry_points.cpp)
target_link_libraries(cyclik_fuzz_entry_points PUBLIC cyclik::collision cyclik::urdf PRIVATE cyclik_warnings)
target_include_directories(cyclik_fuzz_entry_points PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/scratch_dir.hpp
target_compile_definitions(cyclik_fuzz_entry_points
  PRIVATE CYCLIK_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests"
          CYCLIK_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/models/third_party")
# The MotionPlanRequest reader is cyclik::planners' (OMPL). Without that library (scripts/fuzz
# configures with CYCLIK_BUILD_PLANNERS=OFF, to keep the fuzz build small) its one source, which
# uses no OMPL, is compiled here.
if(TARGET cyclik::planners)
  target_link_libraries(cyclik_fuzz_entry_points PUBLIC cyclik::planners)
else()
  target_sources(cyclik_fuzz_entry_points
    PRIVATE ${PROJECT_SOURCE_DIR}/planners/src/motion_plan_request.cpp)
  target_include_directories(cyclik_fuzz_entry_points PUBLIC ${PROJECT_SOURCE_DIR}/planners/include
    PRIVATE ${PROJECT_SOURCE_DIR}/src/yaml)
  target_link_libraries(cyclik_fuzz_entry_points PRIVATE yaml-cpp)
endif()

if(CYCLIK_BUILD_FUZZERS)
  foreach(_target ${_cyclik_fuzz_targets})
    add_executable(fuzz_${_target} fuzzer.cpp)
    target_link_libraries(fuzz_${_target} PRIVATE cyclik_fuzz_entry_points cyclik_warnings)
    target_compile_definitions(fuzz_${_target} PRIVATE CYCLIK_FUZZ_TARGET="${_target}")
    target_link_options(fuzz_${_target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(CYCLIK_BUILD_TESTS)
  add_executable(cyclik_fuzz_replay replay.cpp)
  target_link_libraries(cyclik_fuzz_replay PRIVATE cyclik_fuzz_entry_points cyclik_warnings)
  foreach(_target ${_cyclik_fuzz_targets})
    foreach(_kind corpus regressions)
      file(GLOB _inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${_kind}/${_target}/*)
      foreach(_input ${_inputs})
        get_filename_component(_name ${_input} NAME)
        add_test(NAME fuzz.${_target}.${_kind}.${_name}
                 COMMAND cyclik_fuzz_replay ${_target} ${_input})
        # Each input must end within seconds; the timeout only stops a hang.
        set_tests_properties(fuzz.${_target}.${_kind}.${_name} PROPERTIES TIMEOUT 60 LABELS fuzz)
      endforeach()
    endforeach()
  endforeach()
endif()
