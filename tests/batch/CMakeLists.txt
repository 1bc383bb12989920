# Tests of cyclik::batch.
# plan: the planning dataset job (`cyclik batch plan`) on MBM problems (the vendored tarball,
# unpacked by tests/support/mbm_problems.hpp) and on JSON lists; paths re-read with the viewer's
# reader, as `cyclik view --path` reads them; planners::PathChecker on paths it must refuse.
cyclik_add_test(cyclik_batch_plan_test
  SOURCES plan_job_test.cpp plan_list_test.cpp plan_check_test.cpp
  LIBRARIES cyclik::batch cyclik_viewer)
target_compile_definitions(cyclik_batch_plan_test PRIVATE
  CYCLIK_MBM_DIR="${PROJECT_SOURCE_DIR}/models/third_party/mbm_panda")

# `cyclik batch plan` through the tool (plan_tool_test.py): threads 1 and 2 and 2 MPI ranks give
# the same deterministic columns and paths, a resume from kept chunks the same bytes, bad input
# named. Registered once the tool has its runner (cyclik_tool_batch, tools/cyclik/batch.cpp).
if(TARGET cyclik_tool_batch)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND)
    set(_plan_mpi)
    if(CYCLIK_BATCH_MPI)
      set(_plan_mpi --mpiexec ${MPIEXEC_EXECUTABLE})
    endif()
    add_test(NAME cyclik_batch_plan_tool COMMAND ${Python3_EXECUTABLE}
      ${CMAKE_CURRENT_SOURCE_DIR}/plan_tool_test.py --cyclik $<TARGET_FILE:cyclik_tool>
      --mbm-dir ${PROJECT_SOURCE_DIR}/models/third_party/mbm_panda
      --workdir ${CMAKE_CURRENT_BINARY_DIR}/cyclik_batch_plan_tool ${_plan_mpi})
    # mpirun refuses to start as root without these (containers, CI).
    set_tests_properties(cyclik_batch_plan_tool PROPERTIES TIMEOUT 120
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endif()
endif()
