#pragma once

/// Runs a Job on a pool of threads in this process: each thread with its own worker pulls the
/// next chunk not yet in the store (in index order, one at a time: a slow chunk does not hold
/// the others), keeps its result in the ChunkStore OUT.chunks/ as it completes, then the job
/// assembles its output from the store in index order and the store is removed. The `cyclik
/// batch` tool runs the same jobs on MPI ranks with the same store (and the pieces below).

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cyclik/batch/chunk_store.hpp"
#include "cyclik/batch/job.hpp"

namespace cyclik::batch {

struct RunSummary;

struct RunOptions {
  int threads = 0;           ///< worker threads (0: one per core)
  bool resume = false;       ///< keep the results of OUT.chunks/, compute the rest
  bool keep_chunks = false;  ///< keep OUT.chunks/ after the output is written
  /// Called (from the thread that completed it, under a lock: keep it short) after each chunk
  /// computed, with the run's figures so far (compute_seconds not yet set).
  std::function<void(const RunSummary& so_far)> progress;
};

/// What a run did.
struct RunSummary {
  std::int64_t chunks = 0;           ///< the job's chunks
  std::int64_t chunks_computed = 0;  ///< computed in this run
  std::int64_t chunks_resumed = 0;   ///< found in the store (--resume)
  std::int64_t work_computed = 0;    ///< work items (Job::workUnit()) of the chunks computed
  double compute_seconds = 0;        ///< wall time computing the chunks
  double assemble_seconds = 0;       ///< wall time writing the output
  int workers = 0;                   ///< threads (or ranks x threads) that computed
  std::vector<std::string> warnings; ///< chunk files recomputed, a resume with nothing to resume
  /// Work items per second of computing (0 when nothing was computed).
  double throughput() const {
    return compute_seconds > 0 ? static_cast<double>(work_computed) / compute_seconds : 0.0;
  }
};

/// Computes the chunks of `job` missing from OUT.chunks/ on `options.threads` threads and
/// writes the output `out`. The first error of a worker (or of the store) stops the run: the
/// other threads finish the chunk they are on, take no other, and the error is rethrown.
/// @throws cyclik::Error from the store (an earlier run's store without --resume, a store of
/// another job, a chunk file that cannot be written), the job, or its workers.
RunSummary runWithThreads(const Job& job, const std::string& out, const RunOptions& options);

/// The pieces a runner shares (the thread runner above, the tool's MPI runner).
/// OUT.chunks/ for a run of `job`: a new store, or with `resume` the store as it was left
/// (ChunkStore::resume, its warnings into `summary`).
ChunkStore openStore(const Job& job, const std::string& out, bool resume, RunSummary* summary);

/// Writes the output from a store holding every chunk (job.assemble(), each chunk checked
/// as it is read), then removes the store unless `keep_chunks`; the time into `summary`.
void assembleOutput(const Job& job, ChunkStore& store, const std::string& out, bool keep_chunks,
                    RunSummary* summary);

/// Writes chunk results into a store on a thread of its own, so that the threads computing them
/// (or rank 0's coordinating thread) do not wait for the disk (each file is fsync'd). At most
/// `capacity` results wait; put() blocks while that many do.
class StoreWriter {
 public:
  explicit StoreWriter(ChunkStore& store, std::size_t capacity = 64);
  /// Stops after the results queued are written (errors then are dropped: call finish()).
  ~StoreWriter();
  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  /// Queues chunk `index`'s result. @throws the error of an earlier write (cyclik::Error
  /// naming the file), so that the run stops.
  void put(std::int64_t index, ChunkBytes bytes);
  /// Waits until every result queued is written. @throws the first write error.
  void finish();

 private:
  void run();
  ChunkStore& store_;
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<std::int64_t, ChunkBytes>> queue_;
  bool writing_ = false, closing_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

/// A one-line account of a run: chunks computed and resumed, work items, seconds, throughput.
std::string describe(const RunSummary& summary, const std::string& work_unit);

}  // namespace cyclik::batch
