#pragma once

/// A batch job (a reachability map, a set of planning problems): work cut into chunks whose
/// results depend on the job and the chunk's index alone, never on which thread, process or
/// machine computed them nor in what order. A runner (runner.hpp: threads in one process; the
/// `cyclik batch` tool: MPI ranks) hands the chunks out, keeps each result in a ChunkStore as it
/// arrives (chunk_store.hpp), and when all are in, has the job assemble its output from them in
/// index order: the output is the same, bit for bit, however the work was spread or resumed.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace cyclik::batch {

/// The result of one chunk, as the job encodes it.
using ChunkBytes = std::vector<std::uint8_t>;

/// Computes chunks of one job on one thread (with its own IK workspace, collision data and
/// other scratch). Workers of the same job are independent: one per thread.
class ChunkWorker {
 public:
  virtual ~ChunkWorker() = default;
  /// The result of chunk `index` (0 <= index < Job::chunkCount()): the same bytes for the same
  /// job and index, whatever worker computes it and whatever it computed before.
  virtual ChunkBytes run(std::int64_t index) = 0;
};

/// The result of chunk `index`, for Job::assemble().
using ChunkReader = std::function<ChunkBytes(std::int64_t index)>;

class Job {
 public:
  virtual ~Job() = default;
  /// "reach", "plan": the kind of job, named in chunk files and errors.
  virtual std::string kind() const = 0;
  /// What the results depend on, as text: the kind, a digest of every input file's contents,
  /// every parameter that can change a result, the library version. Chunk results kept for a
  /// job of another fingerprint are refused on --resume. Every process that builds the job from
  /// the same arguments gets the same fingerprint.
  virtual std::string fingerprint() const = 0;
  virtual std::int64_t chunkCount() const = 0;
  /// Work items in chunk `index` (IK queries, planning problems): for progress, throughput and
  /// the runner's dry run.
  virtual std::int64_t chunkWork(std::int64_t index) const = 0;
  /// The unit of chunkWork(): "solves", "problems".
  virtual std::string workUnit() const = 0;
  /// A worker for one thread.
  virtual std::unique_ptr<ChunkWorker> makeWorker() const = 0;
  /// Writes the job's output at `path` from the results of chunks 0 .. chunkCount() - 1, read
  /// through `chunks` in index order; the output's bytes depend on those results alone.
  /// @throws cyclik::Error naming `path` when it cannot be written, or naming the chunk whose
  /// result does not decode.
  virtual void assemble(const ChunkReader& chunks, const std::string& path) const = 0;
  /// What the job's inputs left out or changed (SRDF pairs of links a URDF lacks, a sampled
  /// allowed-collision matrix), one sentence each, for the tool to print once.
  virtual std::vector<std::string> notes() const { return {}; }
};

}  // namespace cyclik::batch
