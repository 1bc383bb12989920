// The MPI runner of `cyclik batch` (built with CYCLIK_WITH_MPI; only under mpirun with more
// than one rank does the tool call MPI_Init). Every rank builds the job from the same arguments;
// rank 0 owns the chunk store and the output and hands the chunks out on request, in index
// order; every rank computes, rank 0 on a thread beside its coordinating main thread (only main
// threads call MPI: MPI_THREAD_FUNNELED). Waiting is polling (MPI_Iprobe / MPI_Test and a short
// sleep), never a busy loop in a blocking call, so that a waiting rank leaves its core to the
// workers.
//
// Protocol (tags below; payloads are bytes, integers little-endian int64):
//   0 -> w  kStart                    begin (after rank 0 opened the store)
//   w -> 0  kRequest  n               n more chunks, please (at the start: threads + 1)
//   0 -> w  kAssign   index | -1      a chunk to compute, or none left (that slot retires)
//   w -> 0  kResult   index, result   a chunk's result; it also asks for one more chunk
//   w -> 0  kError    text            a worker failed: rank 0 stops the run
//   0 -> w  kFinal    status, text    the run is over (after the output is written, or an error)
//   w -> 0  kDone                     acknowledged; the worker's sends are complete after it

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <iostream>
#include <list>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "batch_internal.hpp"

namespace cyclik::tool {

bool builtWithMpi() { return true; }

namespace {

enum Tag : int { kStart = 1, kRequest, kAssign, kResult, kError, kFinal, kDone };
constexpr auto kPollSleep = std::chrono::microseconds(500);

/// The wait between two polls that found nothing: 0.2 ms after a message, doubling to 1 ms
/// while nothing comes (each poll costs ~20 us of a core: at 1 ms, 2 %; workers read one chunk
/// ahead, so the wait does not idle them).
class Backoff {
 public:
  void busy() { wait_ = kShortest; }
  void idle() {
    std::this_thread::sleep_for(wait_);
    wait_ = std::min(wait_ * 2, kLongest);
  }

 private:
  static constexpr std::chrono::microseconds kShortest{200}, kLongest{1000};
  std::chrono::microseconds wait_ = kShortest;
};

using Bytes = std::vector<std::uint8_t>;

void putInt(Bytes* out, std::int64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
}
std::int64_t getInt(const Bytes& in, std::size_t at = 0) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8 && at + i < in.size(); ++i) v |= static_cast<std::uint64_t>(in[at + i]) << (8 * i);
  return static_cast<std::int64_t>(v);
}
Bytes intBytes(std::int64_t v) {
  Bytes b;
  putInt(&b, v);
  return b;
}

/// MPI_Init_thread (funneled) and MPI_Finalize.
class MpiSession {
 public:
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    if (provided < MPI_THREAD_FUNNELED) {
      std::fprintf(stderr, "cyclik batch: the MPI library does not support MPI_THREAD_FUNNELED\n");
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank = 0, size = 1;
};

/// Non-blocking sends whose buffers live until they complete.
class Sender {
 public:
  void send(int destination, int tag, Bytes bytes) {
    pending_.emplace_back();
    Pending& p = pending_.back();
    p.bytes = std::move(bytes);
    MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, destination, tag,
              MPI_COMM_WORLD, &p.request);
  }
  /// Completes what can be; whether all are done.
  bool progress() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : std::next(it);
    }
    return pending_.empty();
  }
  void flush() {
    while (!progress()) std::this_thread::sleep_for(kPollSleep);
  }

 private:
  struct Pending {
    MPI_Request request;
    Bytes bytes;
  };
  std::list<Pending> pending_;
};

struct Message {
  int source = 0, tag = 0;
  Bytes bytes;
};

/// A message from `source` (or any) if one has arrived.
bool poll(int source, Message* m) {
  int flag = 0;
  MPI_Status status;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  m->bytes.resize(static_cast<std::size_t>(count));
  m->source = status.MPI_SOURCE;
  m->tag = status.MPI_TAG;
  MPI_Recv(m->bytes.data(), count, MPI_BYTE, m->source, m->tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return true;
}

Bytes finalBytes(int status, const std::string& text) {
  Bytes b = intBytes(status);
  b.insert(b.end(), text.begin(), text.end());
  return b;
}

/// Rank 0's queue of chunks to hand out, taken by the coordinator (for other ranks) and by
/// rank 0's own worker threads.
class Dispenser {
 public:
  explicit Dispenser(std::vector<std::int64_t> todo) : todo_(std::move(todo)) {}
  std::optional<std::int64_t> take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_ || next_ >= todo_.size()) return std::nullopt;
    return todo_[next_++];
  }
  void stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
  }
  std::size_t size() const { return todo_.size(); }

 private:
  std::mutex mutex_;
  std::vector<std::int64_t> todo_;
  std::size_t next_ = 0;
  bool stopped_ = false;
};

/// The first error of a run, as text ("rank R: ...").
class FirstError {
 public:
  void set(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (text_.empty()) text_ = text;
    failed_ = true;
  }
  bool failed() const { return failed_.load(); }
  std::string text() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return text_;
  }

 private:
  mutable std::mutex mutex_;
  std::string text_;
  std::atomic<bool> failed_{false};
};

int workerThreads(const BatchRunOptions& options) { return options.threads > 0 ? options.threads : 1; }

/// Rank 0: opens the store, hands out chunks, stores results, computes, assembles the output;
/// tells every rank the outcome. Returns the status; the error's text in `error_text`.
int coordinate(const MpiSession& mpi, const std::string& program, const batch::Job& job,
               const BatchRunOptions& options, std::string* error_text) {
  Sender sender;
  FirstError error;
  batch::RunSummary summary;
  std::optional<batch::ChunkStore> store;
  try {
    store.emplace(batch::openStore(job, options.out, options.resume, &summary));
  } catch (const std::exception& e) {
    error.set(e.what());
  }
  std::int64_t computed = 0, work = 0;  // under `mutex`
  std::mutex mutex;
  std::vector<std::thread> threads;
  const auto start = std::chrono::steady_clock::now();
  if (store) {
    printWarnings(program, summary.warnings);
    batch::StoreWriter writer(*store);  // the disk's waits off this thread and the workers'
    Dispenser dispenser(store->missing());
    ProgressReporter progress(program, summary.chunks, summary.chunks_resumed, job.workUnit());
    auto completed = [&](std::int64_t index) {
      std::lock_guard<std::mutex> lock(mutex);
      ++computed;
      work += job.chunkWork(index);
      progress.update(summary.chunks_resumed + computed, work);
    };
    const int local = workerThreads(options);
    for (int t = 0; t < local; ++t) {
      threads.emplace_back([&]() {
        try {
          const std::unique_ptr<batch::ChunkWorker> worker = job.makeWorker();
          while (const std::optional<std::int64_t> index = dispenser.take()) {
            writer.put(*index, worker->run(*index));
            completed(*index);
          }
        } catch (const std::exception& e) {
          error.set("rank 0: " + std::string(e.what()));
          dispenser.stop();
        } catch (...) {
          error.set("rank 0: a worker thread failed (an exception that is no std::exception)");
          dispenser.stop();
        }
      });
    }
    for (int r = 1; r < mpi.size; ++r) sender.send(r, kStart, {});
    auto assign = [&](int rank) {
      const std::optional<std::int64_t> index = error.failed() ? std::nullopt : dispenser.take();
      sender.send(rank, kAssign, intBytes(index ? *index : -1));
    };
    int workers = local;
    Message m;
    Backoff backoff;
    while (!error.failed()) {
      bool busy = false;
      while (!error.failed() && poll(MPI_ANY_SOURCE, &m)) {
        busy = true;
        if (m.tag == kRequest) {
          const std::int64_t n = getInt(m.bytes);
          workers += static_cast<int>(n) - 1;  // threads + 1 requests (one is read ahead)
          for (std::int64_t i = 0; i < n; ++i) assign(m.source);
        } else if (m.tag == kResult) {
          const std::int64_t index = getInt(m.bytes);
          try {
            writer.put(index, batch::ChunkBytes(m.bytes.begin() + 8, m.bytes.end()));
            completed(index);
          } catch (const std::exception& e) {
            error.set(e.what());
          }
          assign(m.source);
        } else if (m.tag == kError) {
          error.set("rank " + std::to_string(m.source) + ": " +
                    std::string(m.bytes.begin(), m.bytes.end()));
        }
      }
      sender.progress();
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (computed == static_cast<std::int64_t>(dispenser.size())) break;
      }
      if (busy) backoff.busy();
      else backoff.idle();
    }
    dispenser.stop();
    for (std::thread& t : threads) t.join();
    try {
      writer.finish();  // the last files written, as the thread runner counts them
    } catch (const std::exception& e) {
      error.set(e.what());
    }
    summary.compute_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    summary.chunks_computed = computed;
    summary.work_computed = work;
    summary.workers = workers;
    if (!error.failed()) {
      try {
        batch::assembleOutput(job, *store, options.out, options.keep_chunks, &summary);
        printRunSummary(program, job, options.out, summary);
      } catch (const std::exception& e) {
        error.set(e.what());
      }
    }
  }
  const int status = error.failed() ? 1 : 0;
  for (int r = 1; r < mpi.size; ++r) sender.send(r, kFinal, finalBytes(status, error.text()));
  // Drain until every rank acknowledged: results still in flight are kept for a resume.
  int done = 0;
  Message m;
  while (done < mpi.size - 1) {
    bool busy = false;
    while (poll(MPI_ANY_SOURCE, &m)) {
      busy = true;
      if (m.tag == kDone) ++done;
      if (m.tag == kResult && store) {
        try {
          store->put(getInt(m.bytes), batch::ChunkBytes(m.bytes.begin() + 8, m.bytes.end()));
        } catch (const std::exception&) {  // the run failed already
        }
      }
    }
    sender.progress();
    if (!busy) std::this_thread::sleep_for(kPollSleep);
  }
  sender.flush();
  *error_text = error.text();
  return status;
}

/// A rank other than 0: computes the chunks rank 0 assigns on its worker threads.
int work(const batch::Job& job, const BatchRunOptions& options) {
  Sender sender;
  Message m;
  while (!poll(0, &m)) std::this_thread::sleep_for(kPollSleep);
  if (m.tag == kFinal) {  // rank 0 could not open the store
    sender.send(0, kDone, {});
    sender.flush();
    return static_cast<int>(getInt(m.bytes));
  }

  const int threads = workerThreads(options);
  std::mutex mutex;  // guards the queues and flags below
  std::condition_variable wake;
  std::deque<std::int64_t> assigned;
  std::deque<std::pair<std::int64_t, batch::ChunkBytes>> results;
  bool no_more = false, stop = false;
  FirstError error;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&]() {
      try {
        const std::unique_ptr<batch::ChunkWorker> worker = job.makeWorker();
        for (;;) {
          std::int64_t index;
          {
            std::unique_lock<std::mutex> lock(mutex);
            wake.wait(lock, [&] { return stop || !assigned.empty() || no_more; });
            if (stop || assigned.empty()) return;
            index = assigned.front();
            assigned.pop_front();
          }
          batch::ChunkBytes bytes = worker->run(index);
          std::lock_guard<std::mutex> lock(mutex);
          results.emplace_back(index, std::move(bytes));
        }
      } catch (const std::exception& e) {
        error.set(e.what());
      } catch (...) {
        error.set("a worker thread failed (an exception that is no std::exception)");
      }
    });
  }
  const int slots = threads + 1;  // one chunk read ahead: a worker thread never waits for MPI
  sender.send(0, kRequest, intBytes(slots));
  int retired = 0;
  bool reported = false;
  int status = 1;
  Backoff backoff;
  for (bool final = false; !final;) {
    bool busy = false;
    {
      std::lock_guard<std::mutex> lock(mutex);
      while (!results.empty()) {
        busy = true;
        Bytes bytes;
        bytes.reserve(8 + results.front().second.size());
        putInt(&bytes, results.front().first);
        bytes.insert(bytes.end(), results.front().second.begin(), results.front().second.end());
        results.pop_front();
        if (!reported) sender.send(0, kResult, std::move(bytes));
      }
    }
    if (error.failed() && !reported) {
      const std::string text = error.text();
      sender.send(0, kError, Bytes(text.begin(), text.end()));
      reported = true;
    }
    while (!final && poll(0, &m)) {
      busy = true;
      if (m.tag == kAssign) {
        const std::int64_t index = getInt(m.bytes);
        std::lock_guard<std::mutex> lock(mutex);
        if (index >= 0) assigned.push_back(index);
        else if (++retired == slots) no_more = true;
        wake.notify_all();
      } else if (m.tag == kFinal) {
        status = static_cast<int>(getInt(m.bytes));
        final = true;
      }
    }
    sender.progress();
    if (busy) backoff.busy();
    else if (!final) backoff.idle();
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    stop = true;
    wake.notify_all();
  }
  for (std::thread& t : pool) t.join();
  sender.send(0, kDone, {});
  sender.flush();
  return status;
}

/// The error message of `error` as the tool prints it (a usage error with the usage).
std::string errorMessage(const std::string& program, std::exception_ptr error,
                         const std::string& prefix) {
  try {
    std::rethrow_exception(error);
  } catch (const UsageError& e) {
    return program + ": error: " + prefix + e.what() + "\n\n" + e.usage();
  } catch (const std::exception& e) {
    return program + ": error: " + prefix + e.what() + "\n";
  } catch (...) {
    return program + ": error: " + prefix + "an unknown exception\n";
  }
}

}  // namespace

int runOnRanks(const std::string& program, const BatchKind& kind,
               const std::vector<std::string>& args) {
  MpiSession mpi;
  // An error is printed by one rank, before the barrier at the end: no rank exits (and mpirun,
  // seeing a non-zero status, kills the others) before the message is out.
  std::string message;
  int status = 0;
  // Every rank builds the job; the lowest rank that failed reports, all stop with the worst
  // status (a usage error 2, another error 1).
  std::unique_ptr<batch::Job> job;
  BatchRunOptions options;
  int mine = 0;
  std::exception_ptr failure;
  std::ostringstream quiet;  // --help: the usage from rank 0 only
  std::streambuf* const cout = mpi.rank != 0 ? std::cout.rdbuf(quiet.rdbuf()) : nullptr;
  try {
    job = kind.factory(args, &options);
  } catch (const UsageError&) {
    failure = std::current_exception();
    mine = 2;
  } catch (...) {
    failure = std::current_exception();
    mine = 1;
  }
  if (cout) std::cout.rdbuf(cout);
  int first_failing = mine ? mpi.rank : mpi.size;
  MPI_Allreduce(&mine, &status, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  const int me = first_failing;
  MPI_Allreduce(&me, &first_failing, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (status != 0) {
    if (mpi.rank == first_failing) {
      message = errorMessage(program, failure,
                             mpi.rank != 0 ? "rank " + std::to_string(mpi.rank) + ": " : "");
    }
  } else if (job) {
    if (mpi.rank == 0) printWarnings(program, job->notes());
    // The same job everywhere: rank 0's fingerprint against each rank's.
    const std::string fingerprint = job->fingerprint();
    long long length = static_cast<long long>(fingerprint.size());
    MPI_Bcast(&length, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    std::string first(static_cast<std::size_t>(length), '\0');
    if (mpi.rank == 0) first = fingerprint;
    MPI_Bcast(first.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD);
    int same = first == fingerprint ? 1 : 0, all = 0;
    MPI_Allreduce(&same, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (!all) {
      status = 1;
      if (mpi.rank == 0) {
        message = program + ": error: the ranks built different jobs from the same arguments "
                            "(are the input files the same on every host?)\n";
      }
    } else if (options.dry_run) {
      if (mpi.rank == 0) {
        try {
          printDryRun(program, *job, options);
        } catch (...) {
          message = errorMessage(program, std::current_exception(), "");
          status = 1;
        }
      }
    } else {
      try {
        std::string text;
        if (mpi.rank == 0) {
          status = coordinate(mpi, program, *job, options, &text);
          if (status != 0) message = program + ": error: " + text + "\n";
        } else {
          status = work(*job, options);
        }
      } catch (const std::exception& e) {
        // The protocol itself failed: the other ranks may wait for this one forever.
        std::fprintf(stderr, "%s: error on rank %d: %s\n", program.c_str(), mpi.rank, e.what());
        MPI_Abort(MPI_COMM_WORLD, 1);
      }
    }
  }
  if (!message.empty()) {
    std::fputs(message.c_str(), stderr);
    std::fflush(stderr);
  }
  std::fflush(stdout);
  MPI_Barrier(MPI_COMM_WORLD);
  return status;
}

}  // namespace cyclik::tool
