# cyclik::batch: jobs cut into chunks (reachability maps, planning problem sets), the store of
# chunk results that makes a run resumable, the thread runner, and the HDF5 output (HDF5 from
# Debian, private). MPI stays out of the library: the `cyclik batch` tool runs jobs on ranks.
