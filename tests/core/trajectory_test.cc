// trajectory.csv's numbers are written with std::to_chars; they must be the
// digits printf's %.Nf gives (the file format, and byte-identical outputs
// across versions), signs of values that round to zero included.
#include "core/trajectory.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core/random.h"
#include "core/units.h"

namespace crashlab::core {
namespace {

std::string Printf(const std::string& name, const TrajectorySample& s) {
  char line[512];
  std::snprintf(line, sizeof(line), "%.6f,%s,%.7f,%.7f,%.6f,%.6f,%.6f,%.6f,%d,%d,%d,%d\n", s.t_s,
                name.c_str(), s.x_m, s.y_m, s.heading_rad * kDegPerRad, s.vx_mps, s.vy_mps,
                s.omega_radps * kDegPerRad, s.pwm_left, s.pwm_right, s.sensor_left, s.sensor_right);
  return line;
}

TEST(TrajectoryCsv, RowsAreWhatPrintfWrites) {
  const std::vector<double> edge = {0.0,        -0.0,   1e-9,    -1e-9,     -4e-8,
                                    5e-8,       -5e-7,  0.5e-6,  1234.5678, -999999.9999999,
                                    0.12345675, 2.5e-7, -2.5e-7, 1e6,       -1e6};
  Rng rng(3, RandomStream::kMonteCarlo, 0);
  std::vector<TrajectorySample> samples;
  for (int k = 0; k < 2000; ++k) {
    TrajectorySample s;
    auto value = [&](int i) { return i < static_cast<int>(edge.size()) ? edge[i] : rng.Normal(); };
    const int i = k % 40;
    s.t_s = 0.001 * k;
    s.vehicle = k % 2;
    s.x_m = value(i);
    s.y_m = value((i + 3) % 40);
    s.heading_rad = value((i + 5) % 40);
    s.vx_mps = value((i + 7) % 40);
    s.vy_mps = value((i + 11) % 40) * 1e-3;
    s.omega_radps = value((i + 13) % 40);
    s.pwm_left = k % 511 - 255;
    s.pwm_right = -k;
    s.sensor_left = k % 1024;
    s.sensor_right = 1023 - k % 1024;
    samples.push_back(s);
  }
  const std::vector<std::string> names = {"red", "blue"};
  std::string expected =
      "t_s,vehicle,x_m,y_m,heading_deg,vx_mps,vy_mps,omega_dps,pwm_left,pwm_right,sensor_left,"
      "sensor_right\n";
  for (const auto& s : samples) expected += Printf(names[s.vehicle], s);
  EXPECT_EQ(TrajectoryCsv(names, samples), expected);
}

}  // namespace
}  // namespace crashlab::core
