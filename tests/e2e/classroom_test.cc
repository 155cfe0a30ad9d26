// docs/classroom.md's commands as a teacher runs them, on a rendered phone
// clip of the classroom scenario: the floor tags rendered where the scenario
// lays them, `calibrate` from them alone (the focal length estimated too, as
// for a phone of unknown optics), `reconstruct` with that camera. The floor's
// pose against the renderer's camera within 5 mm and 0.5 deg, the tracks
// against the renderer's truth within 2 mm (the accuracies docs/tracking.md
// promises for tags), the start speeds within 1 % and the Δv of the impact
// within max(3 %, 2 sigma) of the simulator's (calibration error included:
// the one rendered reconstruction that does not map the footage with the
// camera that rendered it), and `report` writes the page.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "e2e_util.h"
#include "video/camera.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;

double RotationErrorDeg(const video::Camera& a, const video::Camera& b) {
  // The angle of Ra Rb^T: acos((trace - 1) / 2).
  double trace = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      trace += a.rotation_camera_from_world[3 * i + k] * b.rotation_camera_from_world[3 * i + k];
    }
  }
  return std::acos(std::clamp(0.5 * (trace - 1.0), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(Classroom, FilmingGuideCommandsRun) {
  const fs::path dir = TempDir("classroom");
  const std::string scenario = fs::absolute("datasets/scenarios/classroom.yaml").string();
  const fs::path render = dir / "render", camera = dir / "camera.yaml", rec = dir / "crash";
  const RunResult r = RunCrashlab("render " + scenario + " --out " + render.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(render / "floor_tags.csv"));
  const RunResult c =
      RunCrashlab("calibrate --floor-tags " + (render / "floor_tags.csv").string() + " --image " +
                  (render / "footage.mp4").string() + " --out " + camera.string());
  ASSERT_EQ(c.exit_code, 0) << c.output;

  const video::Camera truth = video::LoadCamera(render / "camera.yaml");
  const video::Camera fitted = video::LoadCamera(camera);
  const auto& ta = truth.translation_camera_from_world_m;
  const auto& tb = fitted.translation_camera_from_world_m;
  const double floor_origin_mm = 1e3 * std::hypot(ta[0] - tb[0], ta[1] - tb[1], ta[2] - tb[2]);
  const auto ca = truth.CentreInWorld(), cb = fitted.CentreInWorld();
  const double centre_mm = 1e3 * std::hypot(ca[0] - cb[0], ca[1] - cb[1], ca[2] - cb[2]);
  const double rotation_deg = RotationErrorDeg(truth, fitted);
  std::printf(
      "classroom: floor origin in the camera off by %.2f mm, camera centre %.2f mm, rotation "
      "%.3f deg, focal length %.1f px (true %.1f)\n",
      floor_origin_mm, centre_mm, rotation_deg, fitted.fx_px, truth.fx_px);
  EXPECT_LT(floor_origin_mm, 5.0);
  EXPECT_LT(rotation_deg, 0.5);

  const RunResult rc =
      RunCrashlab("reconstruct " + (render / "footage.mp4").string() + " --camera " +
                  camera.string() + " --vehicles " + scenario + " --out " + rec.string());
  ASSERT_EQ(rc.exit_code, 0) << rc.output;
  std::map<std::pair<std::string, std::string>, std::array<double, 2>> truth_at;
  {
    std::istringstream in(ReadFile(render / "truth.csv"));
    std::string line;
    std::getline(in, line);  // t_s,frame,vehicle,x_m,y_m,...
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
      truth_at[{f[1], f[2]}] = {std::stod(f[3]), std::stod(f[4])};
    }
  }
  std::istringstream in(ReadFile(rec / "tracks.csv"));
  std::string line;
  std::getline(in, line);  // t_s,frame,vehicle,x_m,y_m,...
  double sum2 = 0.0, worst = 0.0;
  int n = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    if (f.size() < 5 || f[3].empty()) continue;
    const auto t = truth_at.at({f[1], f[2]});
    const double e2 = std::pow(std::stod(f[3]) - t[0], 2) + std::pow(std::stod(f[4]) - t[1], 2);
    sum2 += e2;
    worst = std::max(worst, std::sqrt(e2));
    ++n;
  }
  ASSERT_GT(n, 200);
  const double rmse_mm = 1e3 * std::sqrt(sum2 / n);
  std::printf("classroom: %d tracked points, RMSE %.3f mm, worst %.3f mm\n", n, rmse_mm,
              1e3 * worst);
  EXPECT_LT(rmse_mm, 2.0);
  EXPECT_TRUE(fs::exists(rec / "motion.csv"));

  // The reconstruction through the camera calibrated from the footage (not
  // the renderer's, as in RenderedReconstruction), against the simulator's
  // truth: the same scenario simulated (the render's own simulation, same
  // seed, same physics), its first rows and its collision pulse.
  const fs::path sim = dir / "sim";
  ASSERT_EQ(RunCrashlab("simulate " + scenario + " -q --out " + sim.string()).exit_code, 0);
  const auto events = nlohmann::json::parse(ReadFile(sim / "events.json"));
  ASSERT_FALSE(events["collisions"].empty());
  const auto& truth_pulse = events["collisions"][0];
  const auto j = nlohmann::json::parse(ReadFile(rec / "reconstruction.json"));
  std::map<std::string, double> start_speed;
  {
    std::istringstream rows(ReadFile(sim / "trajectory.csv"));
    std::getline(rows, line);  // t_s,vehicle,x_m,y_m,heading_deg,vx_mps,vy_mps,...
    for (int i = 0; i < 2 && std::getline(rows, line); ++i) {
      std::vector<std::string> f;
      std::stringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
      start_speed[f[1]] = std::hypot(std::stod(f[5]), std::stod(f[6]));
    }
  }
  for (const auto& [name, speed] : start_speed) {
    // The kinematic windows' start, the check beside the answer: the
    // tracking through the calibrated camera.
    const auto& initial = j["vehicles"][name]["window_fit"]["initial"];
    const double fitted = initial["speed_mps"]["value"], sigma = initial["speed_mps"]["sigma"];
    const double err = std::abs(fitted - speed) / speed;
    std::printf(
        "classroom %s: start speed %.4f +- %.4f m/s through the calibrated camera (true "
        "%.4f, %.2f %%, %.1f sigma)\n",
        name.c_str(), fitted, sigma, speed, 100 * err, err * speed / sigma);
    // A calibration error scales and shears the floor: its pose within 5 mm
    // and 0.5 deg (above) over the 1.9 m to the floor, with the focal length
    // fitted, is a scale error of a few tenths of a per cent, on top of the
    // 0.2 % RenderedReconstruction allows the tracking from the true camera;
    // no sigma here holds it (the fit sees the tracks, not the calibration),
    // so the limit is the 1 % of issue #4, not the sigma.
    EXPECT_LT(err, 0.01) << name;
    // The answer, simulation in the loop's start, within twice its sigma.
    const auto& answer = j["vehicles"][name]["initial"]["speed_mps"];
    const double a = answer["value"], a_sigma = answer["sigma"];
    std::printf("classroom %s: the answer's start speed %.4f +- %.4f m/s (%.1f sigma)\n",
                name.c_str(), a, a_sigma, std::abs(a - speed) / a_sigma);
    EXPECT_LT(std::abs(a - speed), 2.0 * a_sigma) << name;
  }
  // The impact, by simulation in the loop (reconstruct's default with a whole
  // scenario) against the simulator's pulse: Δv within max(3 %, 2 sigma), as
  // RenderedReconstruction asserts from the true camera; 3 % because the
  // calibration's scale error enters every speed alike (well under 1 %,
  // above) and the pulse's own roughness a little more.
  const auto& impact = j["impact"];
  ASSERT_EQ(impact["method"].get<std::string>(), "simulation in the loop") << rc.output;
  for (const auto& [name, speed] : start_speed) {
    const double dv = impact["delta_v_mps"][name]["value"],
                 dv_true = truth_pulse["delta_v_mps"][name];
    const double sigma = impact["delta_v_mps"][name]["sigma"];
    std::printf("classroom %s: delta-v %.4f +- %.4f m/s (simulator's pulse %.4f, %.1f %%)\n",
                name.c_str(), dv, sigma, dv_true, 100 * std::abs(dv - dv_true) / dv_true);
    EXPECT_LT(std::abs(dv - dv_true), std::max(0.03 * dv_true, 2.0 * sigma)) << name;
  }

  // The guide's last command: the page a teacher looks at (checked in a
  // browser by ReportCli.*).
  const RunResult page = RunCrashlab("report " + rec.string());
  ASSERT_EQ(page.exit_code, 0) << page.output;
  const std::string html = ReadFile(rec / "report.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("data:image/jpeg;base64,"), std::string::npos);  // the key frames
}

}  // namespace
}  // namespace crashlab::e2e
