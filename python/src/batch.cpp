// Bindings of cyclik::batch: the reachability map file read into NumPy arrays, and a map
// computed on one thread (the `cyclik batch reach` tool spreads the same job over threads and
// MPI ranks).

#include <pybind11/numpy.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "cyclik/batch/reach_job.hpp"
#include "cyclik/batch/reach_map.hpp"

namespace cyclik::python {
namespace {

template <class T>
py::array_t<T> arrayOf(const std::vector<T>& values, const std::vector<py::ssize_t>& shape) {
  py::array_t<T> a(shape);
  if (!values.empty()) std::memcpy(a.mutable_data(), values.data(), values.size() * sizeof(T));
  return a;
}

py::dict reachMapDict(const batch::ReachMap& map) {
  const std::vector<py::ssize_t> shape = {static_cast<py::ssize_t>(map.grid.size[0]),
                                          static_cast<py::ssize_t>(map.grid.size[1]),
                                          static_cast<py::ssize_t>(map.grid.size[2])};
  py::dict d;
  d["count"] = arrayOf(map.count, shape);
  d["fraction"] = arrayOf(map.fraction, shape);
  d["manipulability_mean"] = arrayOf(map.manipulability_mean, shape);
  d["manipulability_max"] = arrayOf(map.manipulability_max, shape);
  std::vector<double> q;
  for (const Eigen::Quaterniond& o : map.orientations) q.insert(q.end(), {o.w(), o.x(), o.y(), o.z()});
  d["orientations"] = arrayOf(q, {static_cast<py::ssize_t>(map.orientations.size()), 4});
  if (map.hasReachedBits()) {
    std::vector<py::ssize_t> bits = shape;
    bits.push_back(map.reachedBytesPerVoxel());
    d["reached"] = arrayOf(map.reached, bits);
  } else {
    d["reached"] = py::none();
  }
  d["grid_origin"] = map.grid.origin;
  d["resolution"] = map.grid.resolution;
  d["size"] = py::make_tuple(map.grid.size[0], map.grid.size[1], map.grid.size[2]);
  const batch::ReachMapInfo& i = map.info;
  py::dict a;
  a["library_version"] = i.library_version;
  a["robot"] = i.robot;
  a["urdf"] = i.urdf;
  a["urdf_digest"] = i.urdf_digest;
  a["base_link"] = i.base_link;
  a["tip_link"] = i.tip_link;
  a["scene"] = i.scene;
  a["scene_digest"] = i.scene_digest;
  a["directions"] = i.directions;
  a["rolls"] = i.rolls;
  a["position_tolerance"] = i.position_tolerance;
  a["orientation_tolerance"] = i.orientation_tolerance;
  a["attempts"] = i.attempts;
  a["seed"] = i.seed;
  a["self_collision"] = i.self_collision;
  a["world_collision"] = i.world_collision;
  a["reach_centre"] = i.reach_centre;
  a["reach_radius"] = i.reach_radius;
  a["poses"] = i.poses;
  a["rejected_by_voxel"] = i.rejected_by_voxel;
  a["rejected_by_pose"] = i.rejected_by_pose;
  a["solves"] = i.solves;
  a["reached_poses"] = i.reached_poses;
  a["ik_attempts"] = i.ik_attempts;
  d["attributes"] = a;
  return d;
}

batch::ReachCollision collisionOf(const std::string& value) {
  if (value == "auto") return batch::ReachCollision::kAuto;
  if (value == "on") return batch::ReachCollision::kOn;
  if (value == "off") return batch::ReachCollision::kOff;
  throw std::invalid_argument("self_collision: 'auto', 'on' or 'off', not '" + value + "'");
}

}  // namespace

void bindBatch(py::module_& m) {
  m.def(
      "read_reach_map", [](const std::string& path) { return reachMapDict(batch::readReachMap(path)); },
      py::arg("path"),
      "A reachability map file (`cyclik batch reach`) as a dict: the NumPy arrays 'count' "
      "(uint16), 'fraction', 'manipulability_mean', 'manipulability_max' (float64), each of "
      "the grid's shape (nx, ny, nz) with element [i, j, k] at grid_origin + resolution * (i, "
      "j, k) in the base frame; 'orientations' (P x 4 quaternions w, x, y, z); 'reached' "
      "(uint8 bits, (nx, ny, nz, ceil(P / 8)), or None); 'grid_origin', 'resolution', 'size'; "
      "'attributes' (robot, digests, tolerances, seed, library version, statistics). Raises "
      "cyclik.Error naming the file for a file that is not a cyclik map (missing, not HDF5, "
      "truncated, foreign, misshapen).");
  m.def(
      "make_reach_map",
      [](const std::string& urdf, const std::string& out, const std::string& base,
         const std::string& tip, double resolution, int directions, int rolls, int attempts,
         std::uint64_t seed, const std::string& scene, const std::string& self_collision,
         bool reached_bits, const std::string& png) {
        batch::ReachMapSpec spec;
        spec.urdf = urdf;
        spec.chain.base_link = base;
        spec.chain.tip_link = tip;
        spec.resolution = resolution;
        spec.directions = directions;
        spec.rolls = rolls;
        spec.attempts = attempts;
        spec.seed = seed;
        spec.scene = scene;
        spec.self_collision = collisionOf(self_collision);
        spec.store_reached = reached_bits;
        spec.png = png;
        py::gil_scoped_release release;
        const batch::ReachJob job(spec);
        const auto worker = job.makeWorker();
        std::vector<batch::ChunkBytes> chunks(static_cast<size_t>(job.chunkCount()));
        for (std::int64_t c = 0; c < job.chunkCount(); ++c) chunks[static_cast<size_t>(c)] = worker->run(c);
        job.assemble([&](std::int64_t c) { return chunks[static_cast<size_t>(c)]; }, out);
      },
      py::arg("urdf"), py::arg("out"), py::arg("base") = "", py::arg("tip") = "",
      py::arg("resolution") = 0.05, py::arg("directions") = 32, py::arg("rolls") = 1,
      py::arg("attempts") = 16, py::arg("seed") = 1, py::arg("scene") = "",
      py::arg("self_collision") = "auto", py::arg("reached_bits") = false, py::arg("png") = "",
      "Computes a reachability map on this thread and writes it to `out` (and its picture to "
      "`png`): the job of `cyclik batch reach`, the same file as the tool makes from the same "
      "arguments. For large maps use the tool (threads, MPI). Raises ValueError for bad "
      "arguments, cyclik.Error for files that do not load.");
}

}  // namespace cyclik::python
