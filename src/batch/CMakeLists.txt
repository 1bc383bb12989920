# cyclik::batch: jobs cut into chunks (reachability maps, planning problem sets), the store of
# chunk results that makes a run resumable, the thread runner, and the HDF5 output (HDF5 from
# Debian, private). MPI stays out of the library: the `cyclik batch` tool runs jobs on ranks.
enable_language(C)  # FindHDF5 checks its C compiler wrapper with a C test program
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)

cyclik_library(batch
  # runner
  # reach: the reachability map (reach_job.hpp, reach_map.hpp)
  reach_bound.cpp
  reach_chunk.cpp
  reach_file.cpp
  reach_job.cpp
  reach_png.cpp
  # plan
)
target_link_libraries(cyclik_batch
  PUBLIC cyclik::collision cyclik::urdf
  PRIVATE ${HDF5_C_LIBRARIES} PNG::PNG ZLIB::ZLIB)
target_include_directories(cyclik_batch PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(cyclik_batch PRIVATE ${HDF5_C_DEFINITIONS}
  CYCLIK_VERSION="${PROJECT_VERSION}")
