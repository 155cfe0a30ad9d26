// Identifying the robot's program from its track: each named controller
// simulated under a lamp and tracked at 30 fps, then every hypothesis fitted
// and ranked; ties in the dark; the statistics' own pieces.
#include "estimation/identify.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/random.h"
#include "sim/simulation.h"

namespace crashlab::estimation {
namespace {

// The robot's track as a camera gives it: every frame at `fps`, Gaussian
// noise of `noise_m` per axis.
core::VehicleTrack Observe(const core::Scenario& sc, double fps, double noise_m,
                           std::uint64_t seed) {
  core::Scenario fine = sc;
  fine.output_rate_hz = fine.physics_rate_hz;
  const sim::SimResult r = sim::Simulate(fine);
  const long every = std::lround(fine.physics_rate_hz / fps);
  core::Rng rng(seed, core::RandomStream::kMonteCarlo);
  core::VehicleTrack track;
  track.name = sc.vehicles.front().name;
  const std::size_t n = sc.vehicles.size();
  for (std::size_t row = 0; row < r.trajectory.size(); row += n * every) {
    const auto& s = r.trajectory[row];
    core::TrackPoint p;
    p.t_s = s.t_s;
    p.x_m = s.x_m + noise_m * rng.Normal();
    p.y_m = s.y_m + noise_m * rng.Normal();
    track.points.push_back(p);
    track.heading_rad.push_back(NAN);
    track.heading_is_axis.push_back(false);
  }
  return track;
}

core::Scenario LampRobot(core::ControllerKind kind) {
  core::Scenario sc = core::LoadScenario("datasets/scenarios/lamp-robot-teacher.yaml");
  sc.vehicles.front().controller.kind = kind;
  return sc;
}

void Print(const Identification& id) {
  std::printf("  noise %.3f mm, correlation factor %.2f\n", 1e3 * id.noise_sigma_m,
              id.correlation_factor);
  for (const HypothesisFit& f : id.ranking) {
    std::printf(
        "  %-10s weight %.3f  bic %10.1f  chi2 %10.1f  rms %.3f mm  worst %.2f mm at %.2f s:",
        f.hypothesis.label.c_str(), f.weight, f.bic, f.chi2, 1e3 * f.rms_residual_m,
        1e3 * f.worst_residual_m, f.worst_t_s);
    for (const auto& [name, e] : f.values) std::printf(" %s %.4g", name.c_str(), e.value);
    std::printf("\n");
  }
  for (const std::string& w : id.warnings) std::printf("  warning: %s\n", w.c_str());
  if (id.against_custom) std::printf("  %s\n", id.against_custom->verdict.c_str());
}

// Each named controller, simulated under the lamp and tracked at 30 fps with
// 0.3 mm noise: ranked first, and never a wrong one with weight above 0.9.
// (Measured: weight 1.000 each. Custom, which nests them all, fits aggression's
// and explorer's tracks a little better, by the smooth model's own error of
// 0.1-0.2 mm, but commands the same along the path within 0.3 and 1.3 PWM
// counts: it is ranked with the true story's chi-square.)
TEST(Identify, EachNamedControllerIsRankedFirst) {
  using core::ControllerKind;
  for (ControllerKind kind : {ControllerKind::kLove, ControllerKind::kFear,
                              ControllerKind::kAggression, ControllerKind::kExplorer}) {
    const core::Scenario sc = LampRobot(kind);
    const core::VehicleTrack track = Observe(sc, 30.0, 0.0003, 5);
    const Identification id = IdentifyController(sc, track, "lamp-robot", StandardHypotheses());
    std::printf("%s:\n", core::ControllerName(kind));
    Print(id);
    EXPECT_EQ(id.best().hypothesis.label, core::ControllerName(kind));
    EXPECT_GT(id.best().weight, 0.9);
    // The test against the general map: p 0.0006-0.6 for the true
    // controller (the smooth model's own error shows at 0.3 mm over 10 s);
    // where it rejects, custom's gains are the true map's and it says so.
    ASSERT_TRUE(id.against_custom.has_value());
    const LikelihoodRatioTest& t = *id.against_custom;
    EXPECT_TRUE(t.p_value > 0.01 || t.verdict.find("not another program") != std::string::npos)
        << t.verdict;
  }
}

// Driving straight in the dark (the lamp 70 m away), love and explorer both
// run at full PWM, as does none at 255: the track cannot tell them apart, and
// identify says so, naming them, and points at crashlab experiment.
TEST(Identify, StraightInTheDarkIsATie) {
  core::Scenario sc = LampRobot(core::ControllerKind::kLove);
  sc.lights.front().x_m = 50.0;
  sc.lights.front().y_m = 50.0;
  const Identification id =
      IdentifyController(sc, Observe(sc, 30.0, 0.0003, 6), "dark", StandardHypotheses());
  Print(id);
  auto tied = [&](const char* label) {
    return std::find(id.ties.begin(), id.ties.end(), label) != id.ties.end();
  };
  EXPECT_TRUE(tied("love"));
  EXPECT_TRUE(tied("explorer"));
  EXPECT_TRUE(tied("none"));
  EXPECT_FALSE(tied("fear"));  // in the dark fear's motors are off: it would not move
  bool said = false;
  for (const std::string& w : id.warnings) {
    said = said || (w.find("tie: ") == 0 && w.find("crashlab experiment") != std::string::npos);
  }
  EXPECT_TRUE(said);
  // No weight above the others' by more than the BIC's parameter counts allow.
  EXPECT_LT(id.best().weight, 0.9);
}

// A student's hypothesis is tested against the general map, and where it
// fails most is said.
TEST(Identify, AStudentsWrongHypothesisIsRejectedWithWhereItFails) {
  const core::Scenario sc = LampRobot(core::ControllerKind::kAggression);
  std::vector<ControllerHypothesis> h = StandardHypotheses();
  core::ControllerSpec guess;
  guess.kind = core::ControllerKind::kNone;
  guess.pwm = 120;
  h.push_back({"my guess", guess, false, true});
  const Identification id = IdentifyController(sc, Observe(sc, 30.0, 0.0003, 7), "s", h);
  Print(id);
  ASSERT_TRUE(id.student_against_custom.has_value());
  EXPECT_LT(id.student_against_custom->p_value, 1e-6);
  for (const HypothesisFit& f : id.ranking) {
    if (!f.hypothesis.student) continue;
    EXPECT_LT(f.weight, 1e-6);
    EXPECT_GT(f.worst_residual_m, 0.01);
    EXPECT_GT(f.worst_t_s, 0.0);
  }
}

TEST(Identify, BadInputIsAnInputErrorNamingTheField) {
  const core::Scenario sc = LampRobot(core::ControllerKind::kLove);
  const core::VehicleTrack track = Observe(sc, 30.0, 0.0003, 8);
  auto field_of = [&](const core::Scenario& world, const core::VehicleTrack& t) {
    try {
      IdentifyController(world, t, "tracks.csv", StandardHypotheses());
    } catch (const core::InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  core::Scenario dark = sc;
  dark.lights.clear();
  EXPECT_EQ(field_of(dark, track), "lights");
  core::VehicleTrack stranger = track;
  stranger.name = "green";
  EXPECT_EQ(field_of(sc, stranger), "vehicle");
  core::VehicleTrack short_track = track;
  short_track.points.resize(5);
  EXPECT_EQ(field_of(sc, short_track), "vehicle");
  IdentifyOptions o;
  o.noise_sigma_m = NAN;
  EXPECT_THROW(IdentifyController(sc, track, "t", StandardHypotheses(), o), core::InputError);
}

}  // namespace
}  // namespace crashlab::estimation
