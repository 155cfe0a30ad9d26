// End to end on rendered footage: every bundled scenario simulated, rendered
// at 1280x720, 30 fps with the renderer's default motion blur, noise,
// vignetting and H.264, straight down and tilted 35 degrees (a hand-held
// view), then tracked and mapped to the marker plane, against the renderer's
// ground truth (the true pose at each frame's timestamp).
//
// ArUco mode (each scenario's vehicles given tags 1 and 2): position RMSE
// <= 2 mm, heading RMSE <= 1 deg per vehicle. Colour mode (the bundled red
// and blue caps): position RMSE <= 5 mm. Both: no identity swap, >= 99 % of
// frames tracked, every frame tracked within 0.2 s of the impact.
//
// Cost: two renders per (scenario, view), a few seconds each in a Release
// build. Under AddressSanitizer (several times slower) only the T-bone runs,
// unless CRASHLAB_RENDERED_ALL=1; CRASHLAB_RENDERED_SUBSET=1 asks for the same
// subset in any build.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "core/scenario.h"
#include "sim/simulation.h"
#include "tests/video/csrt_baseline.h"
#include "video/camera.h"
#include "video/render.h"
#include "video/tracker.h"

namespace crashlab::video {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

bool SubsetOnly() {
  const char* all = std::getenv("CRASHLAB_RENDERED_ALL");
  if (all != nullptr && std::string(all) == "1") return false;
  const char* subset = std::getenv("CRASHLAB_RENDERED_SUBSET");
  return kSanitized || (subset != nullptr && std::string(subset) == "1");
}

// The scenarios instantiated: all, or the T-bone only under sanitizers (so
// nothing is registered only to be skipped).
std::vector<std::string> Scenarios() {
  if (SubsetOnly()) return {"t-bone"};
  return {"t-bone", "head-on", "rear-end", "glancing", "love-lamp", "dark-crossing"};
}

struct Accuracy {
  int frames = 0;
  std::vector<int> found;
  std::vector<double> rmse_mm, rmse_px, heading_rmse_deg, worst_mm;
  std::vector<double> first_mm;  // in the first frame, whose exposure starts before t = 0
  std::vector<int> worst_frame, swaps, heading_rows;
  int missing_near_impact = 0;
};

double WrapDeg(double d) { return std::remainder(d, 360.0); }

// Per vehicle against truth; a swap is a row nearer the other vehicle's true
// position than its own by more than 10 mm.
Accuracy Compare(const TrackResult& r, const std::vector<TruthSample>& truth, int n,
                 std::optional<double> impact_t_s) {
  Accuracy a;
  a.frames = static_cast<int>(truth.size()) / n;
  a.found.assign(n, 0);
  a.swaps.assign(n, 0);
  a.heading_rows.assign(n, 0);
  a.worst_frame.assign(n, -1);
  a.worst_mm.assign(n, 0.0);
  a.first_mm.assign(n, -1.0);
  std::vector<double> se(n, 0.0), se_px(n, 0.0), se_h(n, 0.0);
  for (const Detection& p : r.points) {
    if (p.quality == TrackQuality::kTruncated) continue;
    const TruthSample& own = truth.at(static_cast<std::size_t>(p.frame * n + p.vehicle));
    const bool near_impact = impact_t_s && std::fabs(own.t_s - *impact_t_s) <= 0.2;
    if (!p.found() || !p.floor_m) {
      if (near_impact) ++a.missing_near_impact;
      continue;
    }
    ++a.found[p.vehicle];
    const double d = std::hypot(p.floor_m->x - own.x_m, p.floor_m->y - own.y_m);
    se[p.vehicle] += d * d;
    if (p.frame == 0) a.first_mm[p.vehicle] = d * 1e3;
    se_px[p.vehicle] += std::pow(p.u_px - own.u_px, 2) + std::pow(p.v_px - own.v_px, 2);
    if (d > a.worst_mm[p.vehicle] * 1e-3) {
      a.worst_mm[p.vehicle] = d * 1e3;
      a.worst_frame[p.vehicle] = p.frame;
    }
    for (int o = 0; o < n; ++o) {
      if (o == p.vehicle) continue;
      const TruthSample& other = truth.at(static_cast<std::size_t>(p.frame * n + o));
      if (std::hypot(p.floor_m->x - other.x_m, p.floor_m->y - other.y_m) + 0.010 < d)
        ++a.swaps[p.vehicle];
    }
    if (p.heading_rad) {
      const double dh = WrapDeg((*p.heading_rad - own.heading_rad) * 180.0 / M_PI);
      se_h[p.vehicle] += dh * dh;
      ++a.heading_rows[p.vehicle];
    }
  }
  for (int v = 0; v < n; ++v) {
    const double c = std::max(1, a.found[v]);
    a.rmse_mm.push_back(1e3 * std::sqrt(se[v] / c));
    a.rmse_px.push_back(std::sqrt(se_px[v] / c));
    a.heading_rmse_deg.push_back(std::sqrt(se_h[v] / std::max(1, a.heading_rows[v])));
  }
  return a;
}

// A scenario ready to render: simulated at every physics step (markers do
// not change the physics), a camera framing it (1280x720, 30 fps, 70 deg,
// tilted by `tilt_deg`), the default render options, the marker planes.
struct Scene {
  sim::SimResult sim;
  Camera camera;
  RenderOptions render;  // default blur, noise, vignetting
  std::vector<double> heights_m;
};

Scene SceneOf(const core::Scenario& scenario, double tilt_deg) {
  Scene scene;
  core::Scenario fine = scenario;
  fine.output_rate_hz = fine.physics_rate_hz;
  scene.sim = sim::Simulate(fine);
  core::CameraSpec spec;
  spec.tilt_deg = tilt_deg;
  scene.camera = CameraForScene(spec, scenario.vehicles, scene.sim.trajectory);
  scene.render.fps = spec.fps;
  scene.render.seed = scenario.seed;
  for (const auto& v : scenario.vehicles) scene.heights_m.push_back(v.height_m);
  return scene;
}

using Case = std::tuple<std::string, double>;  // scenario stem, tilt [deg]

class RenderedTrackingTest : public ::testing::TestWithParam<Case> {};

TEST_P(RenderedTrackingTest, ArucoAndColourMatchTruth) {
  const auto& [stem, tilt_deg] = GetParam();
  const core::Scenario colour = core::LoadScenario("datasets/scenarios/" + stem + ".yaml");
  core::Scenario tagged = colour;
  for (std::size_t i = 0; i < tagged.vehicles.size(); ++i) {
    tagged.vehicles[i].marker = core::MarkerSpec{static_cast<int>(i) + 1, ""};
  }
  const int n = static_cast<int>(colour.vehicles.size());
  ASSERT_EQ(n, 2);

  const Scene scene = SceneOf(colour, tilt_deg);
  const sim::SimResult& sim_result = scene.sim;
  const Camera& camera = scene.camera;
  const RenderOptions& render = scene.render;
  const std::vector<double>& heights_m = scene.heights_m;
  const std::optional<double> impact_t_s =
      sim_result.collisions.empty() ? std::nullopt
                                    : std::optional<double>(sim_result.collisions[0].t_s);

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("crashlab_rendered_" + stem + "_" + std::to_string(static_cast<int>(tilt_deg)) + "_" +
       std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);

  struct Run {
    const char* mode;
    const core::Scenario* scenario;
    TrackMode track_mode;
  };
  for (const Run& run :
       {Run{"aruco", &tagged, TrackMode::kAruco}, Run{"color", &colour, TrackMode::kColor}}) {
    SCOPED_TRACE(run.mode);
    const std::filesystem::path video = dir / (std::string(run.mode) + ".mp4");
    const RenderResult rendered =
        RenderFootage(*run.scenario, sim_result.trajectory, camera, render, video);
    std::vector<VehicleToTrack> vehicles;
    for (const auto& v : run.scenario->vehicles) {
      VehicleToTrack t;
      t.name = v.name;
      t.aruco_id = v.marker.aruco_id;
      if (!v.marker.color.empty()) t.color = ParseMarkerColor(v.marker.color);
      vehicles.push_back(t);
    }
    TrackerOptions options;
    options.mode = run.track_mode;
    TrackResult r = TrackVideo(video.string(), vehicles, options);
    MapTracksToFloor(camera, options.min_speed_for_heading_mps, r, heights_m);
    const Accuracy a = Compare(r, rendered.truth, n, impact_t_s);
    for (int v = 0; v < n; ++v) {
      std::printf(
          "[ rendered ] %-13s tilt %2.0f %-5s %-4s: RMSE %.2f mm (%.2f px), worst %.2f mm at frame "
          "%d, first frame %.2f mm, heading RMSE %.3f deg (%d rows), tracked %d/%d, swaps %d\n",
          stem.c_str(), tilt_deg, run.mode, vehicles[v].name.c_str(), a.rmse_mm[v], a.rmse_px[v],
          a.worst_mm[v], a.worst_frame[v], a.first_mm[v], a.heading_rmse_deg[v], a.heading_rows[v],
          a.found[v], a.frames, a.swaps[v]);
      EXPECT_EQ(a.swaps[v], 0);
      EXPECT_GE(a.found[v], 0.99 * a.frames);
      if (run.track_mode == TrackMode::kAruco) {
        EXPECT_LE(a.rmse_mm[v], 2.0);
        EXPECT_LE(a.heading_rmse_deg[v], 1.0);
        EXPECT_EQ(a.heading_rows[v], a.found[v]) << "a tag gives a heading in every row";
        // The first frame is as good as the rest: its exposure shows the
        // robot moving before t = 0, as a camera would, not parked at its
        // start (which put a cruising tag ~0.6 mm ahead).
        EXPECT_GE(a.first_mm[v], 0.0);
        EXPECT_LE(a.first_mm[v], 3.0 * a.rmse_mm[v] + 0.05);
      } else {
        EXPECT_LE(a.rmse_mm[v], 5.0);
      }
    }
    std::printf(
        "[ rendered ] %-13s tilt %2.0f %-5s: impact at %s, rows missing within 0.2 s: %d; %s\n",
        stem.c_str(), tilt_deg, run.mode,
        impact_t_s ? (std::to_string(*impact_t_s) + " s").c_str() : "none", a.missing_near_impact,
        r.summary.BriefReport().c_str());
    EXPECT_EQ(a.missing_near_impact, 0);
    EXPECT_FALSE(r.summary.truncated);

    // Searching only windows around the predictions finds what a search of
    // every whole frame finds: exactly in colour mode (every step is local);
    // in ArUco mode to a fraction of a pixel (in a window the tag is
    // thresholded at one scale sized to it, not OpenCV's three, and a tag's
    // first corner estimate comes from a contour of that thresholded crop).
    // Measured: at most 0.0035 px in 11 of the 12 footages, 0.11 px in the
    // worst row of dark-crossing at 35 degrees of tilt; asserted 0.15 px.
    TrackerOptions whole = options;
    whole.search_radius_px = 0.0;
    const TrackResult w = TrackVideo(video.string(), vehicles, whole);
    ASSERT_EQ(w.points.size(), r.points.size());
    double most_px = 0.0;
    int lost = 0, gained = 0;  // rows only the whole-frame / only the windowed search found
    for (std::size_t i = 0; i < w.points.size(); ++i) {
      if (w.points[i].found() != r.points[i].found()) {
        ++(w.points[i].found() ? lost : gained);
        continue;
      }
      if (!w.points[i].found()) continue;
      most_px = std::max(most_px, std::hypot(w.points[i].u_px - r.points[i].u_px,
                                             w.points[i].v_px - r.points[i].v_px));
    }
    std::printf(
        "[ rendered ] %-13s tilt %2.0f %-5s: windowed vs whole-frame search: %d rows found by "
        "the whole-frame search only, %d by the windowed one only, largest difference %.2g px\n",
        stem.c_str(), tilt_deg, run.mode, lost, gained, most_px);
    // Windows never lose a detection. (A tag thresholded at one scale sized
    // to it can be found where OpenCV's three scales over the whole frame
    // miss it.)
    EXPECT_EQ(lost, 0);
    if (run.track_mode == TrackMode::kColor) {
      EXPECT_EQ(gained, 0);
      EXPECT_EQ(most_px, 0.0);
    } else {
      EXPECT_LE(most_px, 0.15);
    }
  }
  std::filesystem::remove_all(dir);
}

// Side by side on a rendered clip (T-bone, straight down, colour caps):
// OpenCV's CSRT tracker (contrib), one per vehicle, started on the cap's box
// of crashlab's frame-0 detection, against crashlab's colour mode, both on
// the renderer's truth. Timings are printed, never asserted.
TEST(RenderedCsrtTest, SideBySide) {
  const core::Scenario sc = core::LoadScenario("datasets/scenarios/t-bone.yaml");
  core::Scenario fine = sc;
  fine.output_rate_hz = fine.physics_rate_hz;
  const sim::SimResult sim_result = sim::Simulate(fine);
  const Camera camera = CameraForScene(core::CameraSpec{}, sc.vehicles, sim_result.trajectory);
  RenderOptions render;
  render.seed = sc.seed;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("crashlab_rendered_csrt_" +
       std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path video = dir / "color.mp4";
  const RenderResult rendered = RenderFootage(sc, sim_result.trajectory, camera, render, video);
  std::vector<VehicleToTrack> vehicles;
  std::vector<double> heights_m;
  for (const auto& v : sc.vehicles) {
    vehicles.push_back({v.name, ParseMarkerColor(v.marker.color)});
    heights_m.push_back(v.height_m);
  }
  const auto t0 = std::chrono::steady_clock::now();
  TrackResult ours = TrackVideo(video.string(), vehicles, TrackerOptions{});
  MapTracksToFloor(camera, 0.02, ours, heights_m);
  const double ours_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  testing::CsrtRun csrt = testing::RunCsrt(video.string(), ours, 2);
  ASSERT_TRUE(csrt.opened);
  TrackResult& theirs = csrt.tracks;
  const double csrt_s = csrt.seconds;
  MapTracksToFloor(camera, 0.02, theirs, heights_m);
  const Accuracy a = Compare(ours, rendered.truth, 2, std::nullopt);
  const Accuracy b = Compare(theirs, rendered.truth, 2, std::nullopt);
  const int frames = ours.summary.frames_read;
  for (int v = 0; v < 2; ++v) {
    std::printf(
        "[ rendered side by side ] t-bone %-4s: crashlab color RMSE %.2f mm (%.2f px), swaps %d, "
        "tracked %d/%d | OpenCV CSRT RMSE %.2f mm (%.2f px), worst %.1f mm, swaps %d, tracked "
        "%d/%d\n",
        vehicles[v].name.c_str(), a.rmse_mm[v], a.rmse_px[v], a.swaps[v], a.found[v], a.frames,
        b.rmse_mm[v], b.rmse_px[v], b.worst_mm[v], b.swaps[v], b.found[v], b.frames);
  }
  std::printf(
      "[ rendered side by side ] crashlab color %.0f frames/s (both vehicles, whole pipeline "
      "incl. decoding); CSRT %.0f frames/s (two trackers, decoding excluded)\n",
      frames / ours_s, frames / csrt_s);
  for (int v = 0; v < 2; ++v) {
    EXPECT_EQ(a.swaps[v], 0);
    EXPECT_LE(a.rmse_mm[v], 5.0);
    EXPECT_GT(b.found[v], 0);
  }
  std::filesystem::remove_all(dir);
}

// Caps of the colours nearest the floor's (orange and yellow on the beige
// linoleum), purple and pink, and two robots with caps of one colour (green:
// appearance mode, --mode auto's choice): each scenario straight down, <= 2 mm
// RMSE and no swap.
class RenderedCapColoursTest : public ::testing::TestWithParam<std::string> {};

TEST_P(RenderedCapColoursTest, EveryColourAndLookAlikes) {
  const std::string stem = GetParam();
  const core::Scenario base = core::LoadScenario("datasets/scenarios/" + stem + ".yaml");
  ASSERT_EQ(base.vehicles.size(), 2u);
  const Scene scene = SceneOf(base, 0.0);
  const sim::SimResult& sim_result = scene.sim;
  const Camera& camera = scene.camera;
  const std::vector<double>& heights_m = scene.heights_m;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("crashlab_caps_" + stem + "_" +
       std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  const std::array<std::array<const char*, 2>, 3> pairs = {
      {{"orange", "purple"}, {"yellow", "pink"}, {"green", "green"}}};
  for (const auto& pair : pairs) {
    core::Scenario sc = base;
    sc.vehicles[0].marker.color = pair[0];
    sc.vehicles[1].marker.color = pair[1];
    const bool same = std::string(pair[0]) == pair[1];
    const std::filesystem::path video = dir / (std::string(pair[0]) + "_" + pair[1] + ".mp4");
    const RenderResult rendered =
        RenderFootage(sc, sim_result.trajectory, camera, scene.render, video);
    std::vector<VehicleToTrack> vehicles;
    for (const auto& v : sc.vehicles)
      vehicles.push_back({v.name, ParseMarkerColor(v.marker.color)});
    TrackerOptions options;
    options.mode = same ? TrackMode::kAppearance : TrackMode::kColor;
    TrackResult r = TrackVideo(video.string(), vehicles, options);
    MapTracksToFloor(camera, options.min_speed_for_heading_mps, r, heights_m);
    const Accuracy a = Compare(r, rendered.truth, 2, std::nullopt);
    for (int v = 0; v < 2; ++v) {
      std::printf(
          "[ caps ] %-13s %-6s/%-6s %-10s %-5s: RMSE %.2f mm, worst %.2f mm, tracked %d/%d, "
          "swaps %d\n",
          stem.c_str(), pair[0], pair[1], same ? "appearance" : "color", vehicles[v].name.c_str(),
          a.rmse_mm[v], a.worst_mm[v], a.found[v], a.frames, a.swaps[v]);
      EXPECT_EQ(a.swaps[v], 0) << pair[0] << "/" << pair[1];
      EXPECT_GE(a.found[v], 0.99 * a.frames) << pair[0] << "/" << pair[1];
      EXPECT_LE(a.rmse_mm[v], 2.0) << pair[0] << "/" << pair[1];
    }
  }
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(BundledScenarios, RenderedCapColoursTest, ::testing::ValuesIn(Scenarios()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           std::string name = param_info.param;
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

INSTANTIATE_TEST_SUITE_P(BundledScenarios, RenderedTrackingTest,
                         ::testing::Combine(::testing::ValuesIn(Scenarios()),
                                            ::testing::Values(0.0, 35.0)),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           std::string name =
                               std::get<0>(param_info.param) + "_tilt" +
                               std::to_string(static_cast<int>(std::get<1>(param_info.param)));
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

}  // namespace
}  // namespace crashlab::video
