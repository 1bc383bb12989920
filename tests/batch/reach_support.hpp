#pragma once

// Small maps for the reachability-map tests: the UR5 of models/third_party, computed chunk by
// chunk on one worker.

#include <string>
#include <vector>

#include "cyclik/batch/reach_job.hpp"

namespace cyclik::batch::test {

inline const std::string kRobotsDir = CYCLIK_ROBOTS_DIR;

inline ReachMapSpec ur5Spec(double resolution, int directions) {
  ReachMapSpec spec;
  spec.urdf = kRobotsDir + "/ur5/ur5.urdf";
  spec.chain.tip_link = "tool0";
  spec.resolution = resolution;
  spec.directions = directions;
  return spec;
}

/// Every chunk's result, in index order, from one worker.
inline std::vector<ChunkBytes> computeChunks(const ReachJob& job) {
  std::vector<ChunkBytes> chunks;
  const auto worker = job.makeWorker();
  for (std::int64_t c = 0; c < job.chunkCount(); ++c) chunks.push_back(worker->run(c));
  return chunks;
}

inline ReachMap computeMap(const ReachJob& job) {
  const std::vector<ChunkBytes> chunks = computeChunks(job);
  return job.assembleMap([&](std::int64_t c) { return chunks[static_cast<size_t>(c)]; });
}

}  // namespace cyclik::batch::test
