// cyclik._core: collision models from URDF, worlds and scene files, collision checks and
// distances, and collision-free IK.

#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.hpp"
#include "cyclik/collision/allowed_collision_matrix.hpp"
#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_free_ik.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/urdf/urdf_collision.hpp"

namespace cyclik::python {
namespace {

using CollisionModelPtr = std::shared_ptr<CollisionModel>;

/// A CollisionData with a lock: a query made from two Python threads at once on the same data
/// waits (the GIL is released during queries; one data per thread runs in parallel).
struct SharedCollisionData {
  SharedCollisionData(const CollisionModel& model, const CollisionWorld& world)
      : data(model, world), model_id(model.kinematics().id()) {}
  CollisionData data;
  std::mutex mutex;
  std::uint64_t model_id;
  void check(const CollisionModel& model) const {
    if (model.kinematics().id() != model_id) {
      throw std::invalid_argument("the CollisionData was made for another collision model than " +
                                  model.robotName() + "'s: make one for each model");
    }
  }
};

Isometry3d poseOr(const py::object& pose, const char* what) {
  if (pose.is_none()) return Isometry3d::Identity();
  return toIsometry(pose.cast<Eigen::Matrix4d>(), what);
}

CollisionScope scopeOf(bool self, bool world) { return CollisionScope{self, world}; }

py::tuple pairTuple(const CollisionModel& model, const CollisionData& data,
                    const CollisionPair& p) {
  const std::string& a = model.link(p.link).name;
  const std::string b = p.world ? data.obstacleName(p.other) : model.link(p.other).name;
  return py::make_tuple(a, b, p.world);
}

void bindModel(py::module_& m) {
  py::class_<CollisionModel, CollisionModelPtr>(
      m, "CollisionModel",
      "The collision geometry of a robot (FCL on meshes read with assimp) and its "
      "allowed-collision matrix (load_collision_model()).")
      .def_property_readonly("robot_name", &CollisionModel::robotName)
      .def_property_readonly("source", &CollisionModel::source)
      .def_property_readonly(
          "kinematics",
          [](const CollisionModel& c) { return std::make_shared<KinematicModel>(c.kinematics()); },
          "the kinematic model it was built for (shares its identity)")
      .def_property_readonly("link_names",
                             [](const CollisionModel& c) {
                               std::vector<std::string> names;
                               for (const CollisionLink& l : c.links()) names.push_back(l.name);
                               return names;
                             })
      .def_property_readonly("num_shapes", [](const CollisionModel& c) { return c.shapes().size(); })
      .def_property_readonly("num_meshes", &CollisionModel::numMeshes)
      .def_property_readonly("anchored", &CollisionModel::anchored)
      .def_property_readonly("num_allowed_pairs",
                             [](const CollisionModel& c) { return c.allowedCollisions().count(); })
      .def(
          "with_sampled_allowed_collisions",
          [](const CollisionModel& c, int samples, std::uint64_t seed) {
            py::gil_scoped_release release;
            Rng rng(seed);
            AcmGenerationOptions options;
            options.samples = samples;
            return std::make_shared<CollisionModel>(
                c.withAllowedCollisions(generateAllowedCollisionMatrix(c, rng, options)));
          },
          py::arg("samples") = 2000, py::arg("seed") = 1,
          "A copy whose allowed-collision matrix is sampled (MoveIt's way): pairs always or never "
          "in collision over `samples` random configurations are not checked.")
      .def(
          "with_allowed_collisions_file",
          [](const CollisionModel& c, const std::string& path) {
            const AllowedCollisionMatrix file = loadAllowedCollisionMatrix(path, c);
            return std::make_shared<CollisionModel>(
                c.withAllowedCollisions(mergeAllowedCollisions(c.allowedCollisions(), file)));
          },
          py::arg("path"),
          "A copy whose allowed-collision matrix is this one's (a loaded model's: its adjacent "
          "pairs) with the pairs of a matrix file added.",
          py::call_guard<py::gil_scoped_release>())
      .def("__repr__", [](const CollisionModel& c) {
        return "<cyclik.CollisionModel '" + c.robotName() + "', " +
               std::to_string(c.links().size()) + " links, " + std::to_string(c.shapes().size()) +
               " shapes>";
      });

  m.def(
      "load_collision_model",
      [](const std::string& urdf, const KinematicModel& model,
         const std::vector<std::string>& package_dirs, bool visual,
         const std::map<std::string, double>& joint_values) {
        py::gil_scoped_release release;
        UrdfGeometryOptions options;
        options.package_dirs = package_dirs;
        options.visual = visual;
        options.joint_values = joint_values;
        return std::make_shared<CollisionModel>(loadCollisionModel(urdf, model, options));
      },
      py::arg("urdf"), py::arg("model"), py::arg("package_dirs") = std::vector<std::string>(),
      py::arg("visual") = false, py::arg("joint_values") = std::map<std::string, double>(),
      "The collision model of the URDF's <collision> elements (or <visual> ones) for `model`, "
      "loaded from the same file; adjacent links are allowed to touch.");
}

void bindWorld(py::module_& m) {
  py::class_<CollisionWorld>(m, "CollisionWorld",
                             "Obstacles (boxes, cylinders, spheres, meshes) at poses in the base "
                             "frame; load_scene() reads a scene file.")
      .def(py::init<>())
      .def(
          "add_box",
          [](CollisionWorld& w, const std::string& name, const Vector3d& size,
             const py::object& pose) { return w.addBox(name, size, poseOr(pose, "pose")); },
          py::arg("name"), py::arg("size"), py::arg("pose") = py::none(),
          "A box of full side lengths `size` (m) centred at `pose`; returns its index.")
      .def(
          "add_cylinder",
          [](CollisionWorld& w, const std::string& name, double radius, double length,
             const py::object& pose) {
            return w.addCylinder(name, radius, length, poseOr(pose, "pose"));
          },
          py::arg("name"), py::arg("radius"), py::arg("length"), py::arg("pose") = py::none(),
          "A cylinder along the z axis of `pose`.")
      .def(
          "add_sphere",
          [](CollisionWorld& w, const std::string& name, double radius, const py::object& pose) {
            return w.addSphere(name, radius, poseOr(pose, "pose"));
          },
          py::arg("name"), py::arg("radius"), py::arg("pose") = py::none())
      .def(
          "add_mesh",
          [](CollisionWorld& w, const std::string& name, const std::string& path,
             const Vector3d& scale, const py::object& pose) {
            py::gil_scoped_release release;
            return w.addMesh(name, path, scale, poseOr(pose, "pose"));
          },
          py::arg("name"), py::arg("path"), py::arg("scale") = Vector3d::Ones(),
          py::arg("pose") = py::none(), "A mesh file (read with assimp) scaled per axis.")
      .def("__len__", &CollisionWorld::size)
      .def_property_readonly("names",
                             [](const CollisionWorld& w) {
                               std::vector<std::string> names;
                               for (const Obstacle& o : w.obstacles()) names.push_back(o.name);
                               return names;
                             })
      .def(
          "pose", [](const CollisionWorld& w, int i) { return toMatrix(w.obstacle(i).X_BO); },
          py::arg("index"), "The pose (4x4) of obstacle `index`.")
      .def("find", &CollisionWorld::find, py::arg("name"), "The index of an obstacle, or -1.")
      .def_property_readonly("source", &CollisionWorld::source);

  m.def(
      "load_scene",
      [](const std::string& path, const std::vector<std::string>& package_dirs) {
        py::gil_scoped_release release;
        return loadScene(path, SceneOptions{package_dirs});
      },
      py::arg("path"), py::arg("package_dirs") = std::vector<std::string>(),
      "A world from a JSON scene file (cyclik_scene 1). Raises cyclik.Error naming the file and "
      "the obstacle.");
  m.def("save_scene", &saveScene, py::arg("world"), py::arg("path"),
        "Writes the world as a scene file (load_scene() reads it back).",
        py::call_guard<py::gil_scoped_release>());
  m.def("format_scene", &formatScene, py::arg("world"));
}

using DistanceQuery = DistanceResult (*)(const CollisionModel&, CollisionData&,
                                         const KinematicData&, const DistanceOptions&);

/// A distance query at q, the GIL released.
template <DistanceQuery query>
DistanceResult distanceAt(const CollisionModel& model, SharedCollisionData& d,
                          const Eigen::Ref<const VectorXd>& q, bool nearest_points) {
  d.check(model);
  py::gil_scoped_release release;
  std::lock_guard<std::mutex> lock(d.mutex);
  KinematicData& k = d.data.kinematics();
  forwardKinematics(model.kinematics(), k, q);
  return query(model, d.data, k, DistanceOptions{nearest_points});
}

void bindQueries(py::module_& m) {
  py::class_<SharedCollisionData>(m, "CollisionData",
                                  "The per-thread state of collision queries of one model in one "
                                  "world (queries from two threads on one data take turns).")
      .def(py::init([](const CollisionModel& model, const py::object& world) {
             if (world.is_none()) return new SharedCollisionData(model, CollisionWorld());
             return new SharedCollisionData(model, world.cast<const CollisionWorld&>());
           }),
           py::arg("model"), py::arg("world") = py::none(), py::keep_alive<1, 2>())
      .def_property_readonly("num_obstacles",
                             [](const SharedCollisionData& d) { return d.data.numObstacles(); });

  py::class_<DistanceResult>(m, "DistanceResult")
      .def_readonly("distance", &DistanceResult::distance, "m; 0 in contact, inf without pairs")
      .def_readonly("p_B1", &DistanceResult::p_B1, "nearest point on the first body")
      .def_readonly("p_B2", &DistanceResult::p_B2, "nearest point on the second body")
      .def_property_readonly("pair",
                             [](const DistanceResult& r) {
                               return py::make_tuple(r.pair.link, r.pair.other, r.pair.world);
                             },
                             "(link index, other link or obstacle index, other is an obstacle)");

  m.def(
      "is_in_collision",
      [](const CollisionModel& model, SharedCollisionData& d, const Eigen::Ref<const VectorXd>& q,
         bool self, bool world) {
        d.check(model);
        py::gil_scoped_release release;
        std::lock_guard<std::mutex> lock(d.mutex);
        return isInCollision(model, d.data, q, scopeOf(self, world));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("self") = true,
      py::arg("world") = true,
      "True if the robot at q collides with itself (pairs the matrix checks) or the world.");
  m.def(
      "colliding_pairs",
      [](const CollisionModel& model, SharedCollisionData& d, const Eigen::Ref<const VectorXd>& q,
         bool self, bool world) {
        d.check(model);
        std::vector<CollisionPair> pairs;
        {
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> lock(d.mutex);
          pairs = collidingPairs(model, d.data, q, scopeOf(self, world));
        }
        py::list out;
        for (const CollisionPair& p : pairs) out.append(pairTuple(model, d.data, p));
        return out;
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("self") = true,
      py::arg("world") = true,
      "Every pair in collision at q: [(link, other link or obstacle name, other is an obstacle)].");
  m.def("minimum_world_distance", distanceAt<minimumWorldDistance>, py::arg("model"),
        py::arg("data"), py::arg("q"), py::arg("nearest_points") = false,
        "The clearance between the robot at q and the obstacles.");
  m.def("minimum_self_distance", distanceAt<minimumSelfDistance>, py::arg("model"),
        py::arg("data"), py::arg("q"), py::arg("nearest_points") = false,
        "The least distance between links over the pairs self collision checks.");
  m.def(
      "solve_collision_free",
      [](const CollisionModel& model, SharedCollisionData& d, const py::handle& target,
         const py::object& q_start, const IkOptions& options, bool self, bool world) {
        d.check(model);
        const IkTarget t = targetOf(target);
        const VectorXd q0 = startOrDefault(model.kinematics(), q_start);
        py::gil_scoped_release release;
        std::lock_guard<std::mutex> lock(d.mutex);
        IkWorkspace& workspace = threadBuffers(model.kinematics()).workspace;
        return solveCollisionFree(model, d.data, workspace, t, q0, options,
                                  scopeOf(self, world));
      },
      py::arg("model"), py::arg("data"), py::arg("target"), py::arg("q_start") = py::none(),
      py::arg("options") = IkOptions(), py::arg("self") = true, py::arg("world") = true,
      "solve_ik() that rejects solutions in collision: a within-limits, collision-free q.");
}

}  // namespace

void bindCollision(py::module_& m) {
  bindModel(m);
  bindWorld(m);
  bindQueries(m);
}

}  // namespace cyclik::python
