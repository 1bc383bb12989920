# cyclik::batch: jobs cut into chunks (reachability maps, planning problem sets), the store of
# chunk results that makes a run resumable, the thread runner, and the HDF5 output (HDF5 from
# Debian, private). MPI stays out of the library: the `cyclik batch` tool runs jobs on ranks.
# Built with the planners (the plan job needs them); zlib (CRC-32 of the chunk files) private.
cyclik_library(batch
  # runner
  chunk_store.cpp
  runner.cpp
  # reach
  # plan: `cyclik batch plan`, the planning dataset job (plan_batch.hpp)
  plan_problems.cpp
  plan_job.cpp
)
target_link_libraries(cyclik_batch PUBLIC cyclik::planners Threads::Threads
  PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json)
# The library version recorded in the jobs' fingerprints.
target_compile_definitions(cyclik_batch PRIVATE CYCLIK_VERSION="${PROJECT_VERSION}")
