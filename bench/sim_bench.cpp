// Simulator and metrics costs per trial (docs/simulator.md has the numbers and the command):
//   ./build/bench/mpbench_sim_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/sim/metrics.hpp"
#include "mpbench/sim/simulator.hpp"

namespace mpb {
namespace {

// A 10 s flight through the default 20 x 10 x 5 m map: a lane along x with a lateral weave,
// as quintic Hermite pieces every 0.1 s (the shape ALTRO's knots give).
Trajectory weave_10s() {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p, v, a;
  const double T = 10, w = 1.2;
  for (int k = 0; k <= 100; ++k) {
    const double tk = T * k / 100;
    // x: rest-to-rest quintic over 16 m; y: 1.5 m weave; z: constant 2 m.
    const double s = tk / T, L = 16;
    const double x = 2 + L * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
    const double vx = L / T * (30 * s * s - 60 * std::pow(s, 3) + 30 * std::pow(s, 4));
    const double ax = L / (T * T) * (60 * s - 180 * s * s + 120 * std::pow(s, 3));
    const double y = 5 + 1.5 * std::sin(w * tk) * std::sin(M_PI * s);
    // Differentiate y numerically: exactness does not matter for a benchmark input.
    auto yf = [&](double tt) { return 5 + 1.5 * std::sin(w * tt) * std::sin(M_PI * tt / T); };
    const double h = 1e-4;
    const double vy = (yf(tk + h) - yf(tk - h)) / (2 * h);
    const double ay = (yf(tk + h) - 2 * y + yf(tk - h)) / (h * h);
    t.push_back(tk);
    p.emplace_back(x, y, 2);
    v.emplace_back(vx, vy, 0);
    a.emplace_back(ax, ay, 0);
  }
  return Trajectory::from_knots(t, p, v, a);
}

// The default map (20 x 10 x 5 m at 0.1 m, 1e6 cells) with 60 seeded vertical columns.
VoxelMap column_map() {
  VoxelMap map = VoxelMap::covering(Eigen::Vector3d::Zero(), Eigen::Vector3d(20, 10, 5), 0.1);
  Rng rng(42);
  for (int c = 0; c < 60; ++c) {
    const Eigen::Vector2d centre(rng.uniform(0, 20), rng.uniform(0, 10));
    const double r = rng.uniform(0.2, 0.6);
    for (int x = 0; x < map.dims().x(); ++x)
      for (int y = 0; y < map.dims().y(); ++y) {
        const Eigen::Vector3d q = map.to_center(Eigen::Vector3i(x, y, 0));
        if ((q.head<2>() - centre).norm() > r) continue;
        for (int z = 0; z < map.dims().z(); ++z) map.set_occupied(Eigen::Vector3i(x, y, z));
      }
  }
  return map;
}

// One 10 s flight; "flight s/s" is simulated seconds per CPU second.
void fly_10s(benchmark::State& state, const SimOptions& options) {
  const Trajectory t = weave_10s();
  const QuadrotorParams params;
  for (auto _ : state) {
    SimResult r = simulate(t, params, options);
    benchmark::DoNotOptimize(r.mean_tracking_error_m);
  }
  state.counters["steps/s"] = benchmark::Counter(
      10.0 * options.physics_rate_hz * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["flight s/s"] =
      benchmark::Counter(10.0 * state.iterations(), benchmark::Counter::kIsRate);
}

// The paper's set-up: 1000 Hz body, 100 Hz position loop, rotor lag (the trial's options).
void BM_Simulate10sPaperSetUp(benchmark::State& state) {
  fly_10s(state, SimOptions{});
}
BENCHMARK(BM_Simulate10sPaperSetUp)->Unit(benchmark::kMillisecond);

// The same with the seeded noise and gusts on.
void BM_Simulate10sNoiseAndGusts(benchmark::State& state) {
  SimOptions options;
  options.position_noise_m = 0.01;
  options.velocity_noise_mps = 0.02;
  options.gust_force_n = 1.5;
  options.seed = 3;
  fly_10s(state, options);
}
BENCHMARK(BM_Simulate10sNoiseAndGusts)->Unit(benchmark::kMillisecond);

// The earlier ideal simulator (500 Hz, controller every step, instant rotors).
void BM_Simulate10sIdeal500Hz(benchmark::State& state) {
  SimOptions options = SimOptions::ideal();
  options.sample_stride = 10;
  fly_10s(state, options);
}
BENCHMARK(BM_Simulate10sIdeal500Hz)->Unit(benchmark::kMillisecond);

void BM_JerkSquaredIntegral100Pieces(benchmark::State& state) {
  const Trajectory t = weave_10s();
  for (auto _ : state) benchmark::DoNotOptimize(jerk_squared_integral(t));
}
BENCHMARK(BM_JerkSquaredIntegral100Pieces)->Unit(benchmark::kMicrosecond);

void BM_CheckLimits10s(benchmark::State& state) {
  const Trajectory t = weave_10s();
  const RobotLimits limits;
  for (auto _ : state) benchmark::DoNotOptimize(check_limits(t, limits).max_thrust);
}
BENCHMARK(BM_CheckLimits10s)->Unit(benchmark::kMicrosecond);

void BM_ClearanceMapBuildDefaultMap(benchmark::State& state) {
  const VoxelMap map = column_map();
  for (auto _ : state) {
    ClearanceMap cm(map);
    benchmark::DoNotOptimize(cm.clearance(Eigen::Vector3d(1, 1, 1), 0.2));
  }
}
BENCHMARK(BM_ClearanceMapBuildDefaultMap)->Unit(benchmark::kMillisecond);

void BM_CollisionCheck10sReusedMap(benchmark::State& state) {
  const ClearanceMap cm(column_map());
  const Trajectory t = weave_10s();
  int samples = 0;
  for (auto _ : state) {
    const CollisionReport r = cm.check(t, 0.2, 0.05);
    samples = r.samples;
    benchmark::DoNotOptimize(r.min_clearance_m);
  }
  state.counters["samples"] = samples;
}
BENCHMARK(BM_CollisionCheck10sReusedMap)->Unit(benchmark::kMicrosecond);

void BM_CollisionCheckOneShot(benchmark::State& state) {
  const VoxelMap map = column_map();
  const Trajectory t = weave_10s();
  for (auto _ : state) benchmark::DoNotOptimize(check_collision(t, map, 0.2).collision);
}
BENCHMARK(BM_CollisionCheckOneShot)->Unit(benchmark::kMillisecond);

void BM_CheckFlownPath10s(benchmark::State& state) {
  const ClearanceMap cm(column_map());
  const SimResult flight = simulate(weave_10s(), QuadrotorParams{}, SimOptions{});
  for (auto _ : state) benchmark::DoNotOptimize(check_flown(cm, flight, 0.2).collision);
}
BENCHMARK(BM_CheckFlownPath10s)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace mpb

BENCHMARK_MAIN();
