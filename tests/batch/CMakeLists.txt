# Tests of cyclik::batch's reachability map: the job (bound, orientations, closure, chunk
# independence, arguments) and its file (HDF5 round trip, identical bytes, refused files, PNG).
enable_language(C)  # FindHDF5 checks its C compiler wrapper with a C test program
find_package(HDF5 REQUIRED COMPONENTS C)
cyclik_add_test(cyclik_batch_reach_test
  SOURCES reach_job_test.cpp reach_file_test.cpp
  LIBRARIES cyclik::batch cyclik::collision cyclik::urdf ${HDF5_C_LIBRARIES})
target_include_directories(cyclik_batch_reach_test PRIVATE ${HDF5_C_INCLUDE_DIRS})

# `cyclik batch reach` through the runner (H7's run_batch_test.py, defined in this file's runner
# part): the same map on 1 and 3 threads and on 1 and 2 ranks, killed and resumed, another job's
# store and foreign files refused (16 s here).
if(COMMAND cyclik_add_batch_run_test AND TARGET cyclik_tool)
  cyclik_add_batch_run_test(cyclik_batch_reach_runs OTHER "--seed 2"
    COMMAND $<TARGET_FILE:cyclik_tool> batch reach
      ${PROJECT_SOURCE_DIR}/models/third_party/ur5/ur5.urdf --tip tool0 --resolution 0.1
      --directions 6)
endif()
