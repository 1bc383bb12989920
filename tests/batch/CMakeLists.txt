# Tests of cyclik::batch's reachability map: the job (bound, orientations, closure, chunk
# independence, arguments) and its file (HDF5 round trip, identical bytes, refused files, PNG).
enable_language(C)  # FindHDF5 checks its C compiler wrapper with a C test program
find_package(HDF5 REQUIRED COMPONENTS C)
cyclik_add_test(cyclik_batch_reach_test
  SOURCES reach_job_test.cpp reach_file_test.cpp
  LIBRARIES cyclik::batch cyclik::collision cyclik::urdf ${HDF5_C_LIBRARIES})
target_include_directories(cyclik_batch_reach_test PRIVATE ${HDF5_C_INCLUDE_DIRS})
