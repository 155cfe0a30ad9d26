#include "core/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/units.h"

namespace crashlab::core {

std::string TrajectoryCsv(const std::vector<std::string>& vehicle_names,
                          const std::vector<TrajectorySample>& samples) {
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
                      s.heading_rad * kDegPerRad, s.vx_mps, s.vy_mps, s.omega_radps * kDegPerRad,
                      s.pwm_left, s.pwm_right, s.sensor_left, s.sensor_right);
    CRASHLAB_CHECK(n > 0 && n < static_cast<int>(sizeof(line)), "CSV row too long");
    out.append(line, n);
  }
  return out;
}

Pose PoseAt(const std::vector<TrajectorySample>& samples, int n, int v, double dt_s, double t_s) {
  const long last = static_cast<long>(samples.size() / n) - 1;
  const double beyond = t_s < 0.0 ? t_s : std::max(0.0, t_s - last * dt_s);
  if (beyond != 0.0) {
    const TrajectorySample& e = samples[(t_s < 0.0 ? 0 : last) * n + v];
    return {e.x_m + e.vx_mps * beyond, e.y_m + e.vy_mps * beyond,
            e.heading_rad + e.omega_radps * beyond};
  }
  const double s = std::clamp(t_s / dt_s, 0.0, static_cast<double>(last));
  const long i0 = std::min(static_cast<long>(std::floor(s)), last);
  const long i1 = std::min(i0 + 1, last);
  const double f = s - i0;
  const TrajectorySample& a = samples[i0 * n + v];
  const TrajectorySample& b = samples[i1 * n + v];
  return {a.x_m + f * (b.x_m - a.x_m), a.y_m + f * (b.y_m - a.y_m),
          a.heading_rad + f * (b.heading_rad - a.heading_rad)};
}

}  // namespace crashlab::core
