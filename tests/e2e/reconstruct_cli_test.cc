// crashlab reconstruct on the real air-table footage: both pucks' speeds
// before and after the impact, with uncertainties, and the momentum balance
// (equal masses). The pucks glide freely after the impact, so the fit after it
// may span 0.3 s (the default, 0.15 s, suits robots that keep pushing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/tracks.h"
#include "core/units.h"
#include "e2e_util.h"
#include "estimation/motion_fit.h"
#include "video/marks_frame.h"
#include "video/trk.h"
#include "video/trz.h"

namespace crashlab::e2e {
namespace {

namespace fs = std::filesystem;
const fs::path kReal = "datasets/real/pucks_collide";

// `crashlab reconstruct` on the real clip with its Tracker calibration.
RunResult ReconstructPucks(const std::string& options, const fs::path& out) {
  return RunCrashlab("reconstruct " + fs::absolute(kReal / "videos/PucksCollide.mp4").string() +
                     " --trk " + fs::absolute(kReal / "PucksCollide.trk").string() +
                     " --trk-unit cm --vehicles datasets/vehicles/pucks.yaml " + options +
                     " --out " + out.string());
}

TEST(ReconstructCli, RealPucksBalanceMomentum) {
  const fs::path out = TempDir("pucks");
  const RunResult r = ReconstructPucks("--post-window-s 0.3", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(out / "tracks.csv"));
  // The folder's page is written beside the outputs, and said (--no-report: none).
  ASSERT_TRUE(fs::exists(out / "report.html")) << r.output;
  EXPECT_NE(r.output.find("page: " + (out / "report.html").string()), std::string::npos)
      << r.output;
  EXPECT_NE(ReadFile(out / "report.html").find("blue"), std::string::npos);
  const fs::path bare = TempDir("pucks_no_report");
  const RunResult no_page =
      ReconstructPucks("--post-window-s 0.3 --no-report --no-simulation-fit", bare);
  ASSERT_EQ(no_page.exit_code, 0) << no_page.output;
  EXPECT_FALSE(fs::exists(bare / "report.html"));
  EXPECT_EQ(no_page.output.find("page:"), std::string::npos) << no_page.output;
  // Simulation in the loop ran on the pucks of a vehicles-only file (discs
  // on a floor whose friction it fits): an air table's is nearly none, and
  // the impact is its collision pulse, with sigmas.
  ASSERT_TRUE(fs::exists(out / "simulation_fit.json")) << r.output;
  const auto sim = nlohmann::json::parse(ReadFile(out / "simulation_fit.json"));
  EXPECT_LT(sim["floor_friction"]["value"].get<double>(), 0.01) << sim["floor_friction"];
  EXPECT_LT(sim["rms_residual_m"].get<double>(), 0.003);
  const auto j = nlohmann::json::parse(ReadFile(out / "reconstruction.json"));
  EXPECT_EQ(j["impact"]["method"], "simulation in the loop") << j["impact"]["method"];
  EXPECT_GT(j["impact"]["restitution"]["sigma"].get<double>(), 0.0);
  // The pucks fly apart: their restitution is the rebound's, no warning.
  EXPECT_FALSE(j["impact"]["window_average"]["restitution_of_window"].get<bool>());
  for (const auto& w : j["warnings"]) {
    EXPECT_EQ(w.get<std::string>().find("not the rebound's"), std::string::npos) << w;
  }
  double px_before = 0, py_before = 0, px_after = 0, py_after = 0;
  for (const char* name : {"blue", "red"}) {
    const auto& v = j["vehicles"][name];
    // Each an estimate {value, sigma, interval_95} (docs/formats.md).
    const double before = v["pre_impact"]["speed_mps"]["value"];
    const double after = v["post_impact"]["speed_mps"]["value"];
    const double sb = v["pre_impact"]["speed_mps"]["sigma"];
    const double sa = v["post_impact"]["speed_mps"]["sigma"];
    const double hb = core::RadFromDeg(v["pre_impact"]["heading_deg"]["value"]);
    const double ha = core::RadFromDeg(v["post_impact"]["heading_deg"]["value"]);
    std::printf(
        "%s puck: before %.4f +- %.4f m/s at %.1f deg, after %.4f +- %.4f m/s at %.1f deg\n", name,
        before, sb, core::DegFromRad(hb), after, sa, core::DegFromRad(ha));
    // One answer: the vehicle's states are the simulation's pulse, the
    // kinematic windows' beside them.
    EXPECT_EQ(v["pre_impact"]["model"], "simulation in the loop");
    EXPECT_EQ(v["post_impact"]["model"], "simulation in the loop");
    EXPECT_DOUBLE_EQ(before, j["impact"]["before"][name]["speed_mps"]["value"].get<double>());
    EXPECT_DOUBLE_EQ(after, j["impact"]["after"][name]["speed_mps"]["value"].get<double>());
    // Pucks from a vehicles-only file: no Braitenberg model, and the reason says so.
    const std::string why = v["window_fit"]["model_selection"]["pre_impact"];
    EXPECT_NE(why.find("braitenberg not fitted: the vehicles file is not a whole scenario"),
              std::string::npos)
        << why;
    EXPECT_GT(before, 0.2);
    EXPECT_GT(after, 0.2);
    EXPECT_GT(sb, 0.0);
    EXPECT_LT(sb, 0.05);
    EXPECT_GT(sa, 0.0);
    EXPECT_LT(sa, 0.05);
    px_before += before * std::cos(hb);
    py_before += before * std::sin(hb);
    px_after += after * std::cos(ha);
    py_after += after * std::sin(ha);
  }
  // Equal masses: the sum of the velocities is conserved on an air table.
  const double imbalance =
      std::hypot(px_after - px_before, py_after - py_before) / std::hypot(px_before, py_before);
  const double restitution = j["impact"]["restitution"]["value"];
  std::printf(
      "momentum (per unit mass) before (%.4f, %.4f), after (%.4f, %.4f) m/s: imbalance "
      "%.1f %% of the total; residual %.1f %% of the impulse; restitution %.3f +- %.3f\n",
      px_before, py_before, px_after, py_after, 100 * imbalance,
      100 * double(j["impact"]["window_average"]["momentum_residual_relative"]), restitution,
      double(j["impact"]["restitution"]["sigma"]));
  EXPECT_LT(imbalance, 0.05);
  EXPECT_GT(restitution, 0.3);  // air pucks bounce
  EXPECT_LT(restitution, 1.05);
}

// The frame -> time of the tracks crashlab wrote (tracks.csv: t_s, frame, ...).
std::map<int, double> FrameTimes(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) header.push_back(cell);
  }
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t t_col = column("t_s"), frame_col = column("frame");
  std::map<int, double> times;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    if (f.size() > std::max(t_col, frame_col)) times[std::stoi(f[frame_col])] = std::stod(f[t_col]);
  }
  return times;
}

// Speed of a straight-line fit and its 1-sigma (the velocity covariance
// through the speed's Jacobian).
std::pair<double, double> LineSpeed(const estimation::MotionFit& f) {
  const double vx = f.state[2], vy = f.state[3], v = std::hypot(vx, vy);
  const double var = (vx * vx * f.covariance[2 * 6 + 2] + 2 * vx * vy * f.covariance[2 * 6 + 3] +
                      vy * vy * f.covariance[3 * 6 + 3]) /
                     (v * v);
  return {v, std::sqrt(std::max(0.0, var))};
}

// Each puck's speed before and after the impact against straight-line fits
// to Tracker's hand marks either side of it (the marks of the project
// crashlab took its calibration from, so the two share the calibration and
// differ only in where the puck was found). Within 5 % or twice the fits'
// combined sigma, whichever is larger: 5 % because the marks were clicked by
// eye on a 10 cm puck about 40 px across, a pixel or two off the centre in
// every frame, and a 0.15-0.5 s window at 30 fps turns that into a few
// per cent of its speed; twice the combined sigma because a 1-sigma limit
// would fail a correct fit a third of the time (2: one time in 20 per
// comparison, over four comparisons, where the 5 % does not already
// decide). The pucks glide freely after the impact, so the fit after it
// spans 0.3 s, as above.
TEST(ReconstructCli, RealPucksSpeedsAgreeWithTheHandMarks) {
  const fs::path out = TempDir("pucks_marks");
  const RunResult r = ReconstructPucks("--post-window-s 0.3", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(ReadFile(out / "reconstruction.json"));
  // The kinematic windows' split (the simulation's pulse is its own).
  const double t_impact = j["impact"]["window_average"]["t_s"];
  const std::map<int, double> times = FrameTimes(ReadFile(out / "tracks.csv"));
  video::TrkOptions unit;
  unit.length_unit = "cm";
  const video::TrkProject project = video::LoadTrk((kReal / "PucksCollide.trk").string(), unit);
  for (const char* name : {"blue", "red"}) {
    const video::TrkTrack* marks = project.FindTrack(std::string(name) + " puck");
    ASSERT_NE(marks, nullptr) << name;
    const auto& v = j["vehicles"][name];
    for (const char* window : {"pre_impact", "post_impact"}) {
      const bool before = std::string(window) == "pre_impact";
      // Every hand mark on its side of the impact: the project marks every
      // 4th frame (Tracker's step size), 4 marks a side, over about the
      // reconstruction's windows (0.5 s before, 0.3 s after); the pucks
      // glide on air between, at speeds constant to well under 1 %.
      std::vector<core::TrackPoint> marked;
      for (const video::TrkPoint& m : marks->points) {
        const auto t = times.find(m.frame);
        if (t == times.end()) continue;
        const double dt = t->second - t_impact;
        if (before ? dt >= 0.0 : dt <= 0.0) continue;
        const video::Point2 f = project.FloorFromImage(m.frame, {m.x_px, m.y_px});
        core::TrackPoint p;
        p.t_s = t->second;
        p.x_m = f.x;
        p.y_m = f.y;
        marked.push_back(p);
      }
      ASSERT_GE(marked.size(), 4u) << name << " " << window;
      const auto fit = estimation::FitMotion(marked, std::string("hand marks of ") + name);
      const auto [marks_speed, marks_sigma] = LineSpeed(fit.constant_velocity);
      const double speed = v[window]["speed_mps"]["value"];
      const double sigma = v[window]["speed_mps"]["sigma"];
      const double combined = std::hypot(sigma, marks_sigma);
      const double limit = std::max(0.05 * marks_speed, 2.0 * combined);
      std::printf(
          "%s puck %s: tracks %.4f +- %.4f m/s, hand marks' line %.4f +- %.4f m/s (%zu marks): "
          "%.1f %% apart, %.1f combined sigma, limit %.4f m/s\n",
          name, before ? "before" : "after", speed, sigma, marks_speed, marks_sigma, marked.size(),
          100 * std::abs(speed - marks_speed) / marks_speed,
          std::abs(speed - marks_speed) / combined, limit);
      EXPECT_LT(std::abs(speed - marks_speed), limit) << name << " " << window;
    }
  }
}

// A teacher's vehicles file, names of their own and the pucks' size misread
// by +15 % and -15 %: the kinematic windows measure where the paths bend
// (the centres 0.090 m apart at contact, where the bundled file's 0.100 m
// diameters give 0.100), simulation in the loop takes that distance and
// says so, and its restitution is the same whatever size is stated, within
// twice the combined sigma of the windows' check (at the stated sizes it
// was 0.358 +- 0.058 for +15 % and 0.489 +- 0.027 as written).
TEST(ReconstructCli, RealPucksOfAMisreadSizeMeetWhereTheTracksBend) {
  for (const double diameter : {0.115, 0.085}) {
    const fs::path out = TempDir("pucks_size");
    const fs::path vehicles = out / "my-pucks.yaml";
    WriteFile(vehicles, "vehicles:\n  - {name: striker, mass_kg: 0.05, body: puck, diameter_m: " +
                            std::to_string(diameter) +
                            ", marker: {color: blue}}\n  - {name: target, mass_kg: 0.05, body: "
                            "puck, diameter_m: " +
                            std::to_string(diameter) + ", marker: {color: red}}\n");
    const RunResult r =
        RunCrashlab("reconstruct " + fs::absolute(kReal / "videos/PucksCollide.mp4").string() +
                    " --trk " + fs::absolute(kReal / "PucksCollide.trk").string() +
                    " --trk-unit cm --no-report --vehicles " + vehicles.string() + " --out " +
                    (out / "run").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string met = "met with their centres ";
    const std::size_t at = r.output.find(met);
    ASSERT_NE(at, std::string::npos) << r.output;
    EXPECT_NEAR(std::stod(r.output.substr(at + met.size())), 0.090, 0.001) << r.output;
    EXPECT_NE(r.output.find("simulation in the loop uses discs 0.090 and 0.090 m across"),
              std::string::npos)
        << r.output;
    const auto j = nlohmann::json::parse(ReadFile(out / "run" / "reconstruction.json"));
    const auto& e = j["impact"]["restitution"];
    const auto& w = j["impact"]["window_average"]["restitution"];
    const double combined = std::hypot(e["sigma"].get<double>(), w["sigma"].get<double>());
    std::printf("stated %.3f m: restitution %.4f +- %.4f, the windows' %.4f +- %.4f\n", diameter,
                e["value"].get<double>(), e["sigma"].get<double>(), w["value"].get<double>(),
                w["sigma"].get<double>());
    EXPECT_LT(std::abs(e["value"].get<double>() - w["value"].get<double>()), 2.0 * combined);
    EXPECT_LT(e["sigma"].get<double>(), 0.02);
  }
}

// The worksheet of datasets/real/collision_elastic_inelastic asks "is the
// collision elastic or inelastic?". At 15 fps one puck is whole in two
// frames before the contact, too few for a kinematic window, so the fit of
// the whole tracks by simulation in the loop answers, and the windows say
// why they are missing. The reference is straight-line fits to Tracker's
// hand marks either side of the impact: the file names the pucks after the
// project's tracks, whose marks tell the look-alikes apart (with its masses,
// 1.35 kg on mass A, the marks conserve momentum). The marks lie in another
// frame than the bundle's images (u = 0.91 u' - 0.15 v' + 47, RMS 3.9 px),
// and the calibration with them, so they are first mapped onto the images
// by that affine map (video::FitMarksMap) and then through the calibration,
// as the tracks are: each speed must agree within twice the combined sigma,
// and the kinetic energy lost within twice the answer's sigma. The marks
// lose 56 %; the answer's 95 % interval reaches down to the 5 % tolerance
// on this clip (the fit is poor, 16 points), so its verdict is "cannot
// tell" or "inelastic", never "elastic".
// tracks.csv's image rows (frame, pixel, quality) as the tracker wrote them.
std::vector<video::Detection> ImageRows(const std::string& csv) {
  std::vector<video::Detection> rows;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // t_s,frame,vehicle,x_m,y_m,heading_deg,heading_source,u_px,v_px,quality
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
    if (f.size() != 10 || f[9] != "ok") continue;
    video::Detection d;
    d.frame = std::stoi(f[1]);
    d.u_px = std::stod(f[7]);
    d.v_px = std::stod(f[8]);
    rows.push_back(d);
  }
  return rows;
}

TEST(ReconstructCli, RealElasticOrInelasticAnsweredBySimulation) {
  const fs::path out = TempDir("elastic_inelastic");
  const fs::path trz =
      fs::absolute("datasets/real/collision_elastic_inelastic/collision_elastic_inelastic.trz");
  const RunResult r =
      RunCrashlab("reconstruct " + trz.string() +
                  " --vehicles datasets/vehicles/elastic-pucks.yaml --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("kinetic energy (m v^2 / 2 of the centres) before"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("not fitted: "), std::string::npos) << r.output;
  // Its marks were made on another rendition of the images: said.
  EXPECT_NE(r.output.find("hand marks lie a median 35 px from the tracked centres"),
            std::string::npos)
      << r.output;
  const auto j = nlohmann::json::parse(ReadFile(out / "reconstruction.json"));
  const auto& im = j["impact"];
  ASSERT_EQ(im["method"], "simulation in the loop") << im;
  const std::string why = im["window_average"]["not_fitted"];
  EXPECT_NE(why.find("need at least 4"), std::string::npos) << why;
  const std::string verdict = im["verdict_energy"];
  EXPECT_TRUE(verdict == "elastic" || verdict == "inelastic" || verdict == "cannot tell")
      << verdict;
  for (const char* ke : {"kinetic_energy_before_J", "kinetic_energy_after_J"}) {
    EXPECT_GT(im[ke]["value"].get<double>(), 0.0) << ke;
    ASSERT_TRUE(im[ke]["sigma"].is_number()) << im[ke];
    EXPECT_GT(im[ke]["sigma"].get<double>(), 0.0) << ke;
  }
  const std::string sentence = im["verdict"];
  EXPECT_NE(sentence.find("J before"), std::string::npos) << sentence;

  // The hand marks' straight lines either side of the pulse, the marks
  // mapped onto the images first.
  const double t_impact = im["t_s"];
  const video::TrkProject project = video::OpenTrz(trz.string()).project;
  const std::vector<video::Detection> rows = ImageRows(ReadFile(out / "tracks.csv"));
  const auto map = video::FitMarksMap(video::MarksInVideo(project, 640, 480), rows, 80.0);
  ASSERT_TRUE(map.has_value());
  std::printf("marks mapped onto the images: u = %.3f u' %+.3f v' %+.1f (%d pairs, RMS %.2f px)\n",
              map->ax[0], map->ax[1], map->ax[2], map->pairs, map->rms_px);
  const video::Point2 scale = project.ScaleToVideo(640, 480);
  double ke_before = 0.0, ke_after = 0.0;
  for (const std::string name : {"mass A", "mass B"}) {
    ASSERT_TRUE(im["before"][name].is_object()) << name;
    const video::TrkTrack* marks = project.FindTrack(name);
    ASSERT_NE(marks, nullptr) << name;
    std::vector<core::TrackPoint> side[2];
    for (const video::TrkPoint& m : marks->points) {
      const double t = project.start_time_s + m.frame * project.delta_t_s;
      const video::ImageMark on =
          map->Apply({m.frame, scale.x * m.x_px - video::kTrackerPixelOffsetPx,
                      scale.y * m.y_px - video::kTrackerPixelOffsetPx});
      const video::Point2 f =
          project.FloorFromImage(m.frame, {(on.u_px + video::kTrackerPixelOffsetPx) / scale.x,
                                           (on.v_px + video::kTrackerPixelOffsetPx) / scale.y});
      core::TrackPoint p;
      p.t_s = t;
      p.x_m = f.x;
      p.y_m = f.y;
      side[t < t_impact ? 0 : 1].push_back(p);
    }
    const double mass = j["vehicles"][name]["mass_kg"];
    for (int after = 0; after < 2; ++after) {
      ASSERT_GE(side[after].size(), 4u) << name;
      const auto fit = estimation::FitMotion(side[after], "hand marks of " + marks->name);
      const auto [marks_speed, marks_sigma] = LineSpeed(fit.constant_velocity);
      const auto& e = im[after ? "after" : "before"][name]["speed_mps"];
      const double speed = e["value"], sigma = e["sigma"];
      const double limit = 2.0 * std::hypot(sigma, marks_sigma);
      std::printf(
          "%s %s: simulation in the loop %.4f +- %.4f m/s, hand marks' line %.4f +- %.4f m/s "
          "(%zu marks): %+.1f %%, limit %.4f m/s\n",
          name.c_str(), after ? "after" : "before", speed, sigma, marks_speed, marks_sigma,
          side[after].size(), 100 * (speed / marks_speed - 1), limit);
      EXPECT_LT(std::abs(speed - marks_speed), limit) << name;
      (after ? ke_after : ke_before) += 0.5 * mass * marks_speed * marks_speed;
    }
  }
  const double marks_lost = 1.0 - ke_after / ke_before;
  const auto& lost = im["kinetic_energy_lost_relative"];
  std::printf("kinetic energy: marks %.4f J before, %.4f J after (%.1f %% lost); answer %s\n",
              ke_before, ke_after, 100 * marks_lost, sentence.c_str());
  EXPECT_GT(marks_lost, 0.3);  // what the hand marks say
  EXPECT_LT(std::abs(lost["value"].get<double>() - marks_lost), 2.0 * lost["sigma"].get<double>())
      << lost;
  EXPECT_NE(verdict, "elastic");
}

// Simulation in the loop needs a whole scenario; reconstruct says so before
// tracking, and writes nothing.
// Robots in a vehicles-only file: their drive is not described, so
// simulation in the loop cannot run, and --simulation-fit says so before
// tracking.
TEST(ReconstructCli, SimulationFitOfRobotsInAVehiclesOnlyFileFailsBeforeTracking) {
  const fs::path out = TempDir("pucks_simfit");
  WriteFile(out.parent_path() / "robots.yaml",
            "vehicles:\n  - {name: blue, body: robot, marker: {color: blue}}\n"
            "  - {name: red, body: robot, marker: {color: red}}\n");
  const RunResult r = RunCrashlab(
      "reconstruct " + fs::absolute(kReal / "videos/PucksCollide.mp4").string() + " --trk " +
      fs::absolute(kReal / "PucksCollide.trk").string() + " --trk-unit cm --vehicles " +
      (out.parent_path() / "robots.yaml").string() + " --simulation-fit --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("robots.yaml:2: body: 'blue' is a robot: simulation in the loop needs "
                          "a whole scenario"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "tracks.csv"));
  EXPECT_FALSE(fs::exists(out / "reconstruction.json"));
}

}  // namespace
}  // namespace crashlab::e2e

namespace crashlab::e2e {
namespace {

// A Tracker project's masses are never taken as kg silently (the tethered
// bundle's are 1.35 and 1.0; its file says kg, which Tracker writes by
// default). Without mass_kg in the vehicles file and without
// --trk-mass-unit the default is used and the summary says the project's
// are not; with --trk-mass-unit kg they are used; a unit that contradicts
// the file's is bad input; a vehicles file's mass_kg wins over them.
TEST(ReconstructCli, TrackerProjectMassesNeedAUnit) {
  const fs::path dir = TempDir("tethered_masses");
  WriteFile(dir / "vehicles.yaml",
            "vehicles:\n"
            "  - {name: mass A, length_m: 0.19, width_m: 0.19, height_m: 0.03, marker: {color: "
            "green}}\n"
            "  - {name: mass B, mass_kg: 2.0, length_m: 0.19, width_m: 0.19, height_m: 0.03, "
            "marker: {color: green}}\n");
  const std::string clip =
      fs::absolute("datasets/real/collision_tethered/collision_tethered.trz").string();
  const std::string vehicles = " --vehicles " + (dir / "vehicles.yaml").string();
  const RunResult plain =
      RunCrashlab("reconstruct " + clip + vehicles + " --out " + (dir / "plain").string());
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_NE(plain.output.find("mass: mass A 0.6 kg (the default: the vehicles file gives none; "
                              "the Tracker project's 1.35 is in 'kg' by its file"),
            std::string::npos)
      << plain.output;
  EXPECT_NE(plain.output.find("mass: mass B 2 kg (the vehicles file; it wins"), std::string::npos)
      << plain.output;
  // The simulation fit's start speeds are speeds (>= 0): the puck nearly at
  // rest, fitted as a small signed speed backward along its heading, has its
  // heading turned half round instead.
  const auto sim = nlohmann::json::parse(ReadFile(dir / "plain" / "simulation_fit.json"));
  for (const auto& [name, v] : sim["vehicles"].items()) {
    EXPECT_GE(v["speed_mps"]["value"].get<double>(), 0.0) << name;
    EXPECT_LE(std::abs(v["heading_deg"]["value"].get<double>()), 180.0) << name;
  }
  const RunResult kg = RunCrashlab("reconstruct " + clip + vehicles + " --trk-mass-unit kg --out " +
                                   (dir / "kg").string());
  ASSERT_EQ(kg.exit_code, 0) << kg.output;
  EXPECT_NE(kg.output.find("mass: mass A 1.35 kg (the Tracker project's 1.35, --trk-mass-unit kg)"),
            std::string::npos)
      << kg.output;
  const RunResult grams = RunCrashlab("reconstruct " + clip + vehicles +
                                      " --trk-mass-unit g --out " + (dir / "grams").string());
  EXPECT_EQ(grams.exit_code, 2) << grams.output;
  EXPECT_NE(grams.output.find("the file says 'kg' but 'g' was given (--trk-mass-unit)"),
            std::string::npos)
      << grams.output;
  const auto j = nlohmann::json::parse(ReadFile(dir / "kg" / "reconstruction.json"));
  EXPECT_DOUBLE_EQ(j["vehicles"]["mass A"]["mass_kg"].get<double>(), 1.35);
  EXPECT_DOUBLE_EQ(j["vehicles"]["mass B"]["mass_kg"].get<double>(), 2.0);
  const RunResult bad = RunCrashlab("reconstruct " + clip + vehicles +
                                    " --trk-mass-unit lb --out " + (dir / "bad").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--trk-mass-unit"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace crashlab::e2e

namespace crashlab::e2e {
namespace {

// The worksheets' angular momentum: about the pair's centre of mass by
// default, or about a point of the floor (--about), before and after the
// impact with sigmas. Nothing exerts a torque on two air pucks, so it is
// conserved about any fixed point within what the clip can measure.
TEST(ReconstructCli, AngularMomentumAboutAPoint) {
  const fs::path out = TempDir("pucks_about");
  for (const std::string about : {"", "--about 0.1,-0.2"}) {
    const RunResult r = ReconstructPucks("--no-simulation-fit --no-report " + about, out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("angular momentum about ("), std::string::npos) << r.output;
    const auto j = nlohmann::json::parse(ReadFile(out / "reconstruction.json"));
    const auto& l = j["impact"]["angular_momentum"];
    const double before = l["before"]["value"], after = l["after"]["value"];
    const double sigma = l["change"]["sigma"];
    std::printf("about %s: L before %.3e, after %.3e kg m^2/s, change %.1e +- %.1e\n",
                l["about"].get<std::string>().c_str(), before, after, after - before, sigma);
    EXPECT_GT(sigma, 0.0);
    EXPECT_LT(std::abs(after - before), 3.0 * sigma) << l;
    if (!about.empty()) {
      EXPECT_EQ(l["about_m"][0].get<double>(), 0.1);
      EXPECT_EQ(l["about"], "--about");
    }
  }
  // A point off the floor (metres mistyped as centimetres) or not a point.
  for (const std::string bad : {"--about 30,-20", "--about 0.1", "--about 0.1,nan"}) {
    const fs::path none = TempDir("pucks_about_bad");
    const RunResult r = ReconstructPucks("--no-simulation-fit --no-report " + bad, none);
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << r.output;
    EXPECT_NE(r.output.find("--about"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(none / "reconstruction.json")) << bad;
  }
}

}  // namespace
}  // namespace crashlab::e2e
