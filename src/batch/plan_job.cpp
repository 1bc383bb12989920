// The planning dataset job of `cyclik batch plan`: its workers plan the problems of a chunk and
// encode the runs; assemble() writes the CSV, the paths and the summary table.

#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <stdlib.h>  // mkdtemp (POSIX)

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "byte_codec.hpp"
#include "cyclik/batch/plan_batch.hpp"
#include "cyclik/collision/collision_world.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/collision/robot_loader.hpp"
#include "cyclik/collision/sphere_model.hpp"
#include "cyclik/kinematics/error.hpp"
#include "cyclik/kinematics/format.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/kinematics/random.hpp"
#include "cyclik/planners/motion_plan_request.hpp"
#include "cyclik/planners/path_check.hpp"
#include "cyclik/planners/plan_statistics.hpp"
#include "cyclik/planners/planning_setup.hpp"

#ifndef CYCLIK_VERSION
#error "CYCLIK_VERSION must be defined (src/batch/CMakeLists.txt)"
#endif

namespace cyclik::batch {
namespace {

namespace fs = std::filesystem;
namespace ob = ompl::base;
using planners::PlanningOptions;
using planners::PlanningSetup;
using planners::PlanRun;

// ---- seeds ----

/// Seed `stream` (0 planner, 1 goal sampler, 2 simplifier) of problem `index`.
std::uint64_t runSeed(std::uint64_t seed, std::int64_t index, std::uint64_t stream) {
  return mixSeed(mixSeed(seed) ^ mixSeed(static_cast<std::uint64_t>(index) * 3 + stream));
}

// ---- the chunk encoding: little-endian fixed-width integers, doubles by their bits ----

constexpr char kMagic[8] = {'c', 'y', 'p', 'l', 'a', 'n', '0', '2'};

/// One run of a chunk, as encoded.
struct RunRecord {
  std::int64_t problem = 0;
  int tier = 0;  // index into PlanJobOptions::tiers
  PlanGoalKind goal = PlanGoalKind::kCartesian;
  int status = 0;  // ob::PlannerStatus::StatusType, or kInvalidProblem
  std::uint32_t seed = 0;
  /// Ended by the planner's solution and, the simplification by its budget (not its time
  /// limit), with a planner seeded by `seed`: the same in every run of the job.
  bool reproducible = false;
  PlanRun run;
  std::string note;  // why the path is invalid, or why the problem could not be set up
  std::vector<VectorXd> path;
};
constexpr int kInvalidProblem = 100;

void encode(ByteWriter& w, const RunRecord& r) {
  w.i64(r.problem);
  w.i64(r.tier);
  w.i64(static_cast<int>(r.goal));
  w.i64(r.status);
  w.u64(r.seed);
  w.u64(r.reproducible);
  w.u64(r.run.solved);
  w.u64(r.run.valid);
  w.f64(r.run.planning_time);
  w.f64(r.run.simplification_time);
  w.f64(r.run.path_length);
  w.i64(r.run.states_checked);
  w.i64(r.run.path_states);
  w.text(r.note);
  w.u64(r.path.size());
  w.u64(r.path.empty() ? 0 : static_cast<std::uint64_t>(r.path.front().size()));
  for (const VectorXd& q : r.path) {
    for (int j = 0; j < q.size(); ++j) w.f64(q[j]);
  }
}

RunRecord decodeRun(ByteReader& in) {
  RunRecord r;
  r.problem = in.i64();
  r.tier = static_cast<int>(in.i64());
  const std::int64_t goal = in.i64();
  if (goal != 0 && goal != 1) in.fail("a goal kind of " + std::to_string(goal));
  r.goal = static_cast<PlanGoalKind>(goal);
  r.status = static_cast<int>(in.i64());
  r.seed = static_cast<std::uint32_t>(in.u64());
  r.reproducible = in.u64() != 0;
  r.run.solved = in.u64() != 0;
  r.run.valid = in.u64() != 0;
  r.run.planning_time = in.f64();
  r.run.simplification_time = in.f64();
  r.run.path_length = in.f64();
  r.run.states_checked = static_cast<long>(in.i64());
  r.run.path_states = static_cast<int>(in.i64());
  r.note = in.text();
  r.run.invalid_reason = r.run.valid ? "" : r.note;
  r.run.problem = static_cast<int>(r.problem);
  r.run.status = static_cast<ob::PlannerStatus::StatusType>(
      r.status == kInvalidProblem ? ob::PlannerStatus::UNKNOWN : r.status);
  const std::uint64_t states = in.u64(), nq = in.u64();
  if (states > (1u << 24) || nq > 1024) in.fail("a path of " + std::to_string(states) + " states");
  r.path.assign(states, VectorXd(static_cast<Eigen::Index>(nq)));
  for (VectorXd& q : r.path) {
    for (Eigen::Index j = 0; j < q.size(); ++j) q[j] = in.f64();
  }
  return r;
}

const char* statusName(int status) {
  switch (status) {
    case ob::PlannerStatus::UNKNOWN: return "unknown";
    case ob::PlannerStatus::INVALID_START: return "invalid_start";
    case ob::PlannerStatus::INVALID_GOAL: return "invalid_goal";
    case ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE: return "unrecognized_goal_type";
    case ob::PlannerStatus::TIMEOUT: return "timeout";
    case ob::PlannerStatus::APPROXIMATE_SOLUTION: return "approximate_solution";
    case ob::PlannerStatus::EXACT_SOLUTION: return "exact_solution";
    case ob::PlannerStatus::CRASH: return "crash";
    case ob::PlannerStatus::ABORT: return "abort";
    case kInvalidProblem: return "invalid_problem";
    default: return "unknown";
  }
}

/// A CSV field, quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string fixed(double x, const char* format) {
  char text[64];
  std::snprintf(text, sizeof text, format, x);
  return text;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// ---- the job ----

/// A robot as one or more problems plan it: its group (or chain), the joints not planned held at
/// the values of the problems' start states.
struct PlanModel {
  LoadedRobot robot;
  std::shared_ptr<const SphereModel> spheres;  // for "tiered"
};

class PlanJob;

class PlanWorker : public ChunkWorker {
 public:
  explicit PlanWorker(const PlanJob& job) : job_(job) {}
  ~PlanWorker() override {
    std::error_code ignored;
    if (!mesh_dir_.empty()) fs::remove_all(mesh_dir_, ignored);
  }
  PlanWorker(const PlanWorker&) = delete;
  PlanWorker& operator=(const PlanWorker&) = delete;
  ChunkBytes run(std::int64_t index) override;

 private:
  void runProblem(std::int64_t index, std::vector<RunRecord>& out);
  /// The worker's own folder for the STL files of MoveIt scenes' inline meshes (made when a
  /// scene first needs it, removed with the worker).
  const std::string& meshDir() {
    if (mesh_dir_.empty()) {
      std::string name = (fs::temp_directory_path() / "cyclik_plan_meshes_XXXXXX").string();
      if (mkdtemp(name.data()) == nullptr) {
        throw Error(name, "", std::string("cannot create a folder for scene meshes: ") +
                                  std::strerror(errno));
      }
      mesh_dir_ = name;
    }
    return mesh_dir_;
  }
  const PlanJob& job_;
  std::string mesh_dir_;
};

class PlanJob : public Job {
 public:
  PlanJob(PlanProblemSet set, const PlanJobOptions& options)
      : set_(std::move(set)), options_(options) {
    checkOptions();
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const bool tiered =
        std::find(options_.tiers.begin(), options_.tiers.end(), "tiered") != options_.tiers.end();
    loadModels(tiered);
    fingerprint_ = makeFingerprint();
  }

  std::string kind() const override { return "plan"; }
  std::string fingerprint() const override { return fingerprint_; }
  std::int64_t chunkCount() const override {
    const auto n = static_cast<std::int64_t>(set_.problems.size());
    return (n + options_.problems_per_chunk - 1) / options_.problems_per_chunk;
  }
  std::int64_t chunkWork(std::int64_t index) const override {
    const auto [begin, end] = chunkRange(index);
    return end - begin;
  }
  std::string workUnit() const override { return "problems"; }
  std::unique_ptr<ChunkWorker> makeWorker() const override {
    return std::make_unique<PlanWorker>(*this);
  }
  void assemble(const ChunkReader& chunks, const std::string& path) const override;

  std::pair<std::int64_t, std::int64_t> chunkRange(std::int64_t index) const {
    if (index < 0 || index >= chunkCount()) {
      throw std::out_of_range("plan job: chunk " + std::to_string(index) + " of " +
                              std::to_string(chunkCount()));
    }
    const std::int64_t k = options_.problems_per_chunk;
    return {index * k, std::min<std::int64_t>((index + 1) * k,
                                              static_cast<std::int64_t>(set_.problems.size()))};
  }
  const PlanProblemSet& set() const { return set_; }
  const PlanJobOptions& options() const { return options_; }
  /// The model problem `index` plans on.
  const PlanModel& modelOf(std::int64_t index) const {
    return models_[static_cast<size_t>(model_of_[static_cast<size_t>(index)])];
  }
  std::vector<std::string> notes() const override { return notes_; }

 private:
  void checkOptions() const {
    const PlanJobOptions& o = options_;
    if (set_.problems.empty()) throw std::invalid_argument("plan job: no problems");
    if (!(o.time_limit > 0.0)) throw std::invalid_argument("plan job: the time limit must be positive");
    if (o.problems_per_chunk < 1) {
      throw std::invalid_argument("plan job: problems per chunk must be positive");
    }
    if (o.tiers.empty() || o.goals.empty()) {
      throw std::invalid_argument("plan job: at least one tier and one goal kind");
    }
    for (const std::string& t : o.tiers) {
      if (t != "meshes" && t != "tiered") {
        throw std::invalid_argument("plan job: tier '" + t + "' (meshes or tiered)");
      }
    }
    static const std::vector<std::string> planners = {"multigoal_rrtconnect", "rrtconnect", "rrt",
                                                      "rrtstar", "prm", "kpiece"};
    if (std::find(planners.begin(), planners.end(), o.planner) == planners.end()) {
      throw std::invalid_argument("plan job: planner '" + o.planner +
                                  "' (multigoal_rrtconnect, rrtconnect, rrt, rrtstar, prm, kpiece)");
    }
    if (o.simplification != "bounded" && o.simplification != "ompl" && o.simplification != "none") {
      throw std::invalid_argument("plan job: simplification '" + o.simplification +
                                  "' (bounded, ompl, none)");
    }
    if (!(o.goal_tolerance > 0.0)) {
      throw std::invalid_argument("plan job: the goal tolerance must be positive");
    }
    for (const PlanProblem& p : set_.problems) {
      if (p.robot < 0 || p.robot >= static_cast<int>(set_.robots.size())) {
        throw std::invalid_argument("plan job: problem '" + p.id + "' names no robot");
      }
      if (p.request.empty() && (p.start.size() == 0 || (!p.goal_q && !p.goal_pose))) {
        throw std::invalid_argument("plan job: problem '" + p.id +
                                    "' has neither a request nor a start and a goal");
      }
    }
  }

  /// The RobotDescription of robot `r` for `group` (empty: its chain) holding `held`.
  static RobotDescription describe(const PlanRobot& r, const std::string& group,
                                   const std::map<std::string, double>& held) {
    RobotDescription d;
    d.urdf = r.urdf;
    d.srdf = r.srdf;
    d.group = group;
    if (group.empty()) {
      d.base_link = r.chain.base_link;
      d.tip_link = r.chain.tip_link;
    }
    d.package_dirs = r.package_dirs;
    d.joint_values = r.joint_values;
    for (const auto& h : held) d.joint_values[h.first] = h.second;
    // Sampled as PlanningSetup samples it (PlanningOptions' acm_samples, acm_rng_seed).
    const PlanningOptions defaults;
    d.acm_samples = defaults.acm_samples;
    d.acm_rng_seed = defaults.acm_rng_seed;
    return d;
  }

  /// One model per robot, group and held values the problems ask for (a request's group_name
  /// where the robot names none, its start state's values of the joints not planned).
  void loadModels(bool tiered) {
    std::map<std::string, int> index_of;  // by robot, group and held values
    const auto modelFor = [&](int robot, const std::string& group,
                              const std::map<std::string, double>& held) {
      std::string key = std::to_string(robot) + "\n" + group;
      for (const auto& h : held) key += "\n" + h.first + "=" + formatNumber(h.second);
      const auto found = index_of.find(key);
      if (found != index_of.end()) return found->second;
      const PlanRobot& r = set_.robots[static_cast<size_t>(robot)];
      PlanModel m;
      m.robot = loadRobot(describe(r, group, held));
      if (tiered) m.spheres = std::make_shared<const SphereModel>(*m.robot.model);
      for (const std::string& w : m.robot.warnings) {
        if (std::find(notes_.begin(), notes_.end(), w) == notes_.end()) notes_.push_back(w);
      }
      models_.push_back(std::move(m));
      index_of[key] = static_cast<int>(models_.size()) - 1;
      return index_of[key];
    };
    for (const PlanProblem& p : set_.problems) {
      const PlanRobot& r = set_.robots[static_cast<size_t>(p.robot)];
      std::string group = r.group;
      planners::MotionPlanRequest request;
      if (!p.request.empty()) {
        try {
          request = planners::loadMotionPlanRequest(p.request);
        } catch (const Error& e) {
          throw Error(e.file(), "problem " + inQuotes(p.id) +
                                    (e.element().empty() ? "" : ", " + e.element()),
                      e.message(), e.hint());
        }
        const bool chain_given = !r.chain.base_link.empty() || !r.chain.tip_link.empty();
        if (group.empty() && !chain_given && !r.srdf.empty()) group = request.group_name;
      }
      const int plain = modelFor(p.robot, group, {});
      std::vector<std::string> ignored;
      const std::map<std::string, double> held =
          heldValuesOf(models_[static_cast<size_t>(plain)].robot, request.start_names,
                       request.start_positions, &ignored);
      if (!ignored.empty()) {  // said once per set of names, not dropped silently
        std::string names;
        for (const std::string& n : ignored) names += (names.empty() ? "" : ", ") + n;
        const std::string note = std::to_string(ignored.size()) +
                                 " joints of the requests' start states do not move in " +
                                 r.urdf + ", their values ignored: " + names;
        if (std::find(notes_.begin(), notes_.end(), note) == notes_.end()) notes_.push_back(note);
      }
      model_of_.push_back(held.empty() ? plain : modelFor(p.robot, group, held));
    }
  }

  std::string makeFingerprint() const {
    const PlanJobOptions& o = options_;
    std::string f = "plan\ncyclik " CYCLIK_VERSION "\n";
    f += "time_limit " + formatNumber(o.time_limit) + "\ntiers";
    for (const std::string& t : o.tiers) f += " " + t;
    f += "\ngoals";
    for (const PlanGoalKind g : o.goals) f += std::string(" ") + goalKindName(g);
    f += "\nplanner " + o.planner + "\nsimplification " + o.simplification + " " +
         formatNumber(o.simplify_time) + "\ngoal_tolerance " + formatNumber(o.goal_tolerance) +
         "\nseed " + std::to_string(o.seed) + "\nkeep_invalid_paths " +
         std::to_string(o.keep_invalid_paths ? 1 : 0) + "\nproblems_per_chunk " +
         std::to_string(o.problems_per_chunk) + "\n";
    // Files by their contents, not their paths (the same data elsewhere is the same job).
    std::map<std::string, std::string> digests;
    const auto digest = [&](const std::string& file) -> const std::string& {
      auto it = digests.find(file);
      if (it == digests.end()) it = digests.emplace(file, fileDigest(file)).first;
      return it->second;
    };
    for (const PlanRobot& r : set_.robots) {
      f += "robot " + digest(r.urdf) + " " + (r.srdf.empty() ? "-" : digest(r.srdf)) + " " +
           r.chain.base_link + " " + r.chain.tip_link + " " + r.group + "\n";
    }
    for (const PlanProblem& p : set_.problems) {
      f += "problem " + p.id + " " + p.group + " " + std::to_string(p.robot) + " " +
           (p.scene.empty() ? "-" : digest(p.scene)) + " " +
           (p.request.empty() ? "-" : digest(p.request)) + " " + formatNumber(p.time_limit);
      for (Eigen::Index j = 0; j < p.start.size(); ++j) f += " " + formatNumber(p.start[j]);
      if (p.goal_q) {
        f += " q";
        for (Eigen::Index j = 0; j < p.goal_q->size(); ++j) f += " " + formatNumber((*p.goal_q)[j]);
      }
      if (p.goal_pose) {
        f += " pose";
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 4; ++j) f += " " + formatNumber(p.goal_pose->matrix()(i, j));
        }
      }
      f += "\n";
    }
    return f;
  }

  PlanProblemSet set_;
  PlanJobOptions options_;
  std::vector<PlanModel> models_;
  std::vector<int> model_of_;  // per problem, into models_
  std::vector<std::string> notes_;
  std::string fingerprint_;
};

ChunkBytes PlanWorker::run(std::int64_t index) {
  const auto [begin, end] = job_.chunkRange(index);
  std::vector<RunRecord> records;
  for (std::int64_t p = begin; p < end; ++p) runProblem(p, records);
  ChunkBytes bytes;
  ByteWriter w(bytes);
  w.raw(kMagic, sizeof kMagic);
  w.i64(index);
  w.u64(records.size());
  for (const RunRecord& r : records) encode(w, r);
  return bytes;
}

void PlanWorker::runProblem(std::int64_t index, std::vector<RunRecord>& out) {
  const PlanProblem& problem = job_.set().problems[static_cast<size_t>(index)];
  const PlanJobOptions& o = job_.options();
  const PlanModel& robot = job_.modelOf(index);
  const KinematicModel& kinematics = robot.robot.model->kinematics();
  CollisionWorld world;
  VectorXd start = problem.start;
  std::optional<VectorXd> goal_q = problem.goal_q;
  try {
    if (!problem.scene.empty()) {
      if (endsWith(problem.scene, ".yaml") || endsWith(problem.scene, ".yml")) {
        world = loadMoveItScene(problem.scene, robot.robot.sceneOptions(meshDir())).world;
      } else {
        SceneOptions scene_options;
        scene_options.package_dirs = job_.set().robots[static_cast<size_t>(problem.robot)].package_dirs;
        world = loadScene(problem.scene, scene_options);
      }
    }
    if (!problem.request.empty()) {
      const planners::MotionPlanRequest request =
          planners::loadMotionPlanRequest(problem.request, kinematics);
      start = request.start;
      goal_q = request.goal;
    }
  } catch (const Error& e) {
    throw Error(e.file(), "problem " + inQuotes(problem.id) + (e.element().empty() ? "" : ", " + e.element()),
                e.message(), e.hint());
  }
  if (start.size() != kinematics.nq() || (goal_q && goal_q->size() != kinematics.nq())) {
    throw Error(problem.source, "problem " + inQuotes(problem.id),
                "the start or the joint goal does not have the chain's " +
                    std::to_string(kinematics.nq()) + " values");
  }
  Isometry3d X_BG = Isometry3d::Identity();
  if (problem.goal_pose) {
    X_BG = *problem.goal_pose;
  } else {
    KinematicData data(kinematics);
    forwardKinematics(kinematics, data, *goal_q);
    X_BG = data.X_BE;
  }
  planners::PathCheckOptions check;
  // A Cartesian goal is reached within goal_tolerance per axis: the check allows the norm.
  check.position_tolerance = std::max(check.position_tolerance, 2.0 * o.goal_tolerance);
  check.orientation_tolerance = std::max(check.orientation_tolerance, 2.0 * o.goal_tolerance);
  planners::PathChecker checker(*robot.robot.model, world, check);
  const double time_limit = problem.time_limit > 0.0 ? problem.time_limit : o.time_limit;
  const std::uint32_t planner_seed = static_cast<std::uint32_t>(runSeed(o.seed, index, 0));

  for (size_t tier = 0; tier < o.tiers.size(); ++tier) {
    for (const PlanGoalKind kind : o.goals) {
      if (kind == PlanGoalKind::kJoint && !goal_q) continue;
      RunRecord record;
      record.problem = index;
      record.tier = static_cast<int>(tier);
      record.goal = kind;
      record.seed = planner_seed;
      record.run.problem = static_cast<int>(index);
      PlanningOptions options;
      options.validity.tier = o.tiers[tier] == "tiered" ? planners::CollisionTier::kTiered
                                                        : planners::CollisionTier::kMeshes;
      options.sphere_model = robot.spheres;
      options.planner_rng_seed = planner_seed;
      options.goal.rng_seed = runSeed(o.seed, index, 1);
      options.simplify.rng_seed = runSeed(o.seed, index, 2);
      options.simplification = o.simplification == "ompl"   ? planners::Simplification::kOmpl
                               : o.simplification == "none" ? planners::Simplification::kNone
                                                            : planners::Simplification::kBounded;
      options.simplify_time = o.simplify_time;
      std::unique_ptr<PlanningSetup> setup;
      try {
        if (kind == PlanGoalKind::kCartesian) {
          planners::CartesianGoal goal = planners::CartesianGoal::pose(X_BG);
          goal.tolerance.setConstant(o.goal_tolerance);
          setup = std::make_unique<PlanningSetup>(robot.robot.model, world, goal, start, options);
        } else {
          setup = std::make_unique<PlanningSetup>(robot.robot.model, world,
                                                  planners::JointGoal{*goal_q, 1e-6}, start, options);
        }
      } catch (const std::invalid_argument& e) {
        // A start or goal outside the limits or in collision: a row that says so.
        record.status = kInvalidProblem;
        record.note = e.what();
        out.push_back(std::move(record));
        continue;
      }
      const auto& si = setup->simpleSetup().getSpaceInformation();
      if (o.planner == "rrtconnect") {
        setup->simpleSetup().setPlanner(std::make_shared<ompl::geometric::RRTConnect>(si));
      } else if (o.planner == "rrt") {
        setup->simpleSetup().setPlanner(std::make_shared<ompl::geometric::RRT>(si));
      } else if (o.planner == "rrtstar") {
        setup->simpleSetup().setPlanner(std::make_shared<ompl::geometric::RRTstar>(si));
      } else if (o.planner == "prm") {
        setup->simpleSetup().setPlanner(std::make_shared<ompl::geometric::PRM>(si));
      } else if (o.planner == "kpiece") {
        setup->simpleSetup().setPlanner(std::make_shared<ompl::geometric::KPIECE1>(si));
      }
      const long checks_before = planners::statesChecked(*setup);
      const planners::PlanResult r = setup->plan(time_limit);
      record.run.status = static_cast<ob::PlannerStatus::StatusType>(r.status);
      record.status = record.run.status;
      record.run.solved = r.exact;
      record.run.planning_time = r.planning_time;
      record.run.simplification_time = r.simplification_time;
      record.run.path_length = r.exact ? r.path_length : 0.0;
      record.run.states_checked = planners::statesChecked(*setup) - checks_before;
      // The bounded simplification ended by its time limit: budget spent before the checks were.
      const bool simplified_by_time =
          o.simplification == "ompl" ||
          (o.simplification == "bounded" && r.simplify.budget_spent &&
           r.simplify.motion_checks < options.simplify.max_motion_checks);
      record.reproducible = r.exact && !simplified_by_time &&
                            (o.planner == "multigoal_rrtconnect" || o.planner == "rrtconnect");
      if (r.exact) {
        record.run.path_states = static_cast<int>(r.path.size());
        record.note = kind == PlanGoalKind::kJoint
                          ? checker.checkToJoints(r.path, start, *goal_q, setup->space())
                          : checker.checkToPose(r.path, start, X_BG, setup->space());
        record.run.valid = record.note.empty();
        // A path that fails the independent check is not solved, and is kept only on request.
        record.run.solved = record.run.valid;
        if (record.run.valid || o.keep_invalid_paths) record.path = r.path;
      } else {
        record.note = r.message;
      }
      out.push_back(std::move(record));
    }
  }
}

void PlanJob::assemble(const ChunkReader& chunks, const std::string& path) const {
  const PlanJobOptions& o = options_;
  std::vector<RunRecord> runs;
  for (std::int64_t c = 0; c < chunkCount(); ++c) {
    const ChunkBytes bytes = chunks(c);
    ByteReader in(bytes, "chunk " + std::to_string(c), "the result does not decode: ");
    if (std::memcmp(in.raw(sizeof kMagic), kMagic, sizeof kMagic) != 0) {
      in.fail("not a result of a plan job");
    }
    if (in.i64() != c) in.fail("the result of another chunk");
    const std::uint64_t n = in.u64();
    const auto [begin, end] = chunkRange(c);
    for (std::uint64_t i = 0; i < n; ++i) {
      RunRecord r = decodeRun(in);
      if (r.problem < begin || r.problem >= end || r.tier < 0 ||
          r.tier >= static_cast<int>(o.tiers.size())) {
        in.fail("a run of problem " + std::to_string(r.problem) + " outside the chunk");
      }
      runs.push_back(std::move(r));
    }
    if (in.left() != 0) in.fail("bytes after its last run");
  }

  // OUT.paths/ holds this output's paths alone: the files of an earlier output are removed.
  const std::string paths_dir = path + ".paths";
  std::error_code ec;
  fs::remove_all(paths_dir, ec);
  if (!ec) fs::create_directories(paths_dir, ec);
  if (ec) throw Error(paths_dir, "", "cannot create the folder of paths: " + ec.message());
  const std::string paths_name = fs::path(paths_dir).filename().string();

  std::string csv =
      "problem,id,group,pipeline,goal,status,solved,valid,reproducible,planning_time,"
      "simplification_time,path_length,path_states,states_checked,seed,path_file,note\n";
  // The summary's rows: groups in order of first appearance, then pipelines, then goals.
  std::vector<std::string> groups;
  std::map<std::tuple<std::string, int, int>, std::vector<PlanRun>> rows;
  for (const RunRecord& r : runs) {
    const PlanProblem& p = set_.problems[static_cast<size_t>(r.problem)];
    const std::string& tier = o.tiers[static_cast<size_t>(r.tier)];
    std::string path_file;
    if (!r.path.empty()) {
      char name[64];
      std::snprintf(name, sizeof name, "%06lld_%s_%s.csv", static_cast<long long>(r.problem),
                    tier.c_str(), goalKindName(r.goal));
      path_file = paths_name + "/" + name;
      writeTextFile(paths_dir + "/" + name,
                    planners::formatPathCsv(modelOf(r.problem).robot.model->kinematics(),
                                            r.path));
    }
    csv += std::to_string(r.problem) + "," + csvField(p.id) + "," + csvField(p.group) + "," + tier +
           "," + goalKindName(r.goal) + "," + statusName(r.status) + "," +
           (r.run.solved ? "1" : "0") + "," + (r.run.valid ? "1" : "0") + "," +
           (r.reproducible ? "1" : "0") + "," +
           fixed(r.run.planning_time, "%.6f") + "," + fixed(r.run.simplification_time, "%.6f") +
           "," + fixed(r.run.path_length, "%.9g") + "," + std::to_string(r.run.path_states) + "," +
           std::to_string(r.run.states_checked) + "," + std::to_string(r.seed) + "," + path_file +
           "," + csvField(r.note) + "\n";
    if (std::find(groups.begin(), groups.end(), p.group) == groups.end()) groups.push_back(p.group);
    rows[{p.group, r.tier, static_cast<int>(r.goal)}].push_back(r.run);
  }
  writeTextFile(path, csv);

  std::string table = planners::kPlanSummaryHeader;
  std::map<std::pair<int, int>, std::vector<PlanRun>> all;
  for (const std::string& g : groups) {
    for (int t = 0; t < static_cast<int>(o.tiers.size()); ++t) {
      for (const PlanGoalKind kind : o.goals) {
        const auto it = rows.find({g, t, static_cast<int>(kind)});
        if (it == rows.end()) continue;
        table += planners::planSummaryRow(g, o.tiers[static_cast<size_t>(t)], goalKindName(kind),
                                          it->second);
        auto& merged = all[{t, static_cast<int>(kind)}];
        merged.insert(merged.end(), it->second.begin(), it->second.end());
      }
    }
  }
  if (groups.size() > 1) {
    for (int t = 0; t < static_cast<int>(o.tiers.size()); ++t) {
      for (const PlanGoalKind kind : o.goals) {
        const auto it = all.find({t, static_cast<int>(kind)});
        if (it == all.end()) continue;
        table += planners::planSummaryRow("all", o.tiers[static_cast<size_t>(t)],
                                          goalKindName(kind), it->second);
      }
    }
  }
  writeTextFile(path + ".summary.md", table);
  std::cout << table << std::flush;
}

}  // namespace

const char* goalKindName(PlanGoalKind kind) {
  return kind == PlanGoalKind::kCartesian ? "cartesian" : "joint";
}

std::unique_ptr<Job> makePlanJob(PlanProblemSet problems, const PlanJobOptions& options) {
  return std::make_unique<PlanJob>(std::move(problems), options);
}

std::uint32_t planProblemSeed(std::uint64_t seed, std::int64_t index) {
  return static_cast<std::uint32_t>(runSeed(seed, index, 0));
}

}  // namespace cyclik::batch
