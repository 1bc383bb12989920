// cyclik batch KIND ...: a job of many chunks (a reachability map, a set of planning problems)
// run on threads, or on MPI ranks under mpirun (batch_mpi.cpp), its chunk results kept in
// OUT.chunks/ so that a killed run resumes (--resume); --dry-run prints the plan for a cluster.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <utility>

#include "batch_internal.hpp"
#include "cyclik/kinematics/error.hpp"

namespace cyclik::tool {

void batchRunOptions(ArgParser& parser, BatchRunOptions* options) {
  parser.option("--out", "FILE", "the output (chunk results kept in FILE.chunks/ until it is written)",
                &options->out)
      .required()
      .flag("--resume", "keep the chunk results of FILE.chunks/ (a killed run's), compute the rest",
            &options->resume)
      .flag("--keep-chunks", "keep FILE.chunks/ once the output is written", &options->keep_chunks)
      .option("--threads", "N", "worker threads per process (0: one per core; under mpirun: 1)",
              &options->threads)
      .flag("--dry-run",
            "print the plan (chunks, work, ranks, bytes sent, predicted efficiency) and stop; "
            "times a few chunks on this machine, writes nothing",
            &options->dry_run)
      .option("--hostfile", "FILE", "with --dry-run: the cluster (Open MPI hostfile) to plan for",
              &options->hostfile)
      .option("--ranks", "N", "with --dry-run: the ranks to plan for (default: the hostfile's slots)",
              &options->ranks);
}

namespace {

int environmentInt(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return -1;
  char* end = nullptr;
  const long n = std::strtol(value, &end, 10);
  return (*end == '\0' && n >= 0 && n < (1 << 30)) ? static_cast<int>(n) : -1;
}

std::string formatBytes(double bytes) {
  char text[32];
  if (bytes < 1e3) std::snprintf(text, sizeof text, "%.0f B", bytes);
  else if (bytes < 1e6) std::snprintf(text, sizeof text, "%.1f kB", bytes / 1e3);
  else std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
  return text;
}

std::string formatSeconds(double s) {
  char text[32];
  if (s < 1e-3) std::snprintf(text, sizeof text, "%.0f us", s * 1e6);
  else if (s < 1) std::snprintf(text, sizeof text, "%.1f ms", s * 1e3);
  else if (s < 120) std::snprintf(text, sizeof text, "%.1f s", s);
  else if (s < 7200) std::snprintf(text, sizeof text, "%.1f min", s / 60);
  else std::snprintf(text, sizeof text, "%.1f h", s / 3600);
  return text;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The scaling model of docs/batch.md. Rank 0 serves one chunk in `coordinator` seconds
/// (receive the result, write its file, send the next index), so it serves at most
/// 1 / coordinator chunks per second while P ranks ask for P / chunk of them; the run also
/// waits for its last chunk and for rank 0 to assemble the output.
struct ScalingModel {
  std::int64_t chunks = 0;
  double chunk = 0;        // compute seconds per chunk (mean)
  double coordinator = 0;  // rank 0's seconds per chunk
  double assemble = 0;     // rank 0's seconds per chunk to read it back into the output

  double load(int ranks) const { return ranks * coordinator / chunk; }
  double wallSeconds(int ranks) const {
    const double rate = std::min(ranks / chunk, 1.0 / coordinator);  // chunks per second
    return chunks / rate + chunk + chunks * assemble;
  }
  double efficiency(int ranks) const {
    return chunks * chunk / (ranks * wallSeconds(ranks));
  }
};

/// An assumed figure (docs/batch.md): rank 0's MPI cost per chunk on a cluster network, both
/// messages (receive a result of a few kB, send an index), beside the store's write.
constexpr double kMessageSeconds = 20e-6;

}  // namespace

int launcherWorldSize() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const int n = environmentInt(name);
    if (n > 0) return n;
  }
  return std::getenv("PMIX_RANK") != nullptr ? 1 : 0;
}

int launcherRank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}) {
    const int n = environmentInt(name);
    if (n >= 0) return n;
  }
  return 0;
}

std::vector<Host> readHostfile(const std::string& path) {
  std::istringstream in(readTextFile(path));
  std::vector<Host> hosts;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    Host host;
    if (!(words >> host.name)) continue;  // blank or a comment
    const std::string where = "line " + std::to_string(number);
    for (std::string word; words >> word;) {
      const std::size_t eq = word.find('=');
      const std::string key = word.substr(0, eq);
      if (eq == std::string::npos || (key != "slots" && key != "max_slots" && key != "max-slots")) {
        throw Error(path, where, "'" + word + "' is not slots=N or max_slots=N",
                    "Open MPI's format: HOST [slots=N] [max_slots=N]");
      }
      const std::string value = word.substr(eq + 1);
      char* end = nullptr;
      const long n = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || n < 1 || n > 1000000) {
        throw Error(path, where, "'" + word + "': the count must be a whole number from 1");
      }
      if (key == "slots") host.slots = static_cast<int>(n);
    }
    hosts.push_back(host);
  }
  if (hosts.empty()) throw Error(path, {}, "no host in the hostfile");
  return hosts;
}

ProgressReporter::ProgressReporter(std::string program, std::int64_t chunks, std::int64_t resumed,
                                   std::string unit, double period)
    : program_(std::move(program)), unit_(std::move(unit)), chunks_(chunks), resumed_(resumed),
      period_(period), start_(std::chrono::steady_clock::now()), last_(start_) {}

void ProgressReporter::update(std::int64_t done, std::int64_t work_computed) {
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < period_ || done >= chunks_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = static_cast<double>(done - resumed_) /
                          static_cast<double>(std::max<std::int64_t>(chunks_ - resumed_, 1));
  std::fprintf(stderr, "%s: %lld/%lld chunks, %.4g %s/s, about %s left\n", program_.c_str(),
               static_cast<long long>(done), static_cast<long long>(chunks_),
               static_cast<double>(work_computed) / elapsed, unit_.c_str(),
               formatSeconds(fraction > 0 ? elapsed * (1 - fraction) / fraction : 0).c_str());
}

void printWarnings(const std::string& program, const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::fprintf(stderr, "%s: warning: %s\n", program.c_str(), w.c_str());
}

void printRunSummary(const std::string& program, const batch::Job& job, const std::string& out,
                     const batch::RunSummary& summary) {
  std::printf("%s: wrote %s: %s\n", program.c_str(), out.c_str(),
              batch::describe(summary, job.workUnit()).c_str());
  std::fflush(stdout);
}

void printDryRun(const std::string& program, const batch::Job& job,
                 const BatchRunOptions& options) {
  const std::int64_t chunks = job.chunkCount();
  std::int64_t total = 0, least = 0, most = 0;
  for (std::int64_t i = 0; i < chunks; ++i) {
    const std::int64_t w = job.chunkWork(i);
    total += w;
    least = i == 0 ? w : std::min(least, w);
    most = std::max(most, w);
  }
  // The hostfile first: a mistake in it stops the dry run before it prints anything.
  int ranks = options.ranks;
  std::string hostfile_line;
  std::string where = "--ranks";
  if (!options.hostfile.empty()) {
    const std::vector<Host> hosts = readHostfile(options.hostfile);
    int slots = 0;
    std::string list;
    for (const Host& h : hosts) {
      slots += h.slots;
      if (list.size() < 200) list += (list.empty() ? "" : ", ") + h.name + " " + std::to_string(h.slots);
    }
    hostfile_line = "  hostfile " + options.hostfile + ": " + std::to_string(hosts.size()) +
                    " hosts, " + std::to_string(slots) + " slots (" + list + ")\n";
    if (ranks <= 0) {
      ranks = slots;
      where = "the hostfile's slots";
    }
  }
  if (ranks <= 0) {
    ranks = std::max(1, launcherWorldSize());
    where = launcherWorldSize() > 0 ? "mpirun's" : "no --ranks nor --hostfile";
  }
  const std::string unit = job.workUnit();
  std::printf("%s: dry run, nothing is written\n", program.c_str());
  std::printf("  job: %s, %lld chunks, %lld %s (per chunk: %lld to %lld, mean %.1f)\n",
              job.kind().c_str(), static_cast<long long>(chunks), static_cast<long long>(total),
              unit.c_str(), static_cast<long long>(least), static_cast<long long>(most),
              chunks > 0 ? static_cast<double>(total) / chunks : 0.0);

  std::fputs(hostfile_line.c_str(), stdout);
  std::printf("  ranks: %d (%s); rank 0 hands out the chunks and computes too; %.1f chunks "
              "per rank\n", ranks, where.c_str(), static_cast<double>(chunks) / ranks);
  if (chunks == 0) return;

  // Time a few chunks spread over the job on this thread (at most 3, about 5 s), then rank 0's
  // part: writing such a result to a chunk store beside the output and reading it back.
  const std::unique_ptr<batch::ChunkWorker> worker = job.makeWorker();
  std::vector<std::int64_t> sample = {chunks / 2, 0, chunks - 1};
  std::sort(sample.begin() + 1, sample.end());
  sample.erase(std::unique(sample.begin(), sample.end()), sample.end());
  double compute = 0, bytes = 0;
  std::size_t timed = 0;
  batch::ChunkBytes result;
  std::string indices;
  const auto start = std::chrono::steady_clock::now();
  for (std::int64_t index : sample) {
    const auto t0 = std::chrono::steady_clock::now();
    result = worker->run(index);
    compute += secondsSince(t0);
    bytes += static_cast<double>(result.size());
    indices += (indices.empty() ? "" : ", ") + std::to_string(index);
    ++timed;
    if (secondsSince(start) > 5.0) break;
  }
  ScalingModel model;
  model.chunks = chunks;
  model.chunk = std::max(compute / timed, 1e-9);
  {
    const std::string dir = batch::ChunkStore::directoryFor(options.out) + ".dry-run";
    std::filesystem::remove_all(dir);
    batch::ChunkStore store = batch::ChunkStore::create(dir, job);
    const std::int64_t writes = std::min<std::int64_t>(chunks, 20);
    auto t0 = std::chrono::steady_clock::now();
    for (std::int64_t i = 0; i < writes; ++i) store.put(i, result);
    const double write = secondsSince(t0) / writes;
    t0 = std::chrono::steady_clock::now();
    for (std::int64_t i = 0; i < writes; ++i) store.get(i);
    model.assemble = secondsSince(t0) / writes;
    store.remove();
    model.coordinator = write + kMessageSeconds;
    std::printf("  timed here: chunk%s %s: %s per chunk (%.4g %s/s on one thread), result %s; "
                "rank 0 writes a chunk file in %s (fsync), reads one in %s\n",
                timed > 1 ? "s" : "", indices.c_str(), formatSeconds(model.chunk).c_str(),
                static_cast<double>(total) / chunks / model.chunk, unit.c_str(),
                formatBytes(bytes / timed).c_str(), formatSeconds(write).c_str(),
                formatSeconds(model.assemble).c_str());
  }
  std::printf("  sent per chunk: the request %lld B (rank 0 -> worker: the index), the result "
              "%s + %lld B (worker -> rank 0)\n",
              static_cast<long long>(kAssignBytes), formatBytes(bytes / timed).c_str(),
              static_cast<long long>(kResultEnvelopeBytes));
  std::printf("  model (docs/batch.md): rank 0 serves a chunk in %s (its write + %s of MPI, "
              "assumed), at most %.0f chunks/s\n",
              formatSeconds(model.coordinator).c_str(), formatSeconds(kMessageSeconds).c_str(),
              1.0 / model.coordinator);
  std::vector<int> shown = {1, ranks, 64, 1024};
  std::sort(shown.begin(), shown.end());
  shown.erase(std::unique(shown.begin(), shown.end()), shown.end());
  for (int p : shown) {
    std::printf("  %s%5d ranks: efficiency %3.0f%%, rank 0 busy %3.0f%%, about %s%s\n",
                p == ranks ? "->" : "  ", p, 100 * model.efficiency(p),
                100 * std::min(1.0, model.load(p)), formatSeconds(model.wallSeconds(p)).c_str(),
                model.load(p) >= 1 ? " (rank 0 saturated: bigger chunks)" : "");
  }
}

namespace {

int runOnThreads(const std::string& program, const batch::Job& job, const BatchRunOptions& options,
                 bool under_launcher) {
  batch::RunOptions run;
  run.threads = options.threads > 0 ? options.threads : (under_launcher ? 1 : 0);
  run.resume = options.resume;
  run.keep_chunks = options.keep_chunks;
  std::unique_ptr<ProgressReporter> progress;
  run.progress = [&](const batch::RunSummary& s) {
    if (!progress) {
      progress = std::make_unique<ProgressReporter>(program, s.chunks, s.chunks_resumed,
                                                    job.workUnit());
    }
    progress->update(s.chunks_computed + s.chunks_resumed, s.work_computed);
  };
  const batch::RunSummary summary = batch::runWithThreads(job, options.out, run);
  printWarnings(program, summary.warnings);
  printRunSummary(program, job, options.out, summary);
  return 0;
}

void listKinds(std::FILE* out, const std::string& program, const std::vector<BatchKind>& kinds) {
  std::fprintf(out,
               "usage: %s KIND [ARGS]   (%s KIND --help for its arguments)\n\n"
               "Runs a job of many chunks on threads, or on MPI ranks under mpirun\n"
               "(mpirun -np N [--hostfile H] %s KIND ...): docs/batch.md.\n\nkinds:\n",
               program.c_str(), program.c_str(), program.c_str());
  for (const BatchKind& k : kinds) std::fprintf(out, "  %-8s %s\n", k.name, k.summary);
}

}  // namespace

int runBatchKinds(const std::string& program, const std::vector<std::string>& args,
                  const std::vector<BatchKind>& kinds) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    listKinds(args.empty() ? stderr : stdout, program, kinds);
    return args.empty() ? 2 : 0;
  }
  const auto kind = std::find_if(kinds.begin(), kinds.end(),
                                 [&](const BatchKind& k) { return args[0] == k.name; });
  if (kind == kinds.end()) {
    std::fprintf(stderr, "%s: error: unknown kind of job '%s'\n\n", program.c_str(), args[0].c_str());
    listKinds(stderr, program, kinds);
    return 2;
  }
  const std::string name = program + " " + kind->name;
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  const int world = launcherWorldSize();
  if (world > 1 && builtWithMpi()) return runOnRanks(name, *kind, rest);
  if (world > 1) {
    if (launcherRank() != 0) return 0;
    std::fprintf(stderr,
                 "%s: this cyclik was built without MPI: rank 0 runs the job on threads, the "
                 "other %d processes stop\n", name.c_str(), world - 1);
  }
  BatchRunOptions options;
  const std::unique_ptr<batch::Job> job = kind->factory(rest, &options);
  if (!job) return 0;  // --help
  printWarnings(name, job->notes());
  if (options.dry_run) {
    printDryRun(name, *job, options);
    return 0;
  }
  return runOnThreads(name, *job, options, world > 0);
}

}  // namespace cyclik::tool
