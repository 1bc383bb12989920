// The problems of `cyclik batch plan`: MotionBenchMaker folders and cyclik's JSON list.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cyclik/batch/plan_batch.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/format.hpp"
#include "cyclik/kinematics/kinematic_model.hpp"
#include "cyclik/urdf/urdf_loader.hpp"

namespace cyclik::batch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The files of `dir` whose name ends in `extension`, sorted.
std::vector<fs::path> filesWithExtension(const fs::path& dir, const std::string& extension) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == extension) found.push_back(e.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

/// The folder's robot files: its only .urdf and only .srdf (if any), else its parent's.
PlanRobot robotOfFolder(const fs::path& folder, const PlanRobot& given) {
  PlanRobot robot = given;
  if (!robot.urdf.empty()) return robot;
  for (const fs::path& dir : {folder, folder.parent_path()}) {
    const std::vector<fs::path> urdfs = filesWithExtension(dir, ".urdf");
    if (urdfs.size() > 1) {
      throw Error(folder.string(), "robot",
                  "several .urdf files in " + inQuotes(dir.string()) + ": give the robot (--urdf)");
    }
    if (urdfs.empty()) continue;
    robot.urdf = urdfs.front().string();
    const std::vector<fs::path> srdfs = filesWithExtension(dir, ".srdf");
    if (robot.srdf.empty() && srdfs.size() == 1) robot.srdf = srdfs.front().string();
    return robot;
  }
  throw Error(folder.string(), "robot",
              "no .urdf file in the folder or its parent: give the robot (--urdf)");
}

/// The index of `robot` in `robots`, added if new.
int robotIndex(std::vector<PlanRobot>& robots, const PlanRobot& robot) {
  for (size_t i = 0; i < robots.size(); ++i) {
    const PlanRobot& r = robots[i];
    if (r.urdf == robot.urdf && r.srdf == robot.srdf && r.chain.base_link == robot.chain.base_link &&
        r.chain.tip_link == robot.chain.tip_link && r.chain.length == robot.chain.length &&
        r.package_dirs == robot.package_dirs && r.group == robot.group &&
        r.joint_values == robot.joint_values) {
      return static_cast<int>(i);
    }
  }
  robots.push_back(robot);
  return static_cast<int>(robots.size()) - 1;
}

// ---- the JSON list ----

/// Reads one list; every error names the list file and the element.
class ListReader {
 public:
  explicit ListReader(const std::string& path) : path_(path), dir_(fs::path(path).parent_path()) {}

  PlanProblemSet read() {
    json root;
    try {
      root = json::parse(readTextFile(path_));
    } catch (const json::exception& e) {
      fail("", std::string("not valid JSON: ") + e.what());
    }
    if (!root.is_object()) fail("", "the list must be a JSON object");
    for (const auto& item : root.items()) {
      static const std::set<std::string> keys = {"robot", "group", "time_limit", "problems"};
      if (keys.count(item.key()) == 0) fail(item.key(), "unknown key (robot, group, time_limit, problems)");
    }
    std::optional<PlanRobot> shared;
    if (root.contains("robot")) shared = robot(root["robot"], "robot");
    const std::string group =
        root.contains("group") ? text(root["group"], "group") : fs::path(path_).stem().string();
    const double time_limit = root.contains("time_limit") ? seconds(root["time_limit"], "time_limit") : 0.0;
    if (!root.contains("problems") || !root["problems"].is_array() || root["problems"].empty()) {
      fail("problems", "a non-empty array of problems is required");
    }
    PlanProblemSet set;
    std::set<std::string> ids;
    const json& problems = root["problems"];
    for (size_t i = 0; i < problems.size(); ++i) {
      const json& p = problems[i];
      std::string where = "problems[" + std::to_string(i) + "]";
      if (!p.is_object()) fail(where, "a problem must be a JSON object");
      for (const auto& item : p.items()) {
        static const std::set<std::string> keys = {"id",    "group",   "robot", "scene",
                                                   "request", "start", "goal",  "time_limit"};
        if (keys.count(item.key()) == 0) {
          fail(where + "." + item.key(),
               "unknown key (id, group, robot, scene, request, start, goal, time_limit)");
        }
      }
      PlanProblem problem;
      problem.source = path_;
      problem.id = p.contains("id") ? text(p["id"], where + ".id") : std::to_string(i);
      if (problem.id.empty()) fail(where + ".id", "an id must not be empty");
      where += " " + inQuotes(problem.id);
      if (!ids.insert(problem.id).second) fail(where, "the id is given twice");
      problem.group = p.contains("group") ? text(p["group"], where + ".group") : group;
      PlanRobot r;
      if (p.contains("robot")) {
        r = robot(p["robot"], where + ".robot");
      } else if (shared) {
        r = *shared;
      } else {
        fail(where, "no robot: give \"robot\" in the list or in the problem");
      }
      problem.robot = robotIndex(set.robots, r);
      const KinematicModel& model = modelOf(r, where);
      if (p.contains("scene")) problem.scene = file(p["scene"], where + ".scene");
      problem.time_limit =
          p.contains("time_limit") ? seconds(p["time_limit"], where + ".time_limit") : time_limit;
      if (p.contains("request")) {
        if (p.contains("start") || p.contains("goal")) {
          fail(where, "give either \"request\" or \"start\" and \"goal\", not both");
        }
        problem.request = file(p["request"], where + ".request");
      } else {
        if (!p.contains("start")) fail(where, "no \"start\" (or \"request\")");
        if (!p.contains("goal")) fail(where, "no \"goal\" (or \"request\")");
        problem.start = joints(p["start"], where + ".start", model);
        goal(p["goal"], where + ".goal", model, problem);
      }
      set.problems.push_back(std::move(problem));
    }
    return set;
  }

 private:
  [[noreturn]] void fail(const std::string& element, const std::string& message) const {
    throw Error(path_, element, message);
  }

  std::string text(const json& v, const std::string& where) const {
    if (!v.is_string()) fail(where, "must be a string");
    return v.get<std::string>();
  }
  double number(const json& v, const std::string& where) const {
    if (!v.is_number()) fail(where, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(where, "must be finite");
    return x;
  }
  double seconds(const json& v, const std::string& where) const {
    const double s = number(v, where);
    if (!(s > 0.0)) fail(where, "a time limit must be positive");
    return s;
  }
  std::vector<double> numbers(const json& v, const std::string& where, size_t count) const {
    if (!v.is_array()) fail(where, "must be an array of numbers");
    if (count > 0 && v.size() != count) {
      fail(where, std::to_string(v.size()) + " values, " + std::to_string(count) + " expected");
    }
    std::vector<double> out;
    for (size_t i = 0; i < v.size(); ++i) out.push_back(number(v[i], where + "[" + std::to_string(i) + "]"));
    return out;
  }
  /// A file name relative to the list's folder, which must exist.
  std::string file(const json& v, const std::string& where) const {
    const std::string name = text(v, where);
    const fs::path path = fs::path(name).is_absolute() ? fs::path(name) : dir_ / name;
    if (!fs::is_regular_file(path)) fail(where, "no file " + inQuotes(path.string()));
    return path.string();
  }

  PlanRobot robot(const json& v, const std::string& where) const {
    if (!v.is_object()) fail(where, "a robot must be a JSON object");
    PlanRobot r;
    for (const auto& item : v.items()) {
      const std::string& key = item.key();
      const std::string at = where + "." + key;
      if (key == "urdf") {
        r.urdf = file(item.value(), at);
      } else if (key == "srdf") {
        r.srdf = file(item.value(), at);
      } else if (key == "base") {
        r.chain.base_link = text(item.value(), at);
      } else if (key == "tip") {
        r.chain.tip_link = text(item.value(), at);
      } else if (key == "package_dirs") {
        if (!item.value().is_array()) fail(at, "must be an array of folder names");
        for (const json& d : item.value()) {
          const std::string name = text(d, at);
          r.package_dirs.push_back(fs::path(name).is_absolute() ? name : (dir_ / name).string());
        }
      } else {
        fail(at, "unknown key (urdf, srdf, base, tip, package_dirs)");
      }
    }
    if (r.urdf.empty()) fail(where, "no \"urdf\"");
    return r;
  }

  /// The chain of `r`, loaded once (the errors of the loader name the URDF).
  const KinematicModel& modelOf(const PlanRobot& r, const std::string& where) {
    const std::string key = r.urdf + "\n" + r.chain.base_link + "\n" + r.chain.tip_link;
    auto it = models_.find(key);
    if (it == models_.end()) {
      try {
        it = models_.emplace(key, loadUrdfModel(r.urdf, r.chain)).first;
      } catch (const Error& e) {
        fail(where + ".robot", std::string("the robot does not load: ") + e.what());
      }
    }
    return it->second;
  }

  /// Joint values: an array in the chain's variable order, or an object naming every variable.
  VectorXd joints(const json& v, const std::string& where, const KinematicModel& model) const {
    const auto& variables = model.variables();
    const int n = model.nq();
    VectorXd q(n);
    if (v.is_array()) {
      if (static_cast<int>(v.size()) != n) {
        fail(where, std::to_string(v.size()) + " joint values, the chain has " +
                        std::to_string(n) + " variables");
      }
      const std::vector<double> values = numbers(v, where, 0);
      for (int i = 0; i < n; ++i) q[i] = values[static_cast<size_t>(i)];
      return q;
    }
    if (!v.is_object()) fail(where, "joint values must be an array or an object {joint: value}");
    std::vector<bool> set(static_cast<size_t>(n), false);
    for (const auto& item : v.items()) {
      int index = -1;
      for (int i = 0; i < n; ++i) {
        if (variables[static_cast<size_t>(i)].name == item.key()) index = i;
      }
      if (index < 0) {
        std::string names;
        for (const auto& var : variables) names += (names.empty() ? "" : ", ") + var.name;
        fail(where, "unknown joint " + inQuotes(item.key()) + " (the chain's variables: " + names + ")");
      }
      q[index] = number(item.value(), where + "." + item.key());
      set[static_cast<size_t>(index)] = true;
    }
    for (int i = 0; i < n; ++i) {
      if (!set[static_cast<size_t>(i)]) {
        fail(where, "no value for joint " + inQuotes(variables[static_cast<size_t>(i)].name));
      }
    }
    return q;
  }

  /// "goal": {"q": joints} and/or {"xyz": [x, y, z], "rpy": [r, p, y] (degrees) or
  /// "quaternion": [w, x, y, z]}.
  void goal(const json& v, const std::string& where, const KinematicModel& model,
            PlanProblem& problem) const {
    if (!v.is_object()) fail(where, "a goal must be a JSON object");
    for (const auto& item : v.items()) {
      static const std::set<std::string> keys = {"q", "xyz", "rpy", "quaternion"};
      if (keys.count(item.key()) == 0) fail(where + "." + item.key(), "unknown key (q, xyz, rpy, quaternion)");
    }
    if (v.contains("q")) problem.goal_q = joints(v["q"], where + ".q", model);
    if (v.contains("xyz")) {
      const std::vector<double> xyz = numbers(v["xyz"], where + ".xyz", 3);
      Isometry3d X = Isometry3d::Identity();
      X.translation() = Vector3d(xyz[0], xyz[1], xyz[2]);
      if (v.contains("rpy") && v.contains("quaternion")) fail(where, "give rpy or quaternion, not both");
      if (v.contains("rpy")) {
        const std::vector<double> rpy = numbers(v["rpy"], where + ".rpy", 3);
        const double k = M_PI / 180.0;
        X.linear() = (Eigen::AngleAxisd(k * rpy[2], Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(k * rpy[1], Vector3d::UnitY()) *
                      Eigen::AngleAxisd(k * rpy[0], Vector3d::UnitX()))
                         .toRotationMatrix();
      } else if (v.contains("quaternion")) {
        const std::vector<double> w = numbers(v["quaternion"], where + ".quaternion", 4);
        Eigen::Quaterniond quat(w[0], w[1], w[2], w[3]);
        if (std::abs(quat.norm() - 1.0) > 1e-3) fail(where + ".quaternion", "its norm must be 1");
        X.linear() = quat.normalized().toRotationMatrix();
      } else {
        fail(where, "a pose goal needs its orientation: \"rpy\" (degrees) or \"quaternion\"");
      }
      problem.goal_pose = X;
    } else if (v.contains("rpy") || v.contains("quaternion")) {
      fail(where, "an orientation without \"xyz\"");
    }
    if (!problem.goal_q && !problem.goal_pose) {
      fail(where, "a goal needs \"q\" (joint values) or \"xyz\" with \"rpy\" or \"quaternion\"");
    }
  }

  std::string path_;
  fs::path dir_;
  std::map<std::string, KinematicModel> models_;
};

}  // namespace

PlanProblemSet loadMbmProblems(const std::vector<std::string>& folders, const PlanRobot& robot,
                               int first) {
  PlanProblemSet set;
  for (const std::string& name : folders) {
    const fs::path folder = fs::path(name).lexically_normal();
    if (!fs::is_directory(folder)) throw Error(name, "", "not a folder of MBM problems");
    const int r = robotIndex(set.robots, robotOfFolder(folder, robot));
    // The group: the folder's own name (a trailing slash dropped).
    std::string group = folder.filename().string();
    if (group.empty()) group = folder.parent_path().filename().string();
    int count = 0;
    for (const fs::path& request : filesWithExtension(folder, ".yaml")) {
      const std::string stem = request.stem().string();
      if (stem.rfind("request", 0) != 0) continue;
      if (first > 0 && count == first) break;
      const std::string number = stem.substr(7);
      const fs::path scene = folder / ("scene" + number + ".yaml");
      if (!fs::is_regular_file(scene)) {
        throw Error(request.string(), "", "no scene " + inQuotes(scene.filename().string()) +
                                              " beside the request");
      }
      ++count;
      PlanProblem problem;
      problem.id = group + "/" + number;
      problem.group = group;
      problem.robot = r;
      problem.scene = scene.string();
      problem.request = request.string();
      problem.source = request.string();
      set.problems.push_back(std::move(problem));
    }
    if (count == 0) throw Error(name, "", "no requestNNNN.yaml files in the folder");
  }
  return set;
}

PlanProblemSet loadPlanProblemList(const std::string& json_path) {
  return ListReader(json_path).read();
}

}  // namespace cyclik::batch
