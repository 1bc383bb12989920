#pragma once

/// What batch.cpp (the thread runner, the dry run) and batch_mpi.cpp (the MPI runner) share.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "batch.hpp"
#include "cyclik/batch/runner.hpp"

namespace cyclik::tool {

/// The processes mpirun (Open MPI, or a PMI/PMIx launcher) started, from the environment;
/// 0 when this process was not started by one.
int launcherWorldSize();
/// This process's rank among them (0 without a launcher).
int launcherRank();

/// Whether this cyclik was built with MPI (CYCLIK_WITH_MPI).
bool builtWithMpi();

/// Runs `kind` on the ranks of MPI_COMM_WORLD (batch_mpi.cpp): MPI_Init, every rank builds the
/// job from `args`, rank 0 hands out the chunks and writes the store and the output.
int runOnRanks(const std::string& program, const BatchKind& kind,
               const std::vector<std::string>& args);

/// Progress on stderr, at most every `period` seconds: chunks done, throughput, time left.
class ProgressReporter {
 public:
  ProgressReporter(std::string program, std::int64_t chunks, std::int64_t resumed,
                   std::string unit, double period = 10.0);
  /// After a chunk: the chunks done (resumed included) and work items computed so far.
  void update(std::int64_t done, std::int64_t work_computed);

 private:
  std::string program_, unit_;
  std::int64_t chunks_, resumed_;
  double period_;
  std::chrono::steady_clock::time_point start_, last_;
};

/// What the run prints at its end (stdout) and its warnings (stderr).
void printRunSummary(const std::string& program, const batch::Job& job, const std::string& out,
                     const batch::RunSummary& summary);
void printWarnings(const std::string& program, const std::vector<std::string>& warnings);

/// --dry-run: the plan of `job` for the ranks of `options` (printed to stdout).
void printDryRun(const std::string& program, const batch::Job& job,
                 const BatchRunOptions& options);

/// The bytes of the messages per chunk under MPI (batch_mpi.cpp's protocol): the assignment
/// rank 0 sends, and the result message's envelope beside the chunk's result.
constexpr std::int64_t kAssignBytes = 8;
constexpr std::int64_t kResultEnvelopeBytes = 8;

}  // namespace cyclik::tool
