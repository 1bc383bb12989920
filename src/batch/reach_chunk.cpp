// A reachability-map chunk (one x-row of voxels) as bytes: little-endian whatever the host,
// doubles as their IEEE 754 bit patterns.

#include <cstring>
#include <string>

#include "cyclik/batch/reach_job.hpp"
#include "cyclik/kinematics/error.hpp"

namespace cyclik::batch {
namespace {

constexpr char kMagic[4] = {'C', 'K', 'R', 'C'};
constexpr std::uint32_t kVersion = 1;

class Writer {
 public:
  explicit Writer(ChunkBytes& out) : out_(out) {}
  void u(std::uint64_t value, int bytes) {
    for (int b = 0; b < bytes; ++b) out_.push_back(static_cast<std::uint8_t>(value >> (8 * b)));
  }
  void f(double value) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    u(bits, 8);
  }

 private:
  ChunkBytes& out_;
};

class Reader {
 public:
  Reader(const ChunkBytes& in, std::int64_t index) : in_(in), index_(index) {}
  std::uint64_t u(int bytes) {
    need(static_cast<size_t>(bytes));
    std::uint64_t value = 0;
    for (int b = 0; b < bytes; ++b) value |= static_cast<std::uint64_t>(in_[at_++]) << (8 * b);
    return value;
  }
  double f() {
    const std::uint64_t bits = u(8);
    double value = 0;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  void need(size_t n) const {
    if (in_.size() - at_ < n) fail("is truncated (" + std::to_string(in_.size()) + " bytes)");
  }
  size_t left() const { return in_.size() - at_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error("", "reach chunk " + std::to_string(index_), "the chunk result " + what);
  }

 private:
  const ChunkBytes& in_;
  std::int64_t index_;
  size_t at_ = 0;
};

}  // namespace

ChunkBytes encodeReachChunk(const ReachChunk& c) {
  ChunkBytes out;
  const size_t bytes_per_voxel = static_cast<size_t>((c.poses_per_voxel + 7) / 8);
  out.reserve(72 + static_cast<size_t>(c.voxels) * (18 + (c.has_reached ? bytes_per_voxel : 0)));
  Writer w(out);
  for (char m : kMagic) w.u(static_cast<std::uint8_t>(m), 1);
  w.u(kVersion, 4);
  w.u(static_cast<std::uint64_t>(c.index), 8);
  w.u(static_cast<std::uint32_t>(c.voxels), 4);
  w.u(static_cast<std::uint32_t>(c.poses_per_voxel), 4);
  w.u(c.has_reached ? 1 : 0, 1);
  for (std::int64_t s : {c.rejected_by_voxel, c.rejected_by_pose, c.solves, c.reached_poses,
                         c.ik_attempts}) {
    w.u(static_cast<std::uint64_t>(s), 8);
  }
  for (int v = 0; v < c.voxels; ++v) {
    const auto i = static_cast<size_t>(v);
    w.u(c.count[i], 2);
    w.f(c.manipulability_mean[i]);
    w.f(c.manipulability_max[i]);
  }
  if (c.has_reached) out.insert(out.end(), c.reached.begin(), c.reached.end());
  return out;
}

ReachChunk decodeReachChunk(const ChunkBytes& bytes, std::int64_t index, int voxels,
                            int poses_per_voxel) {
  Reader r(bytes, index);
  r.need(4);
  for (char m : kMagic) {
    if (r.u(1) != static_cast<std::uint8_t>(m)) r.fail("is not a reach chunk (no magic CKRC)");
  }
  const std::uint64_t version = r.u(4);
  if (version != kVersion) r.fail("has format version " + std::to_string(version) + ", not 1");
  ReachChunk c;
  c.index = static_cast<std::int64_t>(r.u(8));
  c.voxels = static_cast<int>(r.u(4));
  c.poses_per_voxel = static_cast<int>(r.u(4));
  c.has_reached = r.u(1) != 0;
  if (c.index != index) r.fail("is the result of chunk " + std::to_string(c.index));
  if (c.voxels != voxels || c.poses_per_voxel != poses_per_voxel) {
    r.fail("has " + std::to_string(c.voxels) + " voxels of " + std::to_string(c.poses_per_voxel) +
           " poses, the job " + std::to_string(voxels) + " of " + std::to_string(poses_per_voxel));
  }
  for (std::int64_t* s : {&c.rejected_by_voxel, &c.rejected_by_pose, &c.solves, &c.reached_poses,
                          &c.ik_attempts}) {
    *s = static_cast<std::int64_t>(r.u(8));
  }
  const auto n = static_cast<size_t>(voxels);
  c.count.resize(n);
  c.manipulability_mean.resize(n);
  c.manipulability_max.resize(n);
  for (size_t v = 0; v < n; ++v) {
    c.count[v] = static_cast<std::uint16_t>(r.u(2));
    c.manipulability_mean[v] = r.f();
    c.manipulability_max[v] = r.f();
    if (c.count[v] > poses_per_voxel) r.fail("counts more poses than a voxel has");
  }
  if (c.has_reached) {
    const size_t want = n * static_cast<size_t>((poses_per_voxel + 7) / 8);
    r.need(want);
    c.reached.assign(bytes.end() - static_cast<std::ptrdiff_t>(r.left()),
                     bytes.end() - static_cast<std::ptrdiff_t>(r.left() - want));
    for (size_t i = 0; i < want; ++i) r.u(1);
  }
  if (r.left() != 0) r.fail("has " + std::to_string(r.left()) + " bytes too many");
  return c;
}

}  // namespace cyclik::batch
