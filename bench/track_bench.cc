// Tracking speed: `crashlab track`'s work (pipeline::Track, as the command
// runs it: the vehicles file and camera.yaml read, the clip tracked, the
// tracks mapped to the floor and written) against decoding alone
// (cv::VideoCapture reading every frame of the same file, nothing else), on
// 1280x720 footage the benchmark renders itself: the T-bone filmed straight
// down, once with colour caps and once with ArUco tags, once with two caps of
// one colour (appearance mode). Prints frames per second of each and the
// ratios tracking / decoding (target >= 0.8).
//
//   build/bench/track_bench [SCENARIO]   (default datasets/scenarios/t-bone.yaml)
//
// Wall-clock rates (FFmpeg decodes on its own threads, the same in both;
// OpenCV's parallel loops are limited to one thread, the two cores of this
// machine being shared); 5 interleaved repetitions each, ratios of the
// medians.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "bench/bench_util.h"
#include "core/output_dir.h"
#include "core/scenario.h"
#include "pipeline/track.h"
#include "sim/simulation.h"
#include "video/camera.h"
#include "video/render.h"

namespace {

namespace video = crashlab::video;

struct Clip {
  std::string path;
  std::string vehicles;  // the scenario file it was rendered from
  std::string mode;
};
std::map<std::string, Clip> g_clips;  // "color", "aruco", "alike"
std::string g_camera;                 // camera.yaml
std::filesystem::path g_dir;

void BM_DecodeOnly(benchmark::State& state, const std::string& clip) {
  double frames = 0;
  for (auto _ : state) {
    cv::VideoCapture cap(g_clips[clip].path, cv::CAP_FFMPEG);
    cv::Mat frame;
    while (cap.read(frame)) {
      benchmark::DoNotOptimize(frame.data);
      frames += 1;
    }
  }
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
}

void BM_Track(benchmark::State& state, const std::string& clip) {
  const Clip& c = g_clips[clip];
  crashlab::pipeline::TrackOptions options;
  options.video = c.path;
  options.camera = g_camera;
  options.vehicles = c.vehicles;
  options.mode = c.mode;
  options.out = (g_dir / ("out_" + clip)).string();
  double frames = 0;
  for (auto _ : state) {
    const crashlab::pipeline::TrackOutput r = crashlab::pipeline::Track(options, {});
    benchmark::DoNotOptimize(r.result.points.data());
    frames += r.result.summary.frames_read;
  }
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args;
  crashlab::bench::InitializeInterleaved(argc, argv, args);
  cv::setNumThreads(1);
  const std::string path = argc > 1 ? argv[1] : "datasets/scenarios/t-bone.yaml";
  const crashlab::core::Scenario colour = crashlab::core::LoadScenario(path);
  crashlab::core::Scenario tagged = colour;
  for (std::size_t i = 0; i < tagged.vehicles.size(); ++i)
    tagged.vehicles[i].marker = crashlab::core::MarkerSpec{static_cast<int>(i) + 1, ""};
  crashlab::core::Scenario alike = colour;  // both caps of one colour: appearance mode
  for (auto& v : alike.vehicles) v.marker.color = colour.vehicles[0].marker.color;
  crashlab::core::Scenario fine = colour;
  fine.output_rate_hz = fine.physics_rate_hz;
  const auto sim = crashlab::sim::Simulate(fine);
  crashlab::core::CameraSpec spec;  // 1280x720, 30 fps, straight down
  const video::Camera camera = video::CameraForScene(spec, colour.vehicles, sim.trajectory);
  g_dir = std::filesystem::temp_directory_path() /
          ("crashlab_track_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(g_dir);
  g_camera = (g_dir / "camera.yaml").string();
  video::SaveCamera(g_camera, camera);
  video::RenderOptions render;
  render.seed = colour.seed;
  for (const auto& [name, scenario, mode] :
       {std::tuple{"color", &colour, "color"},
        std::tuple{"aruco", static_cast<const crashlab::core::Scenario*>(&tagged), "aruco"},
        std::tuple{"alike", static_cast<const crashlab::core::Scenario*>(&alike), "appearance"}}) {
    Clip c;
    c.path = (g_dir / (std::string(name) + ".mp4")).string();
    c.vehicles = (g_dir / (std::string(name) + ".yaml")).string();
    c.mode = mode;
    video::RenderFootage(*scenario, sim.trajectory, camera, render, c.path);
    crashlab::core::WriteOutputFile(c.vehicles, crashlab::core::ScenarioToYaml(*scenario),
                                    c.vehicles);
    g_clips[name] = c;
  }
  for (const std::string clip : {"color", "aruco", "alike"}) {
    for (auto* b :
         {benchmark::RegisterBenchmark(("BM_DecodeOnly/" + clip).c_str(), BM_DecodeOnly, clip),
          benchmark::RegisterBenchmark(("BM_Track/" + clip).c_str(), BM_Track, clip)}) {
      b->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(1.0)
          ->Repetitions(5)
          ->ReportAggregatesOnly(true);
    }
  }
  crashlab::bench::MedianReporter reporter("frames_per_s");
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\n%s, 1280x720, %zu frames per clip:\n", colour.name.c_str(),
              static_cast<std::size_t>(sim.trajectory.size() / colour.vehicles.size() /
                                       colour.physics_rate_hz * spec.fps) +
                  1);
  for (const std::string clip : {"color", "aruco", "alike"}) {
    const double decode = reporter.Median("BM_DecodeOnly/" + clip);
    const double track = reporter.Median("BM_Track/" + clip);
    if (!(decode > 0.0 && track > 0.0)) continue;  // left out by --benchmark_filter
    std::printf(
        "  %-5s: decode only %.0f frames/s, crashlab track %.0f frames/s; ratio %.3f "
        "(target >= 0.8)\n",
        clip.c_str(), decode, track, track / decode);
  }
  std::filesystem::remove_all(g_dir);
  return 0;
}
