// Momentum problems against published textbook answers and closed forms.
#include "estimation/momentum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/error.h"

namespace crashlab::estimation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

MomentumSolution Solve(const std::string& yaml) {
  return SolveMomentum(ParseMomentumProblem(yaml, "problem.yaml"));
}

// Rounds to 3 significant figures, the precision textbooks print.
double Sig3(double v) {
  if (v == 0.0) return 0.0;
  const double scale = std::pow(10.0, 2 - std::floor(std::log10(std::abs(v))));
  return std::round(v * scale) / scale;
}

constexpr const char* kCarsStick = R"(
bodies:
  - name: car1
    mass_kg: 1200
    before: {speed_mps: 8.0, heading_deg: -90}
    after: {joined: car2}
  - name: car2
    mass_kg: 850
    before: {speed_mps: 17.0, heading_deg: 180}
    after: {speed_mps: unknown, heading_deg: unknown}
)";

TEST(Momentum, DefaultOptionsAreValid) { EXPECT_NO_THROW(MomentumOptions{}.Check()); }

TEST(Momentum, BadOptionsNameTheirField) {
  MomentumOptions o;
  o.gravity_mps2 = NAN;
  try {
    SolveMomentum(ParseMomentumProblem(kCarsStick, "problem.yaml"), o);
    ADD_FAILURE() << "no InputError for gravity_mps2 NaN";
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "gravity_mps2") << e.what();
  }
  o = {};
  o.exact_tolerance = INFINITY;
  EXPECT_THROW(o.Check(), core::InputError);
  o = {};
  o.starts = 0;
  EXPECT_THROW(o.Check(), core::InputError);
}

// Serway & Jewett-style perfectly inelastic 2D problem: a 1200 kg car at
// 8.00 m/s south and an 850 kg car at 17.0 m/s west stick together. Published
// answer: 8.46 m/s at 33.6 degrees south of west.
TEST(Momentum, TextbookCarsStickTogether) {
  const MomentumSolution s = Solve(kCarsStick);
  EXPECT_EQ(s.determination, "exactly determined");
  EXPECT_EQ(s.unknowns, 2);
  ASSERT_EQ(s.bodies.size(), 2u);
  const MomentumVelocity& after = s.bodies[1].after;
  const double south_of_west_deg = 180.0 + after.heading_rad / kDeg;  // heading -146.4
  std::printf("cars stick: %.4f m/s at %.4f deg (%.2f deg south of west), energy lost %.1f J\n",
              after.speed_mps, after.heading_rad / kDeg, south_of_west_deg, s.energy_lost_j);
  EXPECT_EQ(Sig3(after.speed_mps), 8.46);
  EXPECT_EQ(Sig3(south_of_west_deg), 33.6);
  EXPECT_NEAR(after.heading_rad / kDeg, -146.4, 0.05);
  // The joined body reports the same velocity.
  EXPECT_DOUBLE_EQ(s.bodies[0].after.speed_mps, after.speed_mps);
  EXPECT_DOUBLE_EQ(s.bodies[0].after.heading_rad, after.heading_rad);
  // KE before 0.5*1200*64 + 0.5*850*289 = 161225 J; after 0.5*2050*8.4626^2.
  EXPECT_NEAR(s.energy_lost_j, 87819.5, 0.5);
  EXPECT_LT(s.momentum_residual_relative, 1e-9);
  EXPECT_TRUE(s.alternatives.empty());
  EXPECT_FALSE(s.bodies[0].after.speed_sigma_mps.has_value());
}

// Equal masses, one at rest, elastic: the outgoing velocities are
// perpendicular (the "90 degree rule"), v1' = v cos 30, v2' = v sin 30 at -60.
TEST(Momentum, ElasticEqualMassesGoOffAtRightAngles) {
  const MomentumSolution s = Solve(R"(
elastic: true
bodies:
  - name: cue
    mass_kg: 0.17
    before: {speed_mps: 4.0, heading_deg: 0}
    after: {speed_mps: unknown, heading_deg: 30}
  - name: target
    mass_kg: 0.17
    before: {speed_mps: 0}
    after: {speed_mps: unknown, heading_deg: unknown}
)");
  EXPECT_EQ(s.determination, "exactly determined");
  std::printf("elastic equal masses: %.5f m/s at 30 deg, %.5f m/s at %.4f deg\n",
              s.bodies[0].after.speed_mps, s.bodies[1].after.speed_mps,
              s.bodies[1].after.heading_rad / kDeg);
  EXPECT_NEAR(s.bodies[0].after.speed_mps, 4.0 * std::cos(30 * kDeg), 1e-6);
  EXPECT_NEAR(s.bodies[1].after.speed_mps, 2.0, 1e-6);
  EXPECT_NEAR(s.bodies[1].after.heading_rad / kDeg, -60.0, 1e-5);
  EXPECT_NEAR(s.energy_lost_j, 0.0, 1e-9);
  // The head-on root (cue stops, target takes 4 m/s) solves the equations too;
  // it is reported as an alternative, not preferred (cue speed 0 along 30 deg).
  ASSERT_EQ(s.alternatives.size(), 1u);
  EXPECT_NEAR(s.alternatives[0][0].after.speed_mps, 0.0, 1e-6);
  EXPECT_NEAR(s.alternatives[0][1].after.speed_mps, 4.0, 1e-6);
}

// Elastic, unequal masses, one at rest, m1 deflected by theta: closed form
// v1' = v (m1 cos(theta) + sqrt(m2^2 - m1^2 sin^2(theta))) / (m1 + m2).
// m1 = 2 kg, m2 = 3 kg, v = 5 m/s, theta = 30 deg: v1' = 4.5605 m/s;
// momentum then gives v2' = 1.6737 m/s at -65.264 deg. The minus root
// (v1' = -1.0964: m1 bounces back at 210 deg) is the alternative.
TEST(Momentum, ElasticUnequalMassesMatchClosedForm) {
  const MomentumSolution s = Solve(R"(
elastic: true
bodies:
  - name: light
    mass_kg: 2
    before: {speed_mps: 5, heading_deg: 0}
    after: {speed_mps: unknown, heading_deg: 30}
  - name: heavy
    mass_kg: 3
    before: {speed_mps: 0, heading_deg: 0}
    after: {speed_mps: unknown, heading_deg: unknown}
)");
  const double m1 = 2, m2 = 3, v = 5, th = 30 * kDeg;
  const double v1 =
      v * (m1 * std::cos(th) + std::sqrt(m2 * m2 - m1 * m1 * std::sin(th) * std::sin(th))) /
      (m1 + m2);
  const double px = m1 * v - m1 * v1 * std::cos(th), py = -m1 * v1 * std::sin(th);
  std::printf("elastic 2+3 kg: v1' %.5f (closed form %.5f), v2' %.5f at %.4f deg\n",
              s.bodies[0].after.speed_mps, v1, s.bodies[1].after.speed_mps,
              s.bodies[1].after.heading_rad / kDeg);
  EXPECT_NEAR(s.bodies[0].after.speed_mps, v1, 1e-6);
  EXPECT_NEAR(s.bodies[1].after.speed_mps, std::hypot(px, py) / m2, 1e-6);
  EXPECT_NEAR(s.bodies[1].after.heading_rad, std::atan2(py, px), 1e-6);
  EXPECT_NEAR(Sig3(s.bodies[1].after.heading_rad / kDeg), -65.3, 1e-9);
  ASSERT_EQ(s.alternatives.size(), 1u);
  EXPECT_NEAR(s.alternatives[0][0].after.speed_mps, -1.09638, 1e-4);
  ASSERT_TRUE(s.energy_residual_j.has_value());
  EXPECT_NEAR(*s.energy_residual_j, 0.0, 1e-8);
}

// Accident reconstruction: a 1500 kg car going east and a 2500 kg truck going
// north lock together and skid 6.0 m to rest at 50 deg (north of east) on a
// road with friction 0.6. By hand: v = sqrt(2 * 0.6 * 9.81 * 6.0) = 8.4043 m/s;
// p = 4000 * 8.4043 = 33617 kg m/s; car = p cos 50 / 1500 = 14.406 m/s,
// truck = p sin 50 / 2500 = 10.301 m/s.
TEST(Momentum, SlideToRestGivesSpeedsBeforeImpact) {
  const MomentumSolution s = Solve(R"(
bodies:
  - name: car
    mass_kg: 1500
    before: {speed_mps: unknown, heading_deg: 0}
    after: {joined: truck}
  - name: truck
    mass_kg: 2500
    before: {speed_mps: unknown, heading_deg: 90}
    after: {slide: {distance_m: 6.0, friction: 0.6}, heading_deg: 50}
)");
  std::printf("slide: car %.4f m/s, truck %.4f m/s, after %.4f m/s\n", s.bodies[0].before.speed_mps,
              s.bodies[1].before.speed_mps, s.bodies[1].after.speed_mps);
  EXPECT_NEAR(s.bodies[1].after.speed_mps, 8.4043, 1e-4);
  EXPECT_NEAR(s.bodies[0].before.speed_mps, 14.406, 1e-3);
  EXPECT_NEAR(s.bodies[1].before.speed_mps, 10.301, 1e-3);
  EXPECT_TRUE(s.bodies[0].before.speed_solved);
  EXPECT_FALSE(s.bodies[0].before.heading_solved);
}

// v = sqrt(2 mu g d) gives dv/dd = v / (2 d): a 0.3 m sigma on the 6.0 m slide
// is sigma(v) = 8.4043 * 0.3 / 12 = 0.2101 m/s just after the impact.
TEST(Momentum, SlideSigmaPropagates) {
  const MomentumSolution s = Solve(R"(
bodies:
  - name: car
    mass_kg: 1500
    before: {speed_mps: unknown, heading_deg: 0}
    after: {joined: truck}
  - name: truck
    mass_kg: 2500
    before: {speed_mps: unknown, heading_deg: 90}
    after: {slide: {distance_m: 6.0, distance_sigma_m: 0.3, friction: 0.6}, heading_deg: 50}
)");
  ASSERT_TRUE(s.bodies[1].after.speed_sigma_mps.has_value());
  EXPECT_NEAR(*s.bodies[1].after.speed_sigma_mps, 8.4043 * 0.3 / 12.0, 1e-4);
  // The speeds before scale with the slide speed: same relative sigma.
  EXPECT_NEAR(*s.bodies[0].before.speed_sigma_mps / s.bodies[0].before.speed_mps, 0.3 / 12.0, 1e-5);
}

// With only car2's speed uncertain (0.5 m/s) and its heading exact, the joined
// velocity is v = (m2 v2 (-1, 0) + m1 v1 (0, -1)) / M, so
// sigma(|v|) = |vx / |v|| * m2 / M * 0.5 = 0.17268 m/s.
TEST(Momentum, SigmaPropagatesThroughTheEquations) {
  std::string yaml = kCarsStick;
  yaml.replace(yaml.find("speed_mps: 17.0"), 15, "speed_mps: 17.0, speed_sigma_mps: 0.5");
  const MomentumSolution s = Solve(yaml);
  const auto& after = s.bodies[1].after;
  ASSERT_TRUE(after.speed_sigma_mps.has_value());
  ASSERT_TRUE(after.heading_sigma_rad.has_value());
  const double vx = -850.0 * 17.0 / 2050.0, vy = -1200.0 * 8.0 / 2050.0;
  const double speed = std::hypot(vx, vy);
  EXPECT_NEAR(*after.speed_sigma_mps, std::abs(vx / speed) * 850.0 / 2050.0 * 0.5, 1e-6);
  // Heading moves by d(atan2)/dvx * dvx = |vy| / |v|^2 * 0.2073.
  EXPECT_NEAR(*after.heading_sigma_rad, std::abs(vy) / (speed * speed) * 850.0 / 2050.0 * 0.5,
              1e-7);
  // A given value keeps its own sigma.
  EXPECT_NEAR(*s.bodies[1].before.speed_sigma_mps, 0.5, 1e-9);
  EXPECT_NEAR(*s.bodies[0].before.speed_sigma_mps, 0.0, 1e-12);
  ASSERT_TRUE(s.energy_lost_sigma_j.has_value());
  EXPECT_GT(*s.energy_lost_sigma_j, 0.0);
  std::printf("sigma: after speed %.5f m/s, heading %.4f deg, energy lost %.1f J\n",
              *after.speed_sigma_mps, *after.heading_sigma_rad / kDeg, *s.energy_lost_sigma_j);
}

TEST(Momentum, OverDeterminedConsistentHasZeroResidual) {
  // The textbook answer given, car2's speed asked for: 1 unknown, 2 equations.
  const MomentumSolution s = Solve(R"(
bodies:
  - name: car1
    mass_kg: 1200
    before: {speed_mps: 8.0, heading_deg: -90}
    after: {joined: car2}
  - name: car2
    mass_kg: 850
    before: {speed_mps: unknown, heading_deg: 180}
    after: {speed_mps: 8.462571125, heading_deg: -146.4015323632}
)");
  EXPECT_EQ(s.determination, "over-determined");
  EXPECT_NEAR(s.bodies[1].before.speed_mps, 17.0, 1e-6);
  EXPECT_LT(s.momentum_residual_kg_mps, 1e-3);
}

TEST(Momentum, InconsistentDataReportsLeastSquaresResidual) {
  // Car2 "after" contradicts momentum: 1 unknown, 2 equations.
  const MomentumSolution s = Solve(R"(
bodies:
  - name: a
    mass_kg: 1
    before: {speed_mps: 1.0, heading_deg: 0}
    after: {speed_mps: unknown, heading_deg: 0}
  - name: b
    mass_kg: 1
    before: {speed_mps: 0}
    after: {speed_mps: 1.0, heading_deg: 90}
)");
  EXPECT_EQ(s.determination, "over-determined");
  // Least squares: x-momentum is matched exactly (a keeps 1 m/s), nothing can
  // balance b's 1 kg m/s north, so that is the residual.
  EXPECT_NEAR(s.bodies[0].after.speed_mps, 1.0, 1e-6);
  EXPECT_NEAR(s.momentum_residual_kg_mps, 1.0, 1e-6);
}

void ExpectInputError(const std::string& yaml, const std::string& expected_field,
                      const std::string& message_part) {
  try {
    Solve(yaml);
    ADD_FAILURE() << "no InputError for field " << expected_field;
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.file(), "problem.yaml");
    EXPECT_GT(e.line(), 0) << e.what();
    EXPECT_EQ(e.field(), expected_field) << e.what();
    EXPECT_NE(std::string(e.what()).find(message_part), std::string::npos) << e.what();
  }
}

std::string Edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Momentum, BadInputNamesFileLineAndField) {
  ExpectInputError(Edit(kCarsStick, "mass_kg: 850", "mass_kg: 850\n    colour: red"),
                   "bodies[1].colour", "unknown key");
  ExpectInputError(Edit(kCarsStick, "    mass_kg: 850\n", ""), "bodies[1].mass_kg", "missing");
  ExpectInputError(Edit(kCarsStick, "mass_kg: 850", "mass_kg: -850"), "bodies[1].mass_kg", "> 0");
  ExpectInputError(Edit(kCarsStick, "joined: car2", "joined: car3"), "bodies[0].after.joined",
                   "no body named 'car3'");
  ExpectInputError(Edit(kCarsStick, "joined: car2", "joined: car1"), "bodies[0].after.joined",
                   "itself");
  ExpectInputError(Edit(kCarsStick, "speed_mps: 8.0", "speed_mps: fast"),
                   "bodies[0].before.speed_mps", "'unknown'");
  ExpectInputError(Edit(kCarsStick, "speed_mps: 8.0", "speed_mps: -8.0"),
                   "bodies[0].before.speed_mps", ">= 0");
  ExpectInputError(Edit(kCarsStick, "speed_mps: unknown, heading_deg: unknown",
                        "speed_mps: unknown, speed_sigma_mps: 1, heading_deg: unknown"),
                   "bodies[1].after.speed_sigma_mps", "needs a given");
  ExpectInputError(Edit(kCarsStick, "before: {speed_mps: 8.0, heading_deg: -90}",
                        "before: {speed_mps: unknown, heading_deg: -90}"),
                   "bodies", "under-determined: 3 unknowns");
  ExpectInputError(Edit(kCarsStick, "before: {speed_mps: 17.0, heading_deg: 180}",
                        "before: {slide: {distance_m: 1, friction: 0.5}, heading_deg: 180}"),
                   "bodies[1].before.slide", "only allowed in 'after'");
}

// A mass of 1e308 kg, or a speed of 1e160 m/s in an elastic problem, made
// every residual NaN, and the solver then took the first of no candidates (a
// segmentation fault). Values beyond the documented limits are bad input,
// named where they are read; at the limits the problem solves.
TEST(Momentum, ValuesBeyondTheLimitsAreAnInputError) {
  ExpectInputError(Edit(kCarsStick, "mass_kg: 1200", "mass_kg: 1e308"), "bodies[0].mass_kg",
                   "a mass > 0 and at most 1e6 kg, got 1e308");
  ExpectInputError(Edit(kCarsStick, "speed_mps: 8.0", "speed_mps: 1e160"),
                   "bodies[0].before.speed_mps", "at most 1e4 m/s");
  ExpectInputError(Edit(kCarsStick, "speed_mps: 8.0", "speed_mps: 8.0, speed_sigma_mps: 1e300"),
                   "bodies[0].before.speed_sigma_mps", "a sigma from 0 to 1e4 m/s");
  ExpectInputError(Edit(kCarsStick, "heading_deg: -90", "heading_deg: 1e300"),
                   "bodies[0].before.heading_deg", "from -360 to 360 deg");
  ExpectInputError(Edit(kCarsStick, "mass_kg: 850", "mass_kg: 850\n    mass_sigma_kg: 1e300"),
                   "bodies[1].mass_sigma_kg", "a sigma from 0 to 1e6 kg");
  ExpectInputError(Edit(kCarsStick, "after: {speed_mps: unknown, heading_deg: unknown}",
                        "after: {slide: {distance_m: 1e300, friction: 0.5}, heading_deg: unknown}"),
                   "bodies[1].after.slide.distance_m", "a distance from 0 to 1e4 m");
  const MomentumSolution at_limits = Solve(
      Edit(Edit(kCarsStick, "mass_kg: 1200", "mass_kg: 1e6"), "speed_mps: 8.0", "speed_mps: 1e4"));
  EXPECT_EQ(at_limits.determination, "exactly determined");
  EXPECT_TRUE(std::isfinite(at_limits.energy_lost_j));
}

// The solver itself, handed such a problem in code (no parser in between),
// says so instead of indexing an empty list of candidates.
TEST(Momentum, NonFiniteEquationsAreAnInputError) {
  for (const bool elastic : {false, true}) {
    MomentumProblem p = ParseMomentumProblem(kCarsStick, "problem.yaml");
    if (elastic) {
      p.elastic = true;
      p.bodies[0].before.speed_mps = 1e160;  // the energy scale overflows
    } else {
      p.bodies[0].mass_kg = 1e308;  // the momentum scale overflows
    }
    try {
      SolveMomentum(p);
      ADD_FAILURE() << "no InputError, elastic " << elastic;
    } catch (const core::InputError& e) {
      EXPECT_EQ(e.field(), "bodies") << e.what();
      EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
    }
  }
}

TEST(Momentum, DegenerateUnknownsAreUnderDetermined) {
  // Two unknown speeds along the same heading: every motion on one line, so
  // the y equation says 0 = 0 and only their sum is fixed.
  ExpectInputError(R"(
bodies:
  - name: a
    mass_kg: 1
    before: {speed_mps: unknown, heading_deg: 0}
    after: {joined: b}
  - name: b
    mass_kg: 1
    before: {speed_mps: unknown, heading_deg: 0}
    after: {speed_mps: 1.0, heading_deg: 0}
)",
                   "bodies", "but only 1 equations (momentum along the line)");
  // Counts that match and still do not fix the unknowns: two unknown
  // headings of equal speeds whose sum of momenta is given.
  ExpectInputError(R"(
bodies:
  - name: a
    mass_kg: 1
    before: {speed_mps: 1.0, heading_deg: unknown}
    after: {joined: b}
  - name: b
    mass_kg: 1
    before: {speed_mps: 1.0, heading_deg: unknown}
    after: {speed_mps: 0.0}
)",
                   "bodies", "do not fix");
}

TEST(Momentum, JsonHasTheDocumentedFields) {
  const std::string json = MomentumSolutionJson(Solve(kCarsStick));
  for (const char* key :
       {"\"bodies\"", "\"before\"", "\"after\"", "\"speed_mps\"", "\"heading_deg\"",
        "\"energy_lost_J\"", "\"momentum_residual\"", "\"determination\"", "\"warnings\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
  EXPECT_EQ(json, MomentumSolutionJson(Solve(kCarsStick)));  // deterministic
}

}  // namespace
}  // namespace crashlab::estimation
