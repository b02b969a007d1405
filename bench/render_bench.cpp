// Renderer throughput on worlds/swarm.yaml (100 robots, 20 obstacles) at 1280x720
// with trails: render-only, and render + PNG encode + write to disk. Build with
// -DFORMATION_BUILD_BENCHMARKS=ON; see docs/performance.md.
#include <formation/render/frame_sequence.hpp>
#include <formation/render/renderer.hpp>
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

constexpr int kStepsPerFrame = 20;  // the sample's --frame-every
constexpr int kFrames = 500;        // iterations of each benchmark

const formation::World& world() {
  static const formation::World w = formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/swarm.yaml");
  return w;
}

// Every state of the run, simulated once, so the benchmarks time drawing only.
const std::vector<formation::State>& states() {
  static const std::vector<formation::State> all = [] {
    std::vector<formation::State> out;
    formation::RunOptions o;
    formation::FunctionRecorder keep([&out](const formation::StepView& v) { out.push_back(v.state); });
    o.recorders.push_back(&keep);
    formation::run_world(world(), o);
    return out;
  }();
  return all;
}

formation::render::RenderOptions options() {
  formation::render::RenderOptions o;
  o.width = 1280;
  o.height = 720;
  return o;
}

// One frame every kStepsPerFrame states, every state traced into the trails.
formation::render::Image next_frame(formation::render::Renderer& r, std::size_t frame) {
  const auto& all = states();
  const std::size_t first = frame * kStepsPerFrame;
  for (std::size_t k = first; k < first + kStepsPerFrame; ++k) r.trace(all[k % all.size()]);
  return r.frame(all[(first + kStepsPerFrame - 1) % all.size()]);
}

void BM_RenderFrame(benchmark::State& state) {
  states();
  formation::render::Renderer r(world(), options());
  std::size_t frame = 0;
  for (auto _ : state) benchmark::DoNotOptimize(next_frame(r, frame++).rgba.data());
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)->Iterations(kFrames)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same with the leader's potential as a heat map, recomputed every frame.
void BM_RenderFrameHeatMap(benchmark::State& state) {
  states();
  formation::render::RenderOptions o = options();
  o.heatmap_robot = world().leader;
  formation::render::Renderer r(world(), o);
  std::size_t frame = 0;
  for (auto _ : state) benchmark::DoNotOptimize(next_frame(r, frame++).rgba.data());
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrameHeatMap)->Iterations(100)->Unit(benchmark::kMillisecond)->UseRealTime();

// Sustained: the last iteration waits for every frame to be encoded and in place.
void BM_RenderToDisk(benchmark::State& state) {
  states();
  const fs::path dir = fs::temp_directory_path() / ("formation_render_bench_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  formation::render::Renderer r(world(), options());
  auto seq = std::make_unique<formation::render::FrameSequence>(dir.string(), true);
  std::size_t frame = 0;
  for (auto _ : state) {
    seq->push(next_frame(r, frame++));
    if (frame == kFrames) seq->commit();
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
  std::uintmax_t bytes = 0;
  for (const auto& e : fs::directory_iterator(dir)) bytes += e.file_size();
  state.counters["kB_per_frame"] = static_cast<double>(bytes) / frame / 1000;
  seq.reset();
  fs::remove_all(dir);
}
BENCHMARK(BM_RenderToDisk)->Iterations(kFrames)->Unit(benchmark::kMillisecond)->UseRealTime();

// One 1280x720 frame to PNG bytes at a zlib level (filter SUB, as the frames use).
void BM_EncodePng(benchmark::State& state) {
  states();
  formation::render::Renderer r(world(), options());
  formation::render::Image img;
  for (std::size_t f = 0; f < 300; ++f) img = next_frame(r, f);
  formation::render::PngOptions o;
  o.compression = static_cast<int>(state.range(0));
  std::size_t size = 0;
  for (auto _ : state) size = formation::render::encode_png(img, o).size();
  state.counters["kB"] = static_cast<double>(size) / 1000;
}
BENCHMARK(BM_EncodePng)->Arg(1)->Arg(6)->Arg(9)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
