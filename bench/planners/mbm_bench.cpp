// The MotionBenchMaker (MBM) Panda problems (models/third_party/mbm_panda: five scenarios x 100
// problems, MoveIt PlanningScene and MotionPlanRequest YAML, the MBM URDF and SRDF), planned with
// PlanningSetup (MultiGoalRRTConnect) to the Cartesian goal (the pose of panda_hand at the
// request's goal configuration) and to the joint goal (PlanningSetup's JointGoal), for each
// pipeline of kPipelines in the same run: "fast" (CollisionTier::kTiered: the sphere tier with
// FCL behind it, CertifiedMotionValidator) and "fcl" (CollisionTier::kMeshes, PlanningSetup's
// default: FCL alone, OMPL's DiscreteMotionValidator), both with the same bounded simplification.
// Every returned path is validated independently: the exact mesh check (FCL, the SRDF's
// allowed-collision matrix) of every state, every motion re-checked at 10x finer steps than the
// planner's, the joint limits, the start and the goal (joint values, or the hand pose within
// 1e-4 m and 1e-4 rad). The program exits 1 if any path is invalid.
//
//   mbm_bench [--scenario NAME]... [--problems N] [--time-limit S] [--seed N]
//             [--log-dir DIR] [--out FILE] [--pipeline fast|fcl]... [--sphere-radius M]
//             [--range R] [--simplify-checks N] [--fallback-step M]
//
// --scenario: one of table_pick, table_under_pick, box, bookshelf_small, bookshelf_tall (repeat
// for several; default all five); --problems: the first N of each (default 100); --time-limit:
// s per run (default 1); --seed: OMPL's and the goal sampler's seed (default 1); --log-dir: write
// DIR/mbm_<scenario>.log, one OMPL benchmark log per scenario (the format of
// ompl::tools::Benchmark, written here since PlanningSetup runs its own solve: readable by
// ompl_benchmark_statistics and Planner Arena); --out: the Markdown table also to FILE;
// --pipeline: only those pipelines; the rest set options of the fast pipeline for experiments:
// SphereCoverOptions::max_radius, PlanningOptions::planner_range, SimplifyOptions::
// max_motion_checks, CertifiedMotionOptions::fallback_step. MBM_DEBUG set in the environment:
// one line per run on stderr (times, checker calls, motions valid/invalid, the certified
// validator's sphere states, fallbacks and exact states).
// The problems are unpacked from their tarball into a temporary directory.

#include <ompl/config.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "cyclik/collision/collision.hpp"
#include "cyclik/collision/collision_data.hpp"
#include "cyclik/collision/moveit_scene.hpp"
#include "cyclik/collision/sphere_model.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "cyclik/planners/motion_plan_request.hpp"
#include "cyclik/planners/path_check.hpp"
#include "cyclik/planners/plan_statistics.hpp"
#include "cyclik/planners/planning_setup.hpp"
#include "support/mbm_problems.hpp"

namespace {

namespace ob = ompl::base;
using namespace cyclik;
using planners::PlanningOptions;
using planners::PlanningSetup;

const std::string kMbmDir = CYCLIK_MBM_DIR;

/// A pipeline: what it changes in PlanningOptions (the defaults otherwise, the same simplifier).
struct Pipeline {
  const char* name;
  std::function<void(PlanningOptions&)> apply;
};
const std::vector<Pipeline> kPipelines = {
    // The sphere tier with FCL behind it and certified motions (CollisionTier::kTiered).
    {"fast", [](PlanningOptions& o) { o.validity.tier = planners::CollisionTier::kTiered; }},
    // PlanningSetup's default: the exact FCL mesh check alone, OMPL's discrete motion validator.
    {"fcl", [](PlanningOptions& o) { o.validity.tier = planners::CollisionTier::kMeshes; }},
};

enum class GoalKind { kCartesian, kJoint };
const char* goalName(GoalKind kind) { return kind == GoalKind::kCartesian ? "cartesian" : "joint"; }

/// PlanResult's fields.
struct Outcome {
  ob::PlannerStatus::StatusType status = ob::PlannerStatus::UNKNOWN;
  bool exact = false;
  double planning_time = 0.0, simplification_time = 0.0, path_length = 0.0;
  std::vector<VectorXd> path;
};

Outcome planOnce(PlanningSetup& setup, double time_limit) {
  const planners::PlanResult r = setup.plan(time_limit);
  Outcome out;
  out.status = r.status;
  out.exact = r.exact;
  out.planning_time = r.planning_time;
  out.simplification_time = r.simplification_time;
  out.path_length = r.path_length;
  out.path = r.path;
  return out;
}

using planners::PlanRun;

struct RowKey {
  std::string scenario, pipeline;
  GoalKind kind;
  bool operator<(const RowKey& o) const {
    return std::tie(scenario, pipeline, kind) < std::tie(o.scenario, o.pipeline, o.kind);
  }
};

std::string planSummaryRow(const RowKey& key, const std::vector<PlanRun>& runs) {
  return planners::planSummaryRow(key.scenario, key.pipeline, goalName(key.kind), runs);
}

std::string hostName() {
  char name[256] = {};
  return gethostname(name, sizeof name - 1) == 0 ? name : "UNKNOWN";
}

std::string nowText() {
  const std::time_t t = std::time(nullptr);
  char text[64];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", std::localtime(&t));
  return text;
}

/// One scenario's runs as an OMPL benchmark log (ompl::tools::Benchmark::saveResultsToStream's
/// format: experiment, then per planner its common properties, the run properties and one line
/// a run).
void writeOmplLog(const std::string& file, const std::string& scenario, const std::string& start,
                  double seconds, double time_limit, unsigned seed,
                  const std::map<RowKey, std::vector<PlanRun>>& rows) {
  std::ofstream out(file);
  out << "OMPL version " << OMPL_VERSION << "\n";
  out << "Experiment MotionBenchMaker Panda " << scenario << " (cyclik mbm_bench)\n";
  out << "2 experiment properties\n";
  out << "max displacement REAL = " << PlanningOptions().max_displacement << "\n";
  out << "simplify time REAL = " << PlanningOptions().simplify_time << "\n";
  out << "Running on " << hostName() << "\nStarting at " << start << "\n";
  out << "<<<|\nMBM " << scenario << ": PlanningSetup with RRTConnect, per problem a new setup\n|>>>\n";
  out << "<<<|\n|>>>\n";
  size_t runs = 0;
  int planners = 0;
  for (const auto& [key, list] : rows) {
    if (key.scenario != scenario) continue;
    runs = std::max(runs, list.size());
    ++planners;
  }
  out << seed << " is the random seed\n" << time_limit << " seconds per run\n4096 MB per run\n";
  out << runs << " runs per planner\n" << seconds << " seconds spent to collect the data\n";
  out << "1 enum type\nstatus|Unknown status|Invalid start|Invalid goal|Unrecognized goal "
         "type|Timeout|Approximate solution|Exact solution|Crash|Unknown status\n";
  out << planners << " planners\n";
  for (const auto& [key, list] : rows) {
    if (key.scenario != scenario) continue;
    out << "geometric_RRTConnect_" << key.pipeline << "_" << goalName(key.kind) << "\n";
    out << "2 common properties\npipeline = " << key.pipeline << "\ngoal = " << goalName(key.kind)
        << "\n";
    out << "9 properties for each run\nproblem INTEGER\nsolved BOOLEAN\nstatus ENUM\ntime REAL\n"
           "simplification time REAL\nsimplified solution length REAL\ncollision checks "
           "INTEGER\nsolution states INTEGER\nvalid solution BOOLEAN\n";
    out << list.size() << " runs\n";
    for (const PlanRun& r : list) {
      out << r.problem << "; " << r.solved << "; " << static_cast<int>(r.status) << "; "
          << r.planning_time << "; ";
      if (r.solved) {
        out << r.simplification_time << "; " << r.path_length << "; ";
      } else {
        out << "; ; ";
      }
      out << r.states_checked << "; " << r.path_states << "; " << r.valid << "; \n";
    }
    out << ".\n";
  }
}

int usage() {
  std::fprintf(stderr,
               "usage: mbm_bench [--scenario NAME]... [--problems N] [--time-limit S] [--seed N] "
               "[--log-dir DIR] [--out FILE] [--pipeline fast|fcl]... [--sphere-radius M] [--range R] [--simplify-checks N] [--fallback-step M]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scenarios;
  int problems = test::kMbmProblemsPerScenario;
  double time_limit = 1.0;
  unsigned seed = 1;
  std::string log_dir, out_file;
  std::vector<std::string> only;  // --pipeline
  SphereCoverOptions cover;
  double range = 0.0;  // --range: PlanningOptions::planner_range
  long simplify_checks = -1;  // --simplify-checks: SimplifyOptions::max_motion_checks
  double fallback_step = 0.0;  // --fallback-step: CertifiedMotionOptions::fallback_step
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--scenario" && has) {
      scenarios.emplace_back(argv[++i]);
    } else if (a == "--problems" && has) {
      problems = std::atoi(argv[++i]);
    } else if (a == "--time-limit" && has) {
      time_limit = std::atof(argv[++i]);
    } else if (a == "--seed" && has) {
      seed = static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    } else if (a == "--log-dir" && has) {
      log_dir = argv[++i];
    } else if (a == "--out" && has) {
      out_file = argv[++i];
    } else if (a == "--pipeline" && has) {
      only.emplace_back(argv[++i]);
    } else if (a == "--fallback-step" && has) {
      fallback_step = std::atof(argv[++i]);
    } else if (a == "--range" && has) {
      range = std::atof(argv[++i]);
    } else if (a == "--simplify-checks" && has) {
      simplify_checks = std::atol(argv[++i]);
    } else if (a == "--sphere-radius" && has) {
      cover.max_radius = std::atof(argv[++i]);
    } else {
      return usage();
    }
  }
  if (scenarios.empty()) scenarios.assign(test::kMbmScenarios.begin(), test::kMbmScenarios.end());
  for (const std::string& s : scenarios) {
    if (std::find(test::kMbmScenarios.begin(), test::kMbmScenarios.end(), s) ==
        test::kMbmScenarios.end()) {
      std::fprintf(stderr, "error: unknown scenario '%s'\n", s.c_str());
      return usage();
    }
  }
  if (problems < 1 || problems > test::kMbmProblemsPerScenario || !(time_limit > 0)) {
    std::fprintf(stderr, "error: --problems must be 1 to 100 and --time-limit positive\n");
    return 2;
  }

  try {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(seed);  // before any OMPL RNG exists
    UrdfChain chain;
    chain.base_link = "panda_link0";
    chain.tip_link = "panda_hand";  // the SRDF arm ends at panda_link8; panda_hand is fixed to it
    const KinematicModel kinematics = loadUrdfModel(kMbmDir + "/panda.urdf", chain);
    const CollisionModel loaded = loadCollisionModel(kMbmDir + "/panda.urdf", kinematics);
    const auto model = std::make_shared<const CollisionModel>(
        loaded.withAllowedCollisions(loadSrdfAllowedCollisions(loaded, kMbmDir + "/panda.srdf")));
    const test::MbmProblems files(kMbmDir);
    // One sphere model for every setup of the "fast" pipeline (PlanningOptions::sphere_model).
    const auto t_spheres = std::chrono::steady_clock::now();
    const auto spheres = std::make_shared<const SphereModel>(*model, cover);
    std::fprintf(stderr, "sphere model: %d spheres, built in %.0f ms\n", spheres->numSpheres(),
                 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_spheres)
                           .count());

    std::map<RowKey, std::vector<PlanRun>> rows;
    int invalid = 0;
    for (const std::string& scenario : scenarios) {
      const std::string start_text = nowText();
      const auto t_scenario = std::chrono::steady_clock::now();
      for (int p = 1; p <= problems; ++p) {
        const MoveItScene scene = loadMoveItScene(files.scene(scenario, p));
        const planners::MotionPlanRequest request =
            planners::loadMotionPlanRequest(files.request(scenario, p), kinematics);
        KinematicData data(kinematics);
        forwardKinematics(kinematics, data, request.goal);
        const Isometry3d X_BG = data.X_BE;
        planners::PathChecker checker(*model, scene.world);
        for (const Pipeline& pipeline : kPipelines) {
          if (!only.empty() && std::find(only.begin(), only.end(), pipeline.name) == only.end()) {
            continue;
          }
          for (const GoalKind kind : {GoalKind::kCartesian, GoalKind::kJoint}) {
            PlanningOptions options;
            options.goal.rng_seed = seed;
            options.sphere_model = spheres;
            options.planner_range = range;
            options.motion.fallback_step = fallback_step;
            if (simplify_checks >= 0) options.simplify.max_motion_checks = simplify_checks;
            pipeline.apply(options);
            std::unique_ptr<PlanningSetup> made =
                kind == GoalKind::kCartesian
                    ? std::make_unique<PlanningSetup>(model, scene.world,
                                                      planners::CartesianGoal::pose(X_BG),
                                                      request.start, options)
                    : std::make_unique<PlanningSetup>(model, scene.world,
                                                      planners::JointGoal{request.goal, 1e-6},
                                                      request.start, options);
            PlanningSetup& setup = *made;
            const long checks_before = planners::statesChecked(setup);
            const Outcome o = planOnce(setup, time_limit);
            PlanRun run;
            run.problem = p;
            run.status = o.status;
            run.solved = o.exact;
            run.planning_time = o.planning_time;
            run.simplification_time = o.simplification_time;
            run.path_length = o.path_length;
            run.states_checked = planners::statesChecked(setup) - checks_before;
            if (std::getenv("MBM_DEBUG") != nullptr) {
              const auto* cv = dynamic_cast<const planners::CertifiedMotionValidator*>(
                  setup.motionValidator().get());
              std::fprintf(stderr, "%s %d %s: plan %.1f ms simp %.1f ms checker %ld motions %u/%u",
                           pipeline.name, p, goalName(kind), 1e3 * o.planning_time,
                           1e3 * o.simplification_time, setup.validityChecker()->checks(),
                           setup.motionValidator()->getValidMotionCount(),
                           setup.motionValidator()->getInvalidMotionCount());
              if (cv != nullptr) {
                std::fprintf(stderr, " sphere states %ld fallbacks %ld exact %ld", cv->sphereStates(),
                             cv->fallbacks(), cv->exactStates());
              }
              std::fprintf(stderr, "\n");
            }
            run.path_states = static_cast<int>(o.path.size());
            if (o.exact) {
              run.invalid_reason =
                  kind == GoalKind::kJoint
                      ? checker.checkToJoints(o.path, request.start, request.goal, setup.space())
                      : checker.checkToPose(o.path, request.start, X_BG, setup.space());
              run.valid = run.invalid_reason.empty();
              run.solved = run.valid;  // a path that fails the independent check is not solved
            }
            if (!run.valid) {
              ++invalid;
              std::fprintf(stderr, "INVALID PATH: %s %d %s %s: %s\n", scenario.c_str(), p,
                           pipeline.name, goalName(kind), run.invalid_reason.c_str());
            }
            rows[RowKey{scenario, pipeline.name, kind}].push_back(run);
          }
        }
      }
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_scenario).count();
      if (!log_dir.empty()) {
        writeOmplLog(log_dir + "/mbm_" + scenario + ".log", scenario, start_text, seconds,
                     time_limit, seed, rows);
      }
      std::fprintf(stderr, "%s: %d problems in %.1f s\n", scenario.c_str(), problems, seconds);
    }

    std::ostringstream table;
    table << planners::kPlanSummaryHeader;
    std::map<RowKey, std::vector<PlanRun>> all;
    for (const auto& [key, list] : rows) {
      table << planSummaryRow(key, list);
      auto& merged = all[RowKey{"all", key.pipeline, key.kind}];
      merged.insert(merged.end(), list.begin(), list.end());
    }
    for (const auto& [key, list] : all) table << planSummaryRow(key, list);
    std::cout << table.str();
    if (!out_file.empty()) std::ofstream(out_file) << table.str();
    if (invalid > 0) {
      std::fprintf(stderr, "%d invalid paths\n", invalid);
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
