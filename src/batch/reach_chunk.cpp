// A reachability-map chunk (one x-row of voxels) as bytes: little-endian whatever the host,
// doubles as their IEEE 754 bit patterns.

#include <string>

#include "byte_codec.hpp"
#include "cyclik/batch/reach_job.hpp"

namespace cyclik::batch {
namespace {

constexpr char kMagic[4] = {'C', 'K', 'R', 'C'};
constexpr std::uint32_t kVersion = 1;

}  // namespace

ChunkBytes encodeReachChunk(const ReachChunk& c) {
  ChunkBytes out;
  const size_t bytes_per_voxel = static_cast<size_t>((c.poses_per_voxel + 7) / 8);
  out.reserve(72 + static_cast<size_t>(c.voxels) * (18 + (c.has_reached ? bytes_per_voxel : 0)));
  ByteWriter w(out);
  for (char m : kMagic) w.uint(static_cast<std::uint8_t>(m), 1);
  w.uint(kVersion, 4);
  w.uint(static_cast<std::uint64_t>(c.index), 8);
  w.uint(static_cast<std::uint32_t>(c.voxels), 4);
  w.uint(static_cast<std::uint32_t>(c.poses_per_voxel), 4);
  w.uint(c.has_reached ? 1 : 0, 1);
  for (std::int64_t s : {c.rejected_by_voxel, c.rejected_by_pose, c.solves, c.reached_poses,
                         c.ik_attempts}) {
    w.uint(static_cast<std::uint64_t>(s), 8);
  }
  for (int v = 0; v < c.voxels; ++v) {
    const auto i = static_cast<size_t>(v);
    w.uint(c.count[i], 2);
    w.f64(c.manipulability_mean[i]);
    w.f64(c.manipulability_max[i]);
  }
  if (c.has_reached) w.raw(c.reached.data(), c.reached.size());
  return out;
}

ReachChunk decodeReachChunk(const ChunkBytes& bytes, std::int64_t index, int voxels,
                            int poses_per_voxel) {
  ByteReader r(bytes, "reach chunk " + std::to_string(index), "the chunk result ");
  for (char m : kMagic) {
    if (r.uint(1) != static_cast<std::uint8_t>(m)) r.fail("is not a reach chunk (no magic CKRC)");
  }
  const std::uint64_t version = r.uint(4);
  if (version != kVersion) r.fail("has format version " + std::to_string(version) + ", not 1");
  ReachChunk c;
  c.index = static_cast<std::int64_t>(r.uint(8));
  c.voxels = static_cast<int>(r.uint(4));
  c.poses_per_voxel = static_cast<int>(r.uint(4));
  c.has_reached = r.uint(1) != 0;
  if (c.index != index) r.fail("is the result of chunk " + std::to_string(c.index));
  if (c.voxels != voxels || c.poses_per_voxel != poses_per_voxel) {
    r.fail("has " + std::to_string(c.voxels) + " voxels of " + std::to_string(c.poses_per_voxel) +
           " poses, the job " + std::to_string(voxels) + " of " + std::to_string(poses_per_voxel));
  }
  for (std::int64_t* s : {&c.rejected_by_voxel, &c.rejected_by_pose, &c.solves, &c.reached_poses,
                          &c.ik_attempts}) {
    *s = static_cast<std::int64_t>(r.uint(8));
  }
  const auto n = static_cast<size_t>(voxels);
  c.count.resize(n);
  c.manipulability_mean.resize(n);
  c.manipulability_max.resize(n);
  for (size_t v = 0; v < n; ++v) {
    c.count[v] = static_cast<std::uint16_t>(r.uint(2));
    c.manipulability_mean[v] = r.f64();
    c.manipulability_max[v] = r.f64();
    if (c.count[v] > poses_per_voxel) r.fail("counts more poses than a voxel has");
  }
  if (c.has_reached) {
    const size_t want = n * static_cast<size_t>((poses_per_voxel + 7) / 8);
    const std::uint8_t* reached = r.raw(want);
    c.reached.assign(reached, reached + want);
  }
  if (r.left() != 0) r.fail("has " + std::to_string(r.left()) + " bytes too many");
  return c;
}

}  // namespace cyclik::batch
