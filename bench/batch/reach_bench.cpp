// reach_bench: the reachability map job on threads of one process, without the batch runner:
// chunks handed out by an atomic counter, the results kept in memory. Prints chunks/s, IK
// solves/s, the share of poses rejected before IK and reached, and (with --stride S, every S-th
// chunk computed) the projected time of the whole map. With --stride 1 and --out, writes the
// map (and --png its picture).
//
//   reach_bench [--urdf FILE] [--tip LINK] [--resolution M] [--directions N] [--rolls K]
//               [--attempts A] [--threads T] [--stride S] [--self auto|on|off] [--seed N]
//               [--rows-per-chunk R] [--out MAP.h5] [--png FILE]
// Default: the UR5 (models/third_party/ur5, tip tool0), 2 cm, 32 directions, 2 threads,
// every 20th chunk.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "cyclik/batch/reach_job.hpp"

using namespace cyclik;
using namespace cyclik::batch;

int main(int argc, char** argv) {
  ReachMapSpec spec;
  spec.urdf = std::string(CYCLIK_ROBOTS_DIR) + "/ur5/ur5.urdf";
  spec.chain.tip_link = "tool0";
  spec.resolution = 0.02;
  spec.directions = 32;
  int threads = 2;
  std::int64_t stride = 20;
  std::string out, png;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string key = argv[a], value = argv[a + 1];
    if (key == "--urdf") spec.urdf = value;
    else if (key == "--tip") spec.chain.tip_link = value;
    else if (key == "--base") spec.chain.base_link = value;
    else if (key == "--resolution") spec.resolution = std::atof(value.c_str());
    else if (key == "--directions") spec.directions = std::atoi(value.c_str());
    else if (key == "--rolls") spec.rolls = std::atoi(value.c_str());
    else if (key == "--attempts") spec.attempts = std::atoi(value.c_str());
    else if (key == "--threads") threads = std::atoi(value.c_str());
    else if (key == "--stride") stride = std::atoll(value.c_str());
    else if (key == "--seed") spec.seed = std::strtoull(value.c_str(), nullptr, 10);
    else if (key == "--scene") spec.scene = value;
    else if (key == "--rows-per-chunk") spec.rows_per_chunk = std::atoi(value.c_str());
    else if (key == "--self") {
      spec.self_collision = value == "on"    ? ReachCollision::kOn
                            : value == "off" ? ReachCollision::kOff
                                             : ReachCollision::kAuto;
    } else if (key == "--out") out = value;
    else if (key == "--png") png = value;
    else {
      std::fprintf(stderr, "reach_bench: unknown option %s\n", key.c_str());
      return 2;
    }
  }
  try {
    spec.png = png;
    const auto t_load = std::chrono::steady_clock::now();
    const ReachJob job(spec);
    const double load_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_load).count();
    const ReachGrid& g = job.grid();
    std::printf("robot %s, grid %lld x %lld x %lld at %.3f m, %d orientations, attempts %d, "
                "self collision %s, load %.2f s\n",
                job.model().name().c_str(), static_cast<long long>(g.size[0]),
                static_cast<long long>(g.size[1]), static_cast<long long>(g.size[2]),
                g.resolution, job.posesPerVoxel(), spec.attempts,
                job.selfCollision() ? "on" : "off", load_s);
    {
      // The balance of the cut: IK queries per chunk (chunkWork()).
      std::int64_t total = 0, most = 0, empty = 0;
      for (std::int64_t c = 0; c < job.chunkCount(); ++c) {
        const std::int64_t w = job.chunkWork(c);
        total += w;
        most = std::max(most, w);
        empty += w == 0 ? 1 : 0;
      }
      std::printf("chunk work: %lld solves in %lld chunks, mean %.0f, max %lld, %lld without "
                  "any\n",
                  static_cast<long long>(total), static_cast<long long>(job.chunkCount()),
                  static_cast<double>(total) / job.chunkCount(), static_cast<long long>(most),
                  static_cast<long long>(empty));
    }
    std::vector<std::int64_t> chunks;
    for (std::int64_t c = 0; c < job.chunkCount(); c += std::max<std::int64_t>(1, stride)) {
      chunks.push_back(c);
    }
    std::vector<ChunkBytes> results(static_cast<size_t>(job.chunkCount()));
    std::atomic<size_t> next{0};
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) {
      pool.emplace_back([&] {
        const auto worker = job.makeWorker();
        for (size_t n = next++; n < chunks.size(); n = next++) {
          results[static_cast<size_t>(chunks[n])] = worker->run(chunks[n]);
        }
      });
    }
    for (std::thread& t : pool) t.join();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::int64_t poses = 0, rv = 0, rp = 0, solves = 0, reached = 0, attempts = 0;
    for (std::int64_t c : chunks) {
      const ReachChunk r =
          decodeReachChunk(results[static_cast<size_t>(c)], c, job.chunkVoxels(c),
                           job.posesPerVoxel());
      poses += static_cast<std::int64_t>(job.chunkVoxels(c)) * job.posesPerVoxel();
      rv += r.rejected_by_voxel;
      rp += r.rejected_by_pose;
      solves += r.solves;
      reached += r.reached_poses;
      attempts += r.ik_attempts;
    }
    const double share = static_cast<double>(chunks.size()) / static_cast<double>(job.chunkCount());
    std::printf("%zu of %lld chunks on %d threads in %.2f s: %.1f chunks/s, %.0f solves/s\n",
                chunks.size(), static_cast<long long>(job.chunkCount()), threads, seconds,
                chunks.size() / seconds, solves / seconds);
    std::printf("poses %lld: rejected by voxel %.1f%%, by pose %.1f%%, solved %lld (%.1f%%), "
                "reached %lld (%.1f%% of poses, %.1f%% of solves), %.2f attempts/solve\n",
                static_cast<long long>(poses), 100.0 * rv / poses, 100.0 * rp / poses,
                static_cast<long long>(solves), 100.0 * solves / poses,
                static_cast<long long>(reached), 100.0 * reached / poses,
                100.0 * reached / std::max<std::int64_t>(1, solves),
                static_cast<double>(attempts) / std::max<std::int64_t>(1, solves));
    std::printf("projected full map on %d threads: %.0f s (%.1f min)\n", threads,
                seconds / share, seconds / share / 60.0);
    if (!out.empty()) {
      if (stride != 1) {
        std::fprintf(stderr, "reach_bench: --out needs --stride 1\n");
        return 2;
      }
      job.assemble([&](std::int64_t c) { return results[static_cast<size_t>(c)]; }, out);
      std::printf("map written to %s\n", out.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reach_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
