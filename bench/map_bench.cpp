// Map benchmarks on default 20 x 10 x 5 m maps (issue 2 targets on the 2-core machine: each
// generator <= 30 ms, ECS at 0.2 m <= 20 ms, inflation at 0.1 m by 0.3 m <= 30 ms, medians).
//   ./build/bench/mpbench_map_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include "mpbench/map/ecs.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb {
namespace {

Environment make(const char* kind, uint64_t seed) {
  return generate_environment(kind, nlohmann::json::object(), seed).value();
}

// Generation = building the scene (obstacle maps track occupancy on a 0.2 m grid while placing).
void BM_Generate(benchmark::State& state, const char* kind) {
  uint64_t seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(make(kind, seed++ % 16 + 1));
}
BENCHMARK_CAPTURE(BM_Generate, maze, "maze")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Generate, obstacle, "obstacle")->Unit(benchmark::kMillisecond);

// Generation followed by rasterisation at the ECS (0.2 m) or planning (0.1 m) resolution.
void BM_Rasterize(benchmark::State& state, const char* kind) {
  const double res = static_cast<double>(state.range(0)) / 100.0;
  const Environment env = make(kind, 7);
  for (auto _ : state) benchmark::DoNotOptimize(env.rasterize(res));
}
BENCHMARK_CAPTURE(BM_Rasterize, maze, "maze")->Arg(20)->Arg(10)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Rasterize, obstacle, "obstacle")
    ->Arg(20)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond);

// What the experiment runner does per map: generate, then grid at the planning resolution.
void BM_GenerateAndRasterize(benchmark::State& state, const char* kind) {
  uint64_t seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(make(kind, seed++ % 16 + 1).rasterize(0.1));
}
BENCHMARK_CAPTURE(BM_GenerateAndRasterize, maze, "maze")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_GenerateAndRasterize, obstacle, "obstacle")->Unit(benchmark::kMillisecond);

// Inflation by 0.3 m of the 0.1 m planning map (1,000,000 cells).
void BM_Inflate(benchmark::State& state, const char* kind) {
  const VoxelMap map = make(kind, 7).rasterize(0.1);
  for (auto _ : state) benchmark::DoNotOptimize(map.inflated(0.3));
}
BENCHMARK_CAPTURE(BM_Inflate, maze, "maze")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Inflate, obstacle, "obstacle")->Unit(benchmark::kMillisecond);

// ECS on the 0.2 m grid (125,000 cells).
void BM_Ecs(benchmark::State& state, const char* kind) {
  const VoxelMap grid = make(kind, 7).rasterize(0.2);
  for (auto _ : state) benchmark::DoNotOptimize(compute_ecs(grid));
}
BENCHMARK_CAPTURE(BM_Ecs, maze, "maze")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Ecs, obstacle, "obstacle")->Unit(benchmark::kMillisecond);

// Ten feasibility-filtered problems on the inflated 0.1 m map (components + the maze's fixed
// problem, which needs one breadth-first search).
void BM_SampleProblems(benchmark::State& state, const char* kind) {
  const VoxelMap map = make(kind, 7).rasterize(0.1);
  const VoxelMap inflated = map.inflated(0.3);
  for (auto _ : state) benchmark::DoNotOptimize(sample_problems(inflated, map.record, 10, 3, 14.0));
}
BENCHMARK_CAPTURE(BM_SampleProblems, maze, "maze")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SampleProblems, obstacle, "obstacle")->Unit(benchmark::kMillisecond);

void BM_EncodeMpmap(benchmark::State& state) {
  const VoxelMap map = make("obstacle", 7).rasterize(0.1);
  for (auto _ : state) benchmark::DoNotOptimize(encode_mpmap(map));
}
BENCHMARK(BM_EncodeMpmap)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mpb

BENCHMARK_MAIN();
