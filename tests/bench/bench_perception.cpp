// SPDX-License-Identifier: Apache-2.0
// Cross-modal refinement on one core (issue 4): per-frame time excluding the segmentation model
// (goal <= 20 ms), DBSCAN clustering of the first scan, and memory over 5,000 frames. The frames
// are the perception ablation's flight (tests/scenario/perception_ablation_flight.hpp) with the
// simulated foundation model; the model's own time is paused out.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "flyco/perception/cross_modal_refiner.hpp"
#include "perception_ablation_flight.hpp"

namespace {

using namespace flyco;

// The model, with its time taken out of the measurement.
class UntimedModel final : public perception::Segmenter {
 public:
  explicit UntimedModel(perception::Segmenter& inner) : inner_(inner) {}
  benchmark::State* state = nullptr;
  platform::Status segment(const perception::SegmentRequest& r, perception::Segmentation& out) override {
    if (state) state->PauseTiming();
    platform::Status s = inner_.segment(r, out);
    if (state) state->ResumeTiming();
    return s;
  }
  const char* name() const override { return inner_.name(); }

 private:
  perception::Segmenter& inner_;
};

struct RecordedFrame {
  scenario::AblationFrame frame;
  cv::Mat3b image;
  cv::Mat_<std::uint16_t> ids;
};

struct Recording {
  scenario::AblationWorld world;
  std::vector<RecordedFrame> frames;
  std::size_t points = 0;
  cv::Rect prompt_box;
};

// The ablation flight's frames, rendered once.
const Recording& recording() {
  static Recording* r = [] {
    auto* rec = new Recording;
    if (!scenario::build_ablation_world(rec->world).is_ok()) return rec;
    scenario::AblationFlight flight(rec->world, 20'000, 640, 360);
    hal::sim::RenderedImage image;
    for (int k = 0; k < scenario::AblationFlight::kFrames; ++k) {
      RecordedFrame f;
      flight.frame(k, f.frame, image);
      f.image = scenario::AblationFlight::bgr_of(image).clone();
      f.ids = scenario::AblationFlight::ids_of(image).clone();
      rec->points += f.frame.points.size();
      rec->frames.push_back(std::move(f));
    }
    cv::Mat1b target;
    cv::compare(rec->frames[0].ids, cv::Scalar(rec->world.target), target, cv::CMP_EQ);
    rec->prompt_box = cv::boundingRect(target);
    return rec;
  }();
  return *r;
}

perception::PerceptionFrame frame_of(const RecordedFrame& f, std::uint64_t k) {
  return {k, platform::Nanos(std::int64_t(k) * 100'000'000), f.image, f.frame.view, f.frame.points};
}

std::size_t resident_kib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  std::size_t value = 0;
  while (status >> key) {
    if (key == "VmRSS:") {
      status >> value;
      return value;
    }
  }
  return 0;
}

void BM_RefinementPerFrame(benchmark::State& state) {
  const Recording& rec = recording();
  if (rec.frames.empty()) return state.SkipWithError("no world");
  perception::SimSegmenter model(scenario::ablation_model(rec.world));
  UntimedModel untimed(model);
  perception::CrossModalRefiner refiner(untimed);
  model.set_object_ids(rec.frames[0].ids);
  if (!refiner.start(frame_of(rec.frames[0], 0), {"scan the red-brick building", {cv::Rect2f(rec.prompt_box)}, {}}).is_ok())
    return state.SkipWithError("start failed");
  untimed.state = &state;
  perception::PerceptionResult out;
  std::uint64_t k = 1;
  for (auto _ : state) {
    const RecordedFrame& f = rec.frames[std::size_t(k % rec.frames.size())];
    state.PauseTiming();
    model.set_object_ids(f.ids);
    state.ResumeTiming();
    if (!refiner.process(frame_of(f, k), out).is_ok()) return state.SkipWithError("process failed");
    ++k;
  }
  untimed.state = nullptr;
  state.counters["cells"] = double(refiner.clusters().stats().cells);
  state.counters["reinit_per_frame"] = double(refiner.counters().reinitialisations) / double(k - 1);
  state.counters["points_per_frame"] = double(rec.points) / double(rec.frames.size());
  state.SetLabel("640x360 frames, 20,000 LiDAR rays per frame, model time excluded");
}
BENCHMARK(BM_RefinementPerFrame)->Unit(benchmark::kMillisecond)->Iterations(290)->Repetitions(3)->ReportAggregatesOnly(true);

// DBSCAN over the cells of a first scan of at least `range(0)` points (several sweeps from the
// first pose), plus the labels from the first mask.
void BM_FirstScanClustering(benchmark::State& state) {
  scenario::AblationWorld world;
  if (!scenario::build_ablation_world(world).is_ok()) return state.SkipWithError("no world");
  scenario::AblationFlight flight(world, 20'000, 640, 360);
  scenario::AblationFrame f;
  hal::sim::RenderedImage image;
  flight.frame(0, f, image);
  cv::Mat1b mask;
  cv::compare(scenario::AblationFlight::ids_of(image), cv::Scalar(world.target), mask, cv::CMP_EQ);
  flight.scan_points(0, std::size_t(state.range(0)), f);
  for (auto _ : state) {
    perception::GeometricClusters clusters;
    clusters.initialise(f.points, f.view, mask);
    benchmark::DoNotOptimize(clusters.stats());
  }
  state.counters["points"] = double(f.points.size());
}
BENCHMARK(BM_FirstScanClustering)->Arg(10'000)->Arg(20'000)->Arg(40'000)->Unit(benchmark::kMillisecond);

// Memory over 5,000 frames (the orbit flown again and again): resident set, memory bank and
// cells at every 1,000 frames, as counters.
void BM_MemoryOver5000Frames(benchmark::State& state) {
  const Recording& rec = recording();
  if (rec.frames.empty()) return state.SkipWithError("no world");
  for (auto _ : state) {
    perception::SimSegmenter model(scenario::ablation_model(rec.world));
    perception::CrossModalRefiner refiner(model);
    model.set_object_ids(rec.frames[0].ids);
    if (!refiner.start(frame_of(rec.frames[0], 0), {"scan the red-brick building", {cv::Rect2f(rec.prompt_box)}, {}}).is_ok())
      return state.SkipWithError("start failed");
    perception::PerceptionResult out;
    for (std::uint64_t k = 1; k <= 5000; ++k) {
      const RecordedFrame& f = rec.frames[std::size_t(k % rec.frames.size())];
      model.set_object_ids(f.ids);
      if (!refiner.process(frame_of(f, k), out).is_ok()) return state.SkipWithError("process failed");
      if (k % 1000 == 0) {
        const std::string at = std::to_string(k / 1000) + "k";
        state.counters["rss_kib_" + at] = double(resident_kib());
        state.counters["bank_kib_" + at] = double(refiner.memory().bytes()) / 1024.0;
        state.counters["cells_" + at] = double(refiner.clusters().stats().cells);
      }
    }
  }
}
BENCHMARK(BM_MemoryOver5000Frames)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
