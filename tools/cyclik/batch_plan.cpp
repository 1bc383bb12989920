// cyclik batch plan: planning problems (MotionBenchMaker folders or a JSON list) to a CSV of
// runs, their paths and the MBM benchmark's summary table (cyclik::batch's plan job,
// docs/batch_plan.md), on the runner of batch.cpp.

#include <ompl/util/RandomNumbers.h>

#include <string>
#include <vector>

#include "batch.hpp"
#include "command.hpp"
#include "cyclik/batch/plan_batch.hpp"

namespace cyclik::tool {

std::unique_ptr<batch::Job> planJobFromArgs(const std::vector<std::string>& args,
                                            BatchRunOptions* run) {
  std::vector<std::string> folders, tiers;
  std::string list, goal = "both";
  batch::PlanRobot robot;
  batch::PlanJobOptions options;
  int first = 0;
  ArgParser p("cyclik batch plan",
              "Plans every problem of MotionBenchMaker folders (--mbm, sceneNNNN.yaml and\n"
              "requestNNNN.yaml pairs; the robot from --urdf or the folder) or of a JSON list\n"
              "(--list, docs/batch_plan.md) for each --tier and goal kind, checks every path\n"
              "independently, and writes OUT (CSV, one row per run), OUT.paths/ (one path CSV\n"
              "per solved run, for cyclik view --path) and OUT.summary.md (the MBM table).");
  p.repeated("--mbm", "DIR", "a folder of MBM problems", &folders)
      .option("--list", "FILE.json", "a JSON list of problems", &list)
      .option("--urdf", "FILE", "the robot of the MBM folders (default: the folder's .urdf)",
              &robot.urdf)
      .option("--srdf", "FILE",
              "its SRDF (planning groups, world frame, allowed collisions; default: the "
              "folder's .srdf)",
              &robot.srdf)
      .option("--group", "NAME",
              "the SRDF planning group (default: each request's group_name)", &robot.group)
      .option("--first", "N", "only the first N problems of each MBM folder (0: all)", &first)
      .option("--time-limit", "S", "planning time limit per run (s)", &options.time_limit)
      .repeated("--tier", "T",
                "a pipeline: meshes (FCL, discrete motion checks) or tiered (spheres, FCL "
                "where they touch; certified motions); default meshes",
                &tiers)
      .choice("--goal", {"cartesian", "joint", "both"},
              "the goal kinds: the tool pose (by IK), the joint goal, or both", &goal)
      .choice("--planner",
              {"multigoal_rrtconnect", "rrtconnect", "rrt", "rrtstar", "prm", "kpiece"},
              "the planner (only the first two are reproducible by the seed)", &options.planner)
      .choice("--simplify", {"bounded", "ompl", "none"}, "the path simplification",
              &options.simplification)
      .option("--simplify-time", "S", "simplification time limit (s)", &options.simplify_time)
      .option("--goal-tolerance", "T", "Cartesian goal tolerance per axis (m, rad)",
              &options.goal_tolerance)
      .option("--seed", "N", "the job's seed (each problem's seeds derive from it)", &options.seed)
      .option("--chunk", "N", "problems per chunk", &options.problems_per_chunk)
      .flag("--keep-invalid-paths",
            "also write the paths that fail the independent check (never counted solved)",
            &options.keep_invalid_paths);
  robotOptions(p, &robot.chain, &robot.package_dirs);
  batchRunOptions(p, run);
  if (!p.parse(args)) return nullptr;
  if (folders.empty() == list.empty()) throw p.error("give MBM folders (--mbm) or a --list, one of them");
  if (!list.empty() && (p.given("--urdf") || p.given("--srdf") || p.given("--first"))) {
    throw p.error("--urdf, --srdf and --first are for --mbm folders (a list names its robots)");
  }
  if (!(options.time_limit > 0.0)) throw p.error("--time-limit must be positive");
  if (!(options.simplify_time >= 0.0)) throw p.error("--simplify-time must not be negative");
  if (!(options.goal_tolerance > 0.0)) throw p.error("--goal-tolerance must be positive");
  if (options.problems_per_chunk < 1) throw p.error("--chunk must be positive");
  if (first < 0) throw p.error("--first must not be negative");
  for (const std::string& t : tiers) {
    if (t != "meshes" && t != "tiered") throw p.error("--tier must be meshes or tiered, not '" + t + "'");
  }
  if (!tiers.empty()) options.tiers = tiers;
  if (goal == "cartesian") options.goals = {batch::PlanGoalKind::kCartesian};
  if (goal == "joint") options.goals = {batch::PlanGoalKind::kJoint};
  // OMPL's process-wide seed, before any OMPL RNG exists: the planners that draw from RNG
  // members of their own (rrt, rrtstar, prm, kpiece) are then seeded, if not reproducibly.
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(options.seed));
  batch::PlanProblemSet problems = list.empty() ? batch::loadMbmProblems(folders, robot, first)
                                                : batch::loadPlanProblemList(list);
  return batch::makePlanJob(std::move(problems), options);
}

}  // namespace cyclik::tool
