# cyclik::batch: jobs cut into chunks (reachability maps, planning problem sets), the store of
# chunk results that makes a run resumable, the thread runner, and the HDF5 output (HDF5 from
# Debian, private). MPI stays out of the library: the `cyclik batch` tool runs jobs on ranks.
# Built with the planners (the plan job needs them); zlib (CRC-32 of the chunk files and input
# digests), HDF5, libpng and nlohmann-json private.
enable_language(C)  # FindHDF5 checks its C compiler wrapper with a C test program
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PNG REQUIRED)

cyclik_library(batch
  # shared: the little-endian chunk encoding, CRC-32 and file digests, seeds (byte_codec.hpp)
  byte_codec.cpp
  # runner
  chunk_store.cpp
  runner.cpp
  # reach: the reachability map (reach_job.hpp, reach_map.hpp)
  reach_bound.cpp
  reach_chunk.cpp
  reach_file.cpp
  reach_job.cpp
  reach_png.cpp
  # plan: `cyclik batch plan`, the planning dataset job (plan_batch.hpp)
  plan_problems.cpp
  plan_job.cpp
)
target_link_libraries(cyclik_batch PUBLIC cyclik::planners Threads::Threads
  PRIVATE ${HDF5_C_LIBRARIES} PNG::PNG ZLIB::ZLIB nlohmann_json::nlohmann_json)
target_include_directories(cyclik_batch PRIVATE ${HDF5_C_INCLUDE_DIRS})
# The library version recorded in the jobs' fingerprints.
target_compile_definitions(cyclik_batch PRIVATE ${HDF5_C_DEFINITIONS}
  CYCLIK_VERSION="${PROJECT_VERSION}")
