// Collision benchmark (issue 5, "Must reach"): one full check (self + a world of ten obstacles)
// on the Franka Panda with its meshes, per state, and distance queries; beside the same checks
// done naively in the same run: every shape pair and every shape-obstacle pair through FCL's
// narrow phase, no broadphase, no AABB culling, the allowed-collision matrix applied to the
// results only.
//
//   collision_bench [--benchmark_filter=...] [--benchmark_repetitions=N]
//
// Each benchmark cycles through 1000 seeded random configurations in the joint limits (or the
// collision-free ones among them); the counters median_us and p90_us are per-state times,
// "colliding" the share of states in collision, "mismatches" states where cyclik's answer and
// the naive one differ.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "cyclik/collision/collision.hpp"
#include "cyclik/kinematics/kinematics.hpp"
#include "panda_scene.hpp"
#include "reference_check.hpp"

namespace {

using namespace cyclik;
using Clock = std::chrono::steady_clock;

struct Fixture {
  bench::PandaScene scene = bench::pandaScene();
  std::vector<VectorXd> random_states;
  std::vector<VectorXd> free_states;
  std::vector<KinematicData> random_data;
  std::vector<KinematicData> free_data;

  Fixture() {
    Rng rng(42);
    CollisionData data(scene.model, scene.world);
    for (int k = 0; k < 1000; ++k) {
      random_states.push_back(randomConfiguration(scene.kinematics, rng));
      if (!isInCollision(scene.model, data, random_states.back())) {
        free_states.push_back(random_states.back());
      }
    }
    for (const VectorXd& q : random_states) {
      random_data.emplace_back(scene.kinematics);
      forwardKinematics(scene.kinematics, random_data.back(), q);
    }
    for (const VectorXd& q : free_states) {
      free_data.emplace_back(scene.kinematics);
      forwardKinematics(scene.kinematics, free_data.back(), q);
    }
  }
};

// Results are stored here so that the queries are not optimized away: benchmark 1.7.1's
// DoNotOptimize(double&) gives wrong values afterwards with GCC 12 -O3 (its "+m,r" asm
// constraint, google/benchmark#903), which made the distance comparison below fail.
volatile double sink_distance = 0.0;
volatile bool sink_hit = false;

Fixture& fixture() {
  static Fixture f;
  return f;
}

/// Per-state timing: median and 90th percentile into the counters.
class Timer {
 public:
  void start() { t0_ = Clock::now(); }
  void stop() {
    us_.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0_).count());
  }
  void report(benchmark::State& state) {
    std::sort(us_.begin(), us_.end());
    if (us_.empty()) return;
    state.counters["median_us"] = us_[us_.size() / 2];
    state.counters["p90_us"] = us_[us_.size() * 9 / 10];
  }

 private:
  Clock::time_point t0_;
  std::vector<double> us_;
};

test::ReferenceCheck naiveCheck(const bench::PandaScene& s) {
  return test::ReferenceCheck(s.model, s.geometry, s.world,
                              [&](int a, int b) { return s.acm.allowed(a, b); });
}

// ----------------------------------------------------------------------------------------------
// Full check: self (matrix, AABB culling) + world (broadphase)

void fullCheck(benchmark::State& state, bool free_only, bool with_fk) {
  Fixture& f = fixture();
  const auto& states = free_only ? f.free_states : f.random_states;
  const auto& datas = free_only ? f.free_data : f.random_data;
  CollisionData data(f.scene.model, f.scene.world);
  Timer timer;
  size_t i = 0;
  long colliding = 0, count = 0;
  for (auto _ : state) {
    const size_t k = i++ % states.size();
    timer.start();
    bool hit;
    if (with_fk) {
      hit = isInCollision(f.scene.model, data, states[k]);
    } else {
      hit = isInCollision(f.scene.model, data, datas[k]);
    }
    timer.stop();
    sink_hit = hit;
    colliding += hit ? 1 : 0;
    ++count;
  }
  timer.report(state);
  state.counters["colliding"] = static_cast<double>(colliding) / static_cast<double>(count);
  state.counters["states"] = static_cast<double>(states.size());
}

void BM_FullCheck_FreeStates(benchmark::State& state) { fullCheck(state, true, false); }
void BM_FullCheck_FreeStates_WithFK(benchmark::State& state) { fullCheck(state, true, true); }
void BM_FullCheck_RandomStates(benchmark::State& state) { fullCheck(state, false, false); }
BENCHMARK(BM_FullCheck_FreeStates);
BENCHMARK(BM_FullCheck_FreeStates_WithFK);
BENCHMARK(BM_FullCheck_RandomStates);

// ----------------------------------------------------------------------------------------------
// The naive check (from q: forward kinematics and shape poses included, like the _WithFK case)

void naive(benchmark::State& state, bool free_only) {
  Fixture& f = fixture();
  const auto& states = free_only ? f.free_states : f.random_states;
  test::ReferenceCheck check = naiveCheck(f.scene);
  CollisionData data(f.scene.model, f.scene.world);
  Timer timer;
  size_t i = 0;
  long colliding = 0, count = 0, mismatches = 0;
  for (auto _ : state) {
    const size_t k = i++ % states.size();
    timer.start();
    const bool hit = check.naiveInCollision(states[k]);
    timer.stop();
    sink_hit = hit;
    colliding += hit ? 1 : 0;
    ++count;
    if (count <= static_cast<long>(states.size())) {
      state.PauseTiming();
      mismatches += hit != isInCollision(f.scene.model, data, states[k]) ? 1 : 0;
      state.ResumeTiming();
    }
  }
  timer.report(state);
  state.counters["colliding"] = static_cast<double>(colliding) / static_cast<double>(count);
  state.counters["mismatches"] = static_cast<double>(mismatches);
}

void BM_Naive_FreeStates(benchmark::State& state) { naive(state, true); }
void BM_Naive_RandomStates(benchmark::State& state) { naive(state, false); }
BENCHMARK(BM_Naive_FreeStates);
BENCHMARK(BM_Naive_RandomStates);

// Between the two, to show where the time goes: the matrix's pairs and every shape-obstacle
// pair through the narrow phase, without broadphase or AABB culling.
void BM_MatrixPairsNoCulling_FreeStates(benchmark::State& state) {
  Fixture& f = fixture();
  test::ReferenceCheck check = naiveCheck(f.scene);
  Timer timer;
  size_t i = 0;
  for (auto _ : state) {
    const size_t k = i++ % f.free_states.size();
    timer.start();
    const bool hit = check.inCollision(f.scene.model, f.free_states[k]);
    timer.stop();
    sink_hit = hit;
  }
  timer.report(state);
}
BENCHMARK(BM_MatrixPairsNoCulling_FreeStates);

// ----------------------------------------------------------------------------------------------
// Distance queries on collision-free states

void distance(benchmark::State& state, bool self, bool naive_pairs) {
  Fixture& f = fixture();
  CollisionData data(f.scene.model, f.scene.world);
  test::ReferenceCheck check = naiveCheck(f.scene);
  Timer timer;
  size_t i = 0;
  long count = 0, mismatches = 0;
  for (auto _ : state) {
    const size_t k = i++ % f.free_states.size();
    timer.start();
    double d;
    if (naive_pairs) {
      d = check.naiveDistance(f.free_states[k], self, !self);
    } else if (self) {
      d = minimumSelfDistance(f.scene.model, data, f.free_data[k]).distance;
    } else {
      d = minimumWorldDistance(f.scene.model, data, f.free_data[k]).distance;
    }
    timer.stop();
    sink_distance = d;
    ++count;
    if (count <= 200) {  // the two agree (to FCL's distance tolerance)
      state.PauseTiming();
      const double other =
          naive_pairs ? (self ? minimumSelfDistance(f.scene.model, data, f.free_data[k]).distance
                              : minimumWorldDistance(f.scene.model, data, f.free_data[k]).distance)
                      : check.naiveDistance(f.free_states[k], self, !self);
      mismatches += std::abs(d - other) > 1e-6 ? 1 : 0;
      state.ResumeTiming();
    }
  }
  timer.report(state);
  state.counters["mismatches"] = static_cast<double>(mismatches);
}

void BM_WorldDistance(benchmark::State& state) { distance(state, false, false); }
void BM_SelfDistance(benchmark::State& state) { distance(state, true, false); }
void BM_Naive_WorldDistance(benchmark::State& state) { distance(state, false, true); }
void BM_Naive_SelfDistance(benchmark::State& state) { distance(state, true, true); }
BENCHMARK(BM_WorldDistance);
BENCHMARK(BM_SelfDistance);
BENCHMARK(BM_Naive_WorldDistance);
BENCHMARK(BM_Naive_SelfDistance);

}  // namespace

BENCHMARK_MAIN();
