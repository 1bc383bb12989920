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
  bool keep_chunks = false;  ///< keep OUT.chunks/ once the output is written
  int ranks = 0;          ///< with dry_run: the ranks to plan for (0: the hostfile's slots, or 1)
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

/// A kind of job of `cyclik batch`: its name, a line for the list of kinds, its factory.
struct BatchKind {
  const char* name;
  const char* summary;
  BatchJobFactory factory;
};

/// `PROGRAM KIND ARGS...` with the kinds given: builds the job of KIND from ARGS, then prints
/// its plan (--dry-run), or runs it: on MPI ranks under mpirun (when built with MPI), on threads
/// otherwise. `cyclik batch` is this with reach and plan; the tests run it with a toy kind.
/// Returns the exit status. Under MPI (more than one rank) errors are not thrown: one rank
/// prints the message (the lowest that failed; rank 0 for the run's errors), before any rank
/// exits, and every rank returns the status (2 for a usage error, 1 for another).
/// @throws UsageError, cyclik::Error, std::exception (on threads) as the tool's subcommands do.
int runBatchKinds(const std::string& program, const std::vector<std::string>& args,
                  const std::vector<BatchKind>& kinds);

/// `cyclik batch KIND ...`.
int runBatch(const std::vector<std::string>& args);

/// A host of an Open MPI hostfile (`NAME [slots=N] [max_slots=M]`, `#` comments).
struct Host {
  std::string name;
  int slots = 1;  ///< 1 when the line gives none
};
/// @throws cyclik::Error naming the file and line of a mistake, or a file without hosts.
std::vector<Host> readHostfile(const std::string& path);

std::unique_ptr<batch::Job> reachJobFromArgs(const std::vector<std::string>& args,
                                             BatchRunOptions* options);
std::unique_ptr<batch::Job> planJobFromArgs(const std::vector<std::string>& args,
                                            BatchRunOptions* options);

}  // namespace cyclik::tool
