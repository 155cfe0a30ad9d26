// Collision reconstruction from tracks: a synthetic impact with a closed-form
// answer, the CSV reader, and bad input.
#include "estimation/reconstruction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/random.h"

namespace crashlab::estimation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

core::VehicleSpec Vehicle(const std::string& name, double mass_kg) {
  core::VehicleSpec v;
  v.name = name;
  v.mass_kg = mass_kg;  // 0.18 m x 0.12 m by default
  return v;
}

// Two vehicles on the x axis, both drifting north at 0.02 m/s, collide at
// t_i = 1.003 s with their centres 0.15 m apart; frictionless, restitution
// e = 0.5 along the line of centres (x). 1D closed form with m_a = 0.6 kg,
// m_b = 0.9 kg, v_a = 0.3, v_b = -0.1 m/s:
//   v_a' = (m_a v_a + m_b v_b - m_b e (v_a - v_b)) / (m_a + m_b) = -0.06 m/s
//   v_b' = (m_a v_a + m_b v_b + m_a e (v_a - v_b)) / (m_a + m_b) = +0.14 m/s
// so delta-v 0.36 and 0.24 m/s, impulse 0.216 N s, energy lost 0.0216 J.
// Sampled at 100 Hz for 2 s with 1 mm noise per axis.
std::string SyntheticCsv(std::uint64_t seed) {
  const double ti = 1.003, vy = 0.02;
  const double va = 0.3, vb = -0.1, vap = -0.06, vbp = 0.14;
  core::Rng rng(seed, core::RandomStream::kMonteCarlo, 0);
  std::ostringstream csv;
  csv << "t_s,frame,vehicle,x_m,y_m,heading_deg,u_px,v_px,quality\n";  // tracker layout
  char row[256];
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.01 * k, tau = t - ti;
    const double xa = -0.075 + (tau < 0 ? va : vap) * tau;
    const double xb = 0.075 + (tau < 0 ? vb : vbp) * tau;
    const double y = vy * t;
    std::snprintf(row, sizeof row, "%.4f,%d,red,%.7f,%.7f,,,,0.9\n", t, k,
                  xa + 0.001 * rng.Normal(), y + 0.001 * rng.Normal());
    csv << row;
    std::snprintf(row, sizeof row, "%.4f,%d,blue,%.7f,%.7f,,,,0.9\n", t, k,
                  xb + 0.001 * rng.Normal(), y + 0.001 * rng.Normal());
    csv << row;
  }
  return csv.str();
}

TEST(Reconstruction, DefaultOptionsAreValid) { EXPECT_NO_THROW(ReconstructionOptions{}.Check()); }

void ExpectBadField(const ReconstructionOptions& o, const std::string& field) {
  try {
    o.Check();
    ADD_FAILURE() << "no InputError for " << field;
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(Reconstruction, BadOptionsNameTheirField) {
  ReconstructionOptions o;
  o.pre_window_s = INFINITY;
  ExpectBadField(o, "pre_window_s");
  o = {};
  o.exclude_s = NAN;
  ExpectBadField(o, "exclude_s");
  o = {};
  o.search_after_s = 0.0;
  ExpectBadField(o, "search_after_s");
  o = {};
  o.fit.noise_sigma_m = 1e-200;  // the options of every window's fit, under "fit."
  ExpectBadField(o, "fit.noise_sigma_m");
  o = {};
  o.min_points = 2;
  ExpectBadField(o, "min_points");
}

TEST(Reconstruction, SyntheticImpactMatchesClosedForm) {
  const TracksFile tracks = core::ParseTracksCsv(SyntheticCsv(42), "synthetic.csv");
  const Reconstruction r =
      Reconstruct(tracks, {Vehicle("red", 0.6), Vehicle("blue", 0.9)}, "vehicles.yaml");
  ASSERT_TRUE(r.impact);
  const ImpactEstimate& im = *r.impact;
  std::printf(
      "synthetic impact: t %.4f s, dv red %.4f +- %.4f, blue %.4f +- %.4f m/s, "
      "restitution %.4f +- %.4f, energy lost %.5f +- %.5f J, impulse %.4f N s, momentum "
      "residual %.2e N s, pdof %.1f / %.1f deg\n",
      im.t_s, im.delta_v_mps[0].value, *im.delta_v_mps[0].sigma, im.delta_v_mps[1].value,
      *im.delta_v_mps[1].sigma, im.restitution.value, *im.restitution.sigma, im.energy_lost_j.value,
      *im.energy_lost_j.sigma, im.impulse_ns.value, im.momentum_residual_ns, im.pdof_rad[0] / kDeg,
      im.pdof_rad[1] / kDeg);
  EXPECT_NEAR(im.t_s, 1.003, 0.005);  // between the samples at 1.00 and 1.01
  ASSERT_TRUE(im.delta_v_mps[0].sigma && im.restitution.sigma && im.energy_lost_j.sigma);
  // Within 4 sigma of the closed form, and the sigmas themselves small.
  EXPECT_NEAR(im.delta_v_mps[0].value, 0.36, 4.0 * *im.delta_v_mps[0].sigma);
  EXPECT_NEAR(im.delta_v_mps[1].value, 0.24, 4.0 * *im.delta_v_mps[1].sigma);
  EXPECT_NEAR(im.restitution.value, 0.5, 4.0 * *im.restitution.sigma);
  EXPECT_NEAR(im.energy_lost_j.value, 0.0216, 4.0 * *im.energy_lost_j.sigma);
  EXPECT_NEAR(im.impulse_ns.value, 0.216, 4.0 * *im.impulse_ns.sigma);
  EXPECT_LT(*im.delta_v_mps[0].sigma, 0.02);
  EXPECT_LT(*im.restitution.sigma, 0.05);
  EXPECT_LT(im.momentum_residual_relative, 0.1);
  // Line of centres along +x, contact point midway.
  EXPECT_NEAR(im.normal[0], 1.0, 1e-3);
  EXPECT_NEAR(im.point_m[0], 0.0, 0.005);
  // Head-on for both: the force comes from the front (no heading column: the
  // direction of travel, 3.8 deg and 168.7 deg, stands in for the heading).
  EXPECT_NEAR(im.pdof_rad[0] / kDeg, -std::atan2(0.02, 0.3) / kDeg, 3.0);
  EXPECT_NEAR(im.pdof_rad[1] / kDeg, 180.0 - std::atan2(0.02, -0.1) / kDeg, 3.0);
  // Pre-impact speeds and the initial state.
  ASSERT_EQ(r.vehicles.size(), 2u);
  EXPECT_NEAR(r.vehicles[0].pre_impact.speed_mps.value, std::hypot(0.3, 0.02), 0.005);
  EXPECT_NEAR(r.vehicles[1].post_impact.speed_mps.value, std::hypot(0.14, 0.02), 0.02);
  EXPECT_NEAR(r.vehicles[0].initial.x_m.value, -0.075 - 0.3 * 1.003, 0.003);
  EXPECT_EQ(r.vehicles[0].pre_fit.selected, MotionModel::kConstantVelocity)
      << r.vehicles[0].pre_fit.selection_reason;

  const std::string json = ReconstructionJson(r);
  for (const char* key :
       {"\"vehicles\"", "\"red\"", "\"model\"", "\"initial\"", "\"pre_impact\"", "\"post_impact\"",
        "\"sigma\"", "\"impact\"", "\"point_m\"", "\"delta_v_mps\"", "\"pdof_deg\"",
        "\"restitution\"", "\"energy_lost_J\"", "\"momentum_residual\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  EXPECT_EQ(json, ReconstructionJson(
                      Reconstruct(core::ParseTracksCsv(SyntheticCsv(42), "synthetic.csv"),
                                  {Vehicle("red", 0.6), Vehicle("blue", 0.9)}, "vehicles.yaml")));
}

// motion.csv: a row per tracked point; inside a fit window the fitted state
// at that time (the pre-impact fit's speed at the impact itself is the JSON's
// pre_impact speed), between windows central differences whose sigma is the
// noise's sqrt(2) / dt; the tracked position beside every row.
TEST(Reconstruction, MotionCsvHasEveryPointWithSigmas) {
  const TracksFile tracks = core::ParseTracksCsv(SyntheticCsv(42), "synthetic.csv");
  const Reconstruction r =
      Reconstruct(tracks, {Vehicle("red", 0.6), Vehicle("blue", 0.9)}, "vehicles.yaml");
  const std::string csv = MotionCsv(r, tracks);
  const TracksFile back = core::ParseTracksCsv(csv, "motion.csv");  // a tracks file too
  ASSERT_EQ(back.vehicles.size(), 2u);
  for (std::size_t v = 0; v < 2; ++v) {
    EXPECT_EQ(back.vehicles[v].points.size(), tracks.vehicles[v].points.size());
  }
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t_s,vehicle,x_m,y_m,vx_mps,vy_mps,speed_mps,sigma_x_m", 0), 0u);
  int before = 0, between = 0, last_before_row = 0;
  double last_before_speed = 0.0, last_before_sigma = 0.0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    ASSERT_EQ(f.size(), 16u) << line;
    if (f[1] != "red") continue;
    if (f[12] == "before impact") {
      ++before;
      last_before_row = before;
      last_before_speed = std::stod(f[6]);
      last_before_sigma = std::stod(f[11]);
    }
    if (f[12] == "between windows") {
      ++between;
      EXPECT_GT(std::stod(f[11]), 0.0) << line;
    }
  }
  EXPECT_GT(before, 3);
  EXPECT_GT(between, 0);
  EXPECT_GT(last_before_row, 0);
  // The window's last point is just before the impact: the same fit, a
  // sample apart (10 ms), so within its sigma plus 10 ms of deceleration.
  EXPECT_NEAR(last_before_speed, r.vehicles[0].pre_impact.speed_mps.value, 0.005);
  EXPECT_GT(last_before_sigma, 0.0);
}

TEST(Reconstruction, CsvColumnsAreReadByName) {
  const TracksFile f = core::ParseTracksCsv(
      "vehicle,y_m,x_m,t_s,sigma_m\nred,2.0,1.0,0.0,0.01\nred,,,0.1,\nred,2.5,1.5,0.2,\n", "t.csv");
  ASSERT_EQ(f.vehicles.size(), 1u);
  ASSERT_EQ(f.vehicles[0].points.size(), 2u);
  EXPECT_EQ(f.skipped_rows, 1);
  EXPECT_DOUBLE_EQ(f.vehicles[0].points[1].x_m, 1.5);
  EXPECT_DOUBLE_EQ(f.vehicles[0].points[1].y_m, 2.5);
  EXPECT_DOUBLE_EQ(f.vehicles[0].points[0].sigma_m, 0.01);
  EXPECT_EQ(f.vehicles[0].points[1].line, 4);
  EXPECT_TRUE(std::isnan(f.vehicles[0].heading_rad[0]));
}

void ExpectCsvError(const std::string& csv, int line, const std::string& field,
                    const std::string& part) {
  try {
    const TracksFile f = core::ParseTracksCsv(csv, "tracks.csv");
    Reconstruct(f, {Vehicle("red", 0.6), Vehicle("blue", 0.9)}, "vehicles.yaml");
    ADD_FAILURE() << "no InputError: " << part;
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "tracks.csv") << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Reconstruction, BadInputNamesFileLineAndColumn) {
  const std::string good = SyntheticCsv(1);
  auto with_line = [&](int line_no, const std::string& replacement) {
    std::istringstream in(good);
    std::string line, out;
    for (int n = 1; std::getline(in, line); ++n) out += (n == line_no ? replacement : line) + "\n";
    return out;
  };
  ExpectCsvError("t_s,vehicle,x_m\n0,red,1\n", 1, "y_m", "missing column");
  ExpectCsvError(with_line(5, "0.0200,2,red,nan,0.0,,,,0.9"), 5, "x_m", "finite");
  ExpectCsvError(with_line(5, "0.0200,2,red,abc,0.0,,,,0.9"), 5, "x_m", "expected a number");
  ExpectCsvError(with_line(7, "0.0100,3,red,-0.37,0.0,,,,0.9"), 7, "t_s", "time must increase");
  ExpectCsvError(with_line(3, "0.0000,0,green,0.07,0.0,,,,0.9"), 3, "vehicle",
                 "no vehicle named 'green'");
  ExpectCsvError(with_line(4, "0.0100,1,red,0.1"), 4, "", "expected 9 fields");
  // A sigma_m of 1e-200 m once overflowed the fits' whitened residuals and
  // crashed the covariance; 0 means not given.
  ExpectCsvError("t_s,vehicle,x_m,y_m,sigma_m\n0,red,0,0,0.001\n0.1,red,0,0,1e-200\n", 3, "sigma_m",
                 "0 (not given) or a sigma from 1e-07 to 1 m");
  ExpectCsvError("t_s,vehicle,x_m,y_m,sigma_m\n0,red,0,0,2\n", 2, "sigma_m", "got 2");
  // Too few points: only the first 5 rows.
  std::istringstream in(good);
  std::string line, shortcsv;
  for (int n = 0; n < 6 && std::getline(in, line); ++n) shortcsv += line + "\n";
  ExpectCsvError(shortcsv, 6, "vehicle", "too few points");  // red's last row
}

// Tracks that never meet (and a single vehicle) are homework, not an error:
// motion fits only, no impact. A cart accelerating at 0.2 m/s^2 beside one at
// constant speed: the acceleration and the speed come back within their
// sigmas, and the JSON has no impact block.
TEST(Reconstruction, VehiclesThatNeverMeetGetMotionFitsOnly) {
  std::ostringstream csv;
  csv << "t_s,vehicle,x_m,y_m\n";
  core::Rng rng(7, core::RandomStream::kMonteCarlo, 1);
  for (int k = 0; k < 50; ++k) {
    const double t = 0.04 * k;
    csv << t << ",red," << 0.1 * t + 0.1 * t * t + 0.001 * rng.Normal() << ","
        << 0.001 * rng.Normal() << "\n";
    csv << t << ",blue," << 0.3 * t + 0.001 * rng.Normal() << "," << 1 + 0.001 * rng.Normal()
        << "\n";
  }
  const Reconstruction r =
      Reconstruct(core::ParseTracksCsv(csv.str(), "apart.csv"),
                  {Vehicle("red", 0.6), Vehicle("blue", 0.9)}, "vehicles.yaml");
  ASSERT_FALSE(r.impact);
  EXPECT_NE(r.no_impact_reason.find("never come within contact distance"), std::string::npos)
      << r.no_impact_reason;
  ASSERT_EQ(r.vehicles.size(), 2u);
  const MotionFitResult& red = r.vehicles[0].initial_fit;
  EXPECT_EQ(red.selected, MotionModel::kConstantAcceleration) << red.selection_reason;
  const MotionFit& ca = red.constant_acceleration;
  ASSERT_TRUE(ca.covariance_ok);
  EXPECT_NEAR(ca.state[4], 0.2, 3 * std::sqrt(ca.covariance[28])) << "ax";
  EXPECT_EQ(r.vehicles[1].initial_fit.selected, MotionModel::kConstantVelocity);
  const MotionState& blue = r.vehicles[1].initial;
  EXPECT_NEAR(blue.speed_mps.value, 0.3, 3 * *blue.speed_mps.sigma);
  const std::string json = ReconstructionJson(r);
  EXPECT_NE(json.find("\"impact\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"acceleration_mps2\""), std::string::npos);

  // One vehicle alone: the same, with the reason.
  std::ostringstream one;
  one << "t_s,vehicle,x_m,y_m\n";
  for (int k = 0; k < 20; ++k) one << 0.05 * k << ",red," << 0.02 * k << ",0\n";
  const Reconstruction single = Reconstruct(core::ParseTracksCsv(one.str(), "one.csv"),
                                            {Vehicle("red", 0.6)}, "vehicles.yaml");
  EXPECT_FALSE(single.impact);
  EXPECT_NE(single.no_impact_reason.find("1 vehicle"), std::string::npos);
}

}  // namespace
}  // namespace crashlab::estimation
