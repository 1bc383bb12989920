#pragma once

/// The statistics of a set of planning runs, as the MotionBenchMaker benchmark reports them
/// (bench/planners/mbm_bench, `cyclik batch plan`): one Markdown row per group of runs with the
/// solved fraction, the median, mean and 95th percentile of the planning time, the medians of
/// the simplification time, of planning plus simplification, of the path length and of the
/// states checked (over the solved runs), and the count of invalid paths.

#include <ompl/base/PlannerStatus.h>

#include <string>
#include <vector>

#include "cyclik/planners/planning_setup.hpp"

namespace cyclik::planners {

/// One planning run.
struct PlanRun {
  int problem = 0;
  ompl::base::PlannerStatus::StatusType status = ompl::base::PlannerStatus::UNKNOWN;
  bool solved = false;  ///< PlanResult::exact
  double planning_time = 0.0;        ///< s
  double simplification_time = 0.0;  ///< s
  double path_length = 0.0;          ///< joint-space length (rad, m)
  long states_checked = 0;           ///< statesChecked() during the run
  int path_states = 0;
  bool valid = true;  ///< the independent check (PathChecker) of a solved run's path
  std::string invalid_reason;
};

/// States a setup has checked: its validity checker's, plus the certified motion validator's
/// sphere and exact states (its motions do not go through the checker).
long statesChecked(const PlanningSetup& setup);

/// The p-quantile (0 <= p <= 1) of `values`, interpolated linearly between the order
/// statistics; NaN for no values.
double quantile(std::vector<double> values, double p);
/// The mean; NaN for no values.
double mean(const std::vector<double>& values);

/// The header (column names and the separator line) of the Markdown table of planSummaryRow()s.
extern const char* const kPlanSummaryHeader;
/// The Markdown row of `runs` under kPlanSummaryHeader: `group` (the scenario), `pipeline`,
/// `goal`, then the statistics (times in ms).
std::string planSummaryRow(const std::string& group, const std::string& pipeline,
                           const std::string& goal, const std::vector<PlanRun>& runs);

}  // namespace cyclik::planners
