#pragma once

// A toy batch job for the runner's tests and benchmark: chunk i holds a pseudo-random number of
// items (from the seed), each `cost` rounds of xorshift, its result 8 bytes; the payloads vary
// in size and cost like a reachability map's chunks. Optionally each chunk also sleeps (to give
// a kill-and-resume test time) and one chunk's worker throws (the error path).

#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "cyclik/batch/job.hpp"
#include "cyclik/kinematics/error.hpp"

namespace cyclik::test {

struct ToyParams {
  std::int64_t chunks = 40;
  std::int64_t max_items = 50;  ///< items per chunk: 1 .. max_items
  std::int64_t cost = 1000;     ///< xorshift rounds per item
  std::uint64_t seed = 1;
  int sleep_ms = 0;             ///< per chunk, beside the cost (not in the fingerprint)
  std::int64_t fail_at = -1;    ///< the worker throws on this chunk (not in the fingerprint)
};

inline std::uint64_t toyMix(std::uint64_t x) {  // splitmix64's finalizer
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class ToyWorker : public batch::ChunkWorker {
 public:
  explicit ToyWorker(const ToyParams& p) : p_(p) {}
  batch::ChunkBytes run(std::int64_t index) override {
    if (index == p_.fail_at) {
      throw std::runtime_error("toy worker: chunk " + std::to_string(index) + " fails on purpose");
    }
    if (p_.sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(p_.sleep_ms));
    const std::int64_t items = itemsOf(p_, index);
    batch::ChunkBytes out;
    out.reserve(static_cast<std::size_t>(items) * 8);
    for (std::int64_t j = 0; j < items; ++j) {
      std::uint64_t x = toyMix(p_.seed ^ toyMix(static_cast<std::uint64_t>(index) * 1000003u + j)) | 1;
      for (std::int64_t r = 0; r < p_.cost; ++r) {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
      }
      for (int b = 0; b < 8; ++b) out.push_back(static_cast<std::uint8_t>(x >> (8 * b)));
    }
    return out;
  }
  static std::int64_t itemsOf(const ToyParams& p, std::int64_t index) {
    return 1 + static_cast<std::int64_t>(toyMix(p.seed * 7919 + static_cast<std::uint64_t>(index)) %
                                         static_cast<std::uint64_t>(p.max_items));
  }

 private:
  ToyParams p_;
};

class ToyJob : public batch::Job {
 public:
  explicit ToyJob(const ToyParams& p) : p_(p) {
    if (p.chunks < 0 || p.max_items < 1 || p.cost < 0) throw std::invalid_argument("toy job: bad parameters");
  }
  std::string kind() const override { return "toy"; }
  std::string fingerprint() const override {
    return "toy\nchunks " + std::to_string(p_.chunks) + "\nitems " + std::to_string(p_.max_items) +
           "\ncost " + std::to_string(p_.cost) + "\nseed " + std::to_string(p_.seed) + "\n";
  }
  std::int64_t chunkCount() const override { return p_.chunks; }
  std::int64_t chunkWork(std::int64_t index) const override { return ToyWorker::itemsOf(p_, index); }
  std::string workUnit() const override { return "items"; }
  std::unique_ptr<batch::ChunkWorker> makeWorker() const override {
    return std::make_unique<ToyWorker>(p_);
  }
  void assemble(const batch::ChunkReader& chunks, const std::string& path) const override {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path, {}, "cannot write the file");
    out << "cyclik toy output\n" << fingerprint();
    for (std::int64_t i = 0; i < p_.chunks; ++i) {
      const batch::ChunkBytes bytes = chunks(i);
      if (static_cast<std::int64_t>(bytes.size()) != 8 * chunkWork(i)) {
        throw Error(path, "chunk " + std::to_string(i), "the result does not decode");
      }
      out << "chunk " << i << " " << bytes.size() << "\n";
      out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    }
    if (!out.flush()) throw Error(path, {}, "cannot write the file");
  }

 private:
  ToyParams p_;
};

}  // namespace cyclik::test
