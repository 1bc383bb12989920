// The thread runner on a toy job: the output does not depend on the number of threads nor on
// a resume; a worker's error ends the run with that error.

#include "cyclik/batch/runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "batch/toy_job.hpp"
#include "support/scratch_dir.hpp"

namespace cyclik::batch {
namespace {

namespace fs = std::filesystem;
using test::ScratchDir;
using test::ToyJob;
using test::ToyParams;

ToyParams params() {
  ToyParams p;
  p.chunks = 37;
  p.max_items = 40;
  p.cost = 2000;
  p.seed = 42;
  return p;
}

RunOptions threads(int n) {
  RunOptions o;
  o.threads = n;
  return o;
}

TEST(Runner, OutputDoesNotDependOnThreads) {
  ScratchDir dir("runner");
  const ToyJob job(params());
  const RunSummary one = runWithThreads(job, dir.file("one.bin"), threads(1));
  const RunSummary three = runWithThreads(job, dir.file("three.bin"), threads(3));
  EXPECT_EQ(one.chunks_computed, 37);
  EXPECT_EQ(three.chunks_computed, 37);
  EXPECT_EQ(three.workers, 3);
  EXPECT_EQ(one.work_computed, three.work_computed);
  const std::string a = readTextFile(dir.file("one.bin"));
  EXPECT_GT(a.size(), 37u * 8);
  EXPECT_EQ(a, readTextFile(dir.file("three.bin")));
  // The stores are removed once the output is written.
  EXPECT_FALSE(fs::exists(dir.file("one.bin.chunks")));
  EXPECT_FALSE(fs::exists(dir.file("three.bin.chunks")));
}

TEST(Runner, ResumeAfterAPartialStoreGivesTheSameOutput) {
  ScratchDir dir("runner");
  const ToyJob job(params());
  runWithThreads(job, dir.file("whole.bin"), threads(2));
  // A partial store, as a killed run leaves it: some chunks in, one temporary file.
  {
    ChunkStore store = ChunkStore::create(ChunkStore::directoryFor(dir.file("resumed.bin")), job);
    const auto worker = job.makeWorker();
    for (std::int64_t i : {0, 5, 6, 7, 30, 36}) store.put(i, worker->run(i));
  }
  dir.write("resumed.bin.chunks/.tmp-chunk-0000000008.bin.1.0", "partial");
  RunOptions o = threads(3);
  o.resume = true;
  const RunSummary s = runWithThreads(job, dir.file("resumed.bin"), o);
  EXPECT_EQ(s.chunks_resumed, 6);
  EXPECT_EQ(s.chunks_computed, 31);
  EXPECT_EQ(readTextFile(dir.file("whole.bin")), readTextFile(dir.file("resumed.bin")));
}

TEST(Runner, WithoutResumeAnEarlierStoreIsRefused) {
  ScratchDir dir("runner");
  const ToyJob job(params());
  ChunkStore::create(ChunkStore::directoryFor(dir.file("out.bin")), job);
  EXPECT_THROW(runWithThreads(job, dir.file("out.bin"), threads(2)), Error);
}

TEST(Runner, KeepChunksKeepsTheStore) {
  ScratchDir dir("runner");
  RunOptions o = threads(2);
  o.keep_chunks = true;
  runWithThreads(ToyJob(params()), dir.file("out.bin"), o);
  std::vector<std::string> warnings;
  const ChunkStore store = ChunkStore::resume(dir.file("out.bin.chunks"), ToyJob(params()), &warnings);
  EXPECT_EQ(store.storedCount(), 37);
}

TEST(Runner, AWorkerErrorEndsTheRunWithThatError) {
  ScratchDir dir("runner");
  ToyParams p = params();
  p.fail_at = 11;
  for (int n : {1, 3}) {
    try {
      runWithThreads(ToyJob(p), dir.file("out" + std::to_string(n) + ".bin"), threads(n));
      ADD_FAILURE() << "no error with " << n << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("chunk 11 fails on purpose"), std::string::npos)
          << e.what();
    }
    // No output; the chunks computed stay in the store for a resume (one thread takes the
    // chunks in order: at most chunks 0 to 10 before chunk 11 fails).
    EXPECT_FALSE(fs::exists(dir.file("out" + std::to_string(n) + ".bin")));
    const ChunkStore kept = ChunkStore::resume(dir.file("out" + std::to_string(n) + ".bin.chunks"),
                                               ToyJob(p), nullptr);
    EXPECT_GT(kept.storedCount(), 0) << n << " threads";
    if (n == 1) {
      EXPECT_LE(kept.storedCount(), 11);
    }
  }
}

// A toy job whose worker moves the chunk store away when it reaches chunk 5: the writes fail.
class StoreRemovingJob : public ToyJob {
 public:
  StoreRemovingJob(const ToyParams& p, std::string store) : ToyJob(p), store_(std::move(store)) {}
  std::unique_ptr<ChunkWorker> makeWorker() const override {
    struct Worker : ChunkWorker {
      std::unique_ptr<ChunkWorker> toy;
      std::string store;
      ChunkBytes run(std::int64_t index) override {
        if (index == 5) fs::rename(store, store + ".gone");
        return toy->run(index);
      }
    };
    auto w = std::make_unique<Worker>();
    w->toy = ToyJob::makeWorker();
    w->store = store_;
    return w;
  }

 private:
  std::string store_;
};

TEST(Runner, AStoreWriteErrorEndsTheRunWithThatError) {
  ScratchDir dir("runner");
  const StoreRemovingJob job(params(), dir.file("out.bin.chunks"));
  try {
    runWithThreads(job, dir.file("out.bin"), threads(2));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(e.file().find("out.bin.chunks"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.file("out.bin")));
}

TEST(Runner, ProgressCountsEveryChunk) {
  ScratchDir dir("runner");
  RunOptions o = threads(3);
  std::int64_t calls = 0, last = 0;
  o.progress = [&](const RunSummary& so_far) {
    ++calls;
    last = so_far.chunks_computed + so_far.chunks_resumed;
    EXPECT_EQ(so_far.chunks, 37);
  };
  runWithThreads(ToyJob(params()), dir.file("out.bin"), o);
  EXPECT_EQ(calls, 37);
  EXPECT_EQ(last, 37);
}

}  // namespace
}  // namespace cyclik::batch
