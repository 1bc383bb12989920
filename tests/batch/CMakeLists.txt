# Tests of cyclik::batch: the chunk store and the thread runner on a toy job (toy_job.hpp).
cyclik_add_test(cyclik_batch_test
  SOURCES chunk_store_test.cpp runner_test.cpp
  LIBRARIES cyclik::batch)

# The `cyclik batch` runner as the tool runs it (tools/cyclik/batch*.cpp): the toy job in a
# program of its own, driven by run_batch_test.py, which is generic over the command line.
if(TARGET cyclik_tool_batch)
  add_executable(cyclik_batch_toy toy_batch.cpp)
  target_link_libraries(cyclik_batch_toy PRIVATE cyclik_tool_batch cyclik_warnings)
  target_include_directories(cyclik_batch_toy PRIVATE ${_cyclik_tests_dir})
endif()

# cyclik_add_batch_run_test(NAME [SLOW "ARGS"] OTHER "ARGS" [FAILING "ARGS"] COMMAND ...):
# run_batch_test.py on a job's command line (without --out): the same output on 1 and 3 threads
# and, when the tool has its MPI runner, 1 and 2 ranks (mpirun --oversubscribe); killed and
# resumed; another job's
# store refused; a corrupt chunk recomputed; a foreign file refused; a bad option and (FAILING:
# arguments that make a worker throw) a failing worker end all ranks with one message. SLOW:
# arguments that slow the run that is killed without changing the job (its fingerprint; without
# them the job must be big enough to be killed after 3 chunks); OTHER: arguments that make
# another job. The reachability map is one line, e.g.
#   cyclik_add_batch_run_test(cyclik_batch_reach_runs OTHER "--seed 2"
#     COMMAND $<TARGET_FILE:cyclik_tool> batch reach ${PROJECT_SOURCE_DIR}/models/f200i.urdf ...)
find_package(Python3 COMPONENTS Interpreter QUIET)
function(cyclik_add_batch_run_test name)
  cmake_parse_arguments(ARG "" "SLOW;OTHER;FAILING" "COMMAND" ${ARGN})
  if(NOT Python3_Interpreter_FOUND)
    message(STATUS "cyclik: ${name} is not registered: no Python 3 interpreter (python3)")
    return()
  endif()
  set(mpi)
  if(CYCLIK_BATCH_MPI)
    set(mpi --mpiexec ${MPIEXEC_EXECUTABLE})
  endif()
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_batch_test.py
    --workdir ${CMAKE_CURRENT_BINARY_DIR}/${name} ${mpi} "--slow=${ARG_SLOW}" "--other=${ARG_OTHER}"
    "--failing=${ARG_FAILING}"
    -- ${ARG_COMMAND})
  # mpirun refuses to start as root without these (containers, CI).
  set_tests_properties(${name} PROPERTIES TIMEOUT 120
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endfunction()

if(TARGET cyclik_batch_toy)
  cyclik_add_batch_run_test(cyclik_batch_toy_runs SLOW "--sleep-ms 40" OTHER "--seed 2"
    FAILING "--fail-at 30"
    COMMAND $<TARGET_FILE:cyclik_batch_toy> toy --chunks 60 --items 30 --cost 3000)
endif()

# --dry-run: the plan for a hostfile (its slots, the bytes sent, the model's efficiency), and a
# mistake in a hostfile named with its file and line (exit 1).
if(TARGET cyclik_batch_toy)
  set(_data ${CMAKE_CURRENT_SOURCE_DIR}/data)
  add_test(NAME cyclik_batch_dry_run COMMAND sh -c
    "out=$(\"$0\" toy --chunks 500 --out \"$1/dry\" --dry-run --hostfile \"$2/hostfile\" 2>&1);
     rc=$?; printf '%s\\n' \"$out\"; [ $rc -eq 0 ] && [ ! -e \"$1/dry\" ] &&
     printf '%s' \"$out\" | grep -q '3 hosts, 64 slots' &&
     printf '%s' \"$out\" | grep -q -- '->   64 ranks: efficiency' &&
     printf '%s' \"$out\" | grep -q 'the request 8 B'"
    $<TARGET_FILE:cyclik_batch_toy> ${CMAKE_CURRENT_BINARY_DIR} ${_data})
  add_test(NAME cyclik_batch_bad_hostfile COMMAND sh -c
    "out=$(\"$0\" toy --out \"$1/dry\" --dry-run --hostfile \"$2/bad_hostfile\" 2>&1); rc=$?;
     printf '%s\\n' \"$out\"; [ $rc -eq 1 ] &&
     printf '%s' \"$out\" | grep -q \"bad_hostfile: line 2: 'slots=many'\""
    $<TARGET_FILE:cyclik_batch_toy> ${CMAKE_CURRENT_BINARY_DIR} ${_data})
endif()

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

# reach: tests of cyclik::batch's reachability map: the job (bound, orientations, closure, chunk
# independence, arguments) and its file (HDF5 round trip, identical bytes, refused files, PNG).
enable_language(C)  # FindHDF5 checks its C compiler wrapper with a C test program
find_package(HDF5 REQUIRED COMPONENTS C)
cyclik_add_test(cyclik_batch_reach_test
  SOURCES reach_job_test.cpp reach_file_test.cpp
  LIBRARIES cyclik::batch cyclik::collision cyclik::urdf ${HDF5_C_LIBRARIES})
target_include_directories(cyclik_batch_reach_test PRIVATE ${HDF5_C_INCLUDE_DIRS})

# `cyclik batch reach` through the runner (run_batch_test.py, defined in this file's runner
# part): the same map on 1 and 3 threads and on 1 and 2 ranks, killed and resumed, another job's
# store and foreign files refused (16 s here).
if(COMMAND cyclik_add_batch_run_test AND TARGET cyclik_tool)
  cyclik_add_batch_run_test(cyclik_batch_reach_runs OTHER "--seed 2"
    COMMAND $<TARGET_FILE:cyclik_tool> batch reach
      ${PROJECT_SOURCE_DIR}/models/third_party/ur5/ur5.urdf --tip tool0 --resolution 0.1
      --directions 6)
endif()
