#pragma once

/// `cyclik batch KIND ...`: the runner (batch.cpp: threads in one process, or MPI ranks under
/// mpirun) and the kinds of job it runs, one file each (batch_reach.cpp, batch_plan.cpp).

#include <memory>
#include <string>
#include <vector>

#include "args.hpp"
#include "cyclik/batch/job.hpp"

namespace cyclik::tool {

/// The runner's options, the same for every kind of job.
struct BatchRunOptions {
  std::string out;        ///< the job's output file (its chunk results kept in OUT.chunks/)
  bool resume = false;    ///< keep the chunk results already in OUT.chunks/, compute the rest
  int threads = 0;        ///< worker threads per process (0: one per core; under MPI: 1)
  std::string hostfile;   ///< with dry_run: the cluster to plan for
  bool dry_run = false;   ///< print the plan (chunks, work, ranks, data sent) and stop
};

/// Declares the runner's options (--out, required; --resume, --threads, --dry-run, --hostfile)
/// on the parser of a kind, bound to `options`.
void batchRunOptions(ArgParser& parser, BatchRunOptions* options);

/// A kind of job: parses the arguments after `cyclik batch KIND` (the kind's own options and
/// batchRunOptions()) into the job and `options`. Returns null after --help (the usage printed).
/// @throws UsageError for a mistake on the command line; cyclik::Error for an input file that
/// does not load.
using BatchJobFactory = std::unique_ptr<batch::Job> (*)(const std::vector<std::string>& args,
                                                        BatchRunOptions* options);

std::unique_ptr<batch::Job> reachJobFromArgs(const std::vector<std::string>& args,
                                             BatchRunOptions* options);
std::unique_ptr<batch::Job> planJobFromArgs(const std::vector<std::string>& args,
                                            BatchRunOptions* options);

}  // namespace cyclik::tool
