#include "cyclik/batch/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <thread>

namespace cyclik::batch {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

StoreWriter::StoreWriter(ChunkStore& store, std::size_t capacity)
    : store_(store), capacity_(std::max<std::size_t>(capacity, 1)), thread_([this] { run(); }) {}

StoreWriter::~StoreWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void StoreWriter::put(std::int64_t index, ChunkBytes bytes) {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < capacity_ || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.emplace_back(index, std::move(bytes));
  changed_.notify_all();
}

void StoreWriter::finish() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return (queue_.empty() && !writing_) || error_; });
  if (error_) std::rethrow_exception(error_);
}

void StoreWriter::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return !queue_.empty() || closing_; });
    if (queue_.empty()) return;  // closing, all written
    std::pair<std::int64_t, ChunkBytes> result = std::move(queue_.front());
    queue_.pop_front();
    writing_ = true;
    changed_.notify_all();  // room in the queue
    lock.unlock();
    std::exception_ptr error;
    try {
      if (!error_) store_.put(result.first, result.second);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    writing_ = false;
    if (error && !error_) error_ = error;
    changed_.notify_all();
  }
}

ChunkStore openStore(const Job& job, const std::string& out, bool resume, RunSummary* summary) {
  const std::string directory = ChunkStore::directoryFor(out);
  ChunkStore store = resume ? ChunkStore::resume(directory, job, &summary->warnings)
                            : ChunkStore::create(directory, job);
  summary->chunks = store.chunkCount();
  summary->chunks_resumed = store.storedCount();
  return store;
}

void assembleOutput(const Job& job, ChunkStore& store, const std::string& out, bool keep_chunks,
                    RunSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  job.assemble([&store](std::int64_t index) { return store.get(index); }, out);
  if (!keep_chunks) store.remove();
  summary->assemble_seconds = secondsSince(start);
}

RunSummary runWithThreads(const Job& job, const std::string& out, const RunOptions& options) {
  RunSummary summary;
  ChunkStore store = openStore(job, out, options.resume, &summary);
  const std::vector<std::int64_t> todo = store.missing();

  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(todo.size(), 1))));
  summary.workers = threads;

  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards error, the counts and progress calls
  std::exception_ptr error;

  const auto start = std::chrono::steady_clock::now();
  StoreWriter writer(store);
  auto work = [&]() {
    try {
      const std::unique_ptr<ChunkWorker> worker = job.makeWorker();
      while (!failed.load()) {
        const std::size_t i = next.fetch_add(1);
        if (i >= todo.size()) break;
        const std::int64_t index = todo[i];
        writer.put(index, worker->run(index));
        const std::int64_t items = job.chunkWork(index);
        std::lock_guard<std::mutex> lock(mutex);
        ++summary.chunks_computed;
        summary.work_computed += items;
        if (options.progress) options.progress(summary);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads) - 1);
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();  // this thread is one of the pool
  for (std::thread& thread : pool) thread.join();
  if (!error) {
    try {
      writer.finish();
    } catch (...) {
      error = std::current_exception();
    }
  }
  summary.compute_seconds = secondsSince(start);
  if (error) std::rethrow_exception(error);

  assembleOutput(job, store, out, options.keep_chunks, &summary);
  return summary;
}

std::string describe(const RunSummary& s, const std::string& work_unit) {
  char text[512];
  std::snprintf(text, sizeof text,
                "%lld chunks: %lld computed, %lld resumed; %lld %s in %.3f s on %d workers "
                "(%.4g %s/s); output written in %.3f s",
                static_cast<long long>(s.chunks), static_cast<long long>(s.chunks_computed),
                static_cast<long long>(s.chunks_resumed), static_cast<long long>(s.work_computed),
                work_unit.c_str(), s.compute_seconds, s.workers, s.throughput(), work_unit.c_str(),
                s.assemble_seconds);
  return text;
}

}  // namespace cyclik::batch
