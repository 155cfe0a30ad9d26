#include "core/trajectory.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace crashlab::core {

std::string TrajectoryCsv(const std::vector<std::string>& vehicle_names,
                          const std::vector<TrajectorySample>& samples) {
  constexpr double kRadToDeg = 180.0 / M_PI;
  std::string out =
      "t_s,vehicle,x_m,y_m,heading_deg,vx_mps,vy_mps,omega_dps,pwm_left,pwm_right,sensor_left,"
      "sensor_right\n";
  out.reserve(out.size() + samples.size() * 110);
  char line[512];
  for (const auto& s : samples) {
    CRASHLAB_CHECK(s.vehicle >= 0 && s.vehicle < static_cast<int>(vehicle_names.size()),
                   "sample names an unknown vehicle");
    const int n =
        std::snprintf(line, sizeof(line), "%.6f,%s,%.7f,%.7f,%.6f,%.6f,%.6f,%.6f,%d,%d,%d,%d\n",
                      s.t_s, vehicle_names[s.vehicle].c_str(), s.x_m, s.y_m,
                      s.heading_rad * kRadToDeg, s.vx_mps, s.vy_mps, s.omega_radps * kRadToDeg,
                      s.pwm_left, s.pwm_right, s.sensor_left, s.sensor_right);
    CRASHLAB_CHECK(n > 0 && n < static_cast<int>(sizeof(line)), "CSV row too long");
    out.append(line, n);
  }
  return out;
}

}  // namespace crashlab::core
