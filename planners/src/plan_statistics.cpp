#include "cyclik/planners/plan_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cyclik/planners/certified_motion_validator.hpp"

namespace cyclik::planners {
namespace {

std::string ms(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, seconds < 0.01 ? "%.3f" : "%.1f", 1e3 * seconds);
  return text;
}

}  // namespace

long statesChecked(const PlanningSetup& setup) {
  long n = setup.validityChecker()->checks();
  if (const auto* certified =
          dynamic_cast<const CertifiedMotionValidator*>(setup.motionValidator().get())) {
    n += certified->sphereStates() + certified->exactStates();
  }
  return n;
}

double quantile(std::vector<double> values, double p) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double at = p * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (values[hi] - values[lo]) * (at - static_cast<double>(lo));
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return std::nan("");
  double sum = 0.0;
  for (const double x : values) sum += x;
  return sum / static_cast<double>(values.size());
}

const char* const kPlanSummaryHeader =
    "| scenario | pipeline | goal | runs | solved | median planning (ms) | mean (ms) | p95 (ms) "
    "| median simplification (ms) | median planning + simplification (ms) | median path length "
    "(rad) | median states checked | invalid paths |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";

std::string planSummaryRow(const std::string& group, const std::string& pipeline,
                           const std::string& goal, const std::vector<PlanRun>& runs) {
  std::vector<double> plan, simplify, total, length, checked;
  int solved = 0, invalid = 0;
  for (const PlanRun& r : runs) {
    invalid += !r.valid;
    if (!r.solved) continue;
    ++solved;
    plan.push_back(r.planning_time);
    simplify.push_back(r.simplification_time);
    total.push_back(r.planning_time + r.simplification_time);
    length.push_back(r.path_length);
    checked.push_back(static_cast<double>(r.states_checked));
  }
  char text[512];
  std::snprintf(text, sizeof text,
                "| %s | %s | %s | %d | %.1f %% | %s | %s | %s | %s | %s | %.3f | %.0f | %d |\n",
                group.c_str(), pipeline.c_str(), goal.c_str(), static_cast<int>(runs.size()),
                runs.empty() ? 0.0 : 100.0 * solved / static_cast<double>(runs.size()),
                ms(quantile(plan, 0.5)).c_str(), ms(mean(plan)).c_str(),
                ms(quantile(plan, 0.95)).c_str(), ms(quantile(simplify, 0.5)).c_str(),
                ms(quantile(total, 0.5)).c_str(), quantile(length, 0.5), quantile(checked, 0.5),
                invalid);
  return text;
}

}  // namespace cyclik::planners
