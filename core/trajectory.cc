#include "core/trajectory.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/csv.h"
#include "core/error.h"
#include "core/units.h"

namespace crashlab::core {

std::string TrajectoryCsv(const std::vector<std::string>& vehicle_names,
                          const std::vector<TrajectorySample>& samples) {
  std::string out =
      "t_s,vehicle,x_m,y_m,heading_deg,vx_mps,vy_mps,omega_dps,pwm_left,pwm_right,sensor_left,"
      "sensor_right\n";
  out.reserve(out.size() + samples.size() * 110);
  // std::to_chars: the same correctly rounded digits as printf's %.Nf, at a
  // fraction of its cost (it was a third of `simulate`'s own time outside
  // the physics).
  char field[64];
  auto fixed = [&](double v, int decimals) {
    const auto r =
        std::to_chars(field, field + sizeof(field), v, std::chars_format::fixed, decimals);
    CRASHLAB_CHECK(r.ec == std::errc(), "CSV value too long");
    out.append(field, r.ptr);
    out.push_back(',');
  };
  auto integer = [&](int v, char end) {
    const auto r = std::to_chars(field, field + sizeof(field), v);
    out.append(field, r.ptr);
    out.push_back(end);
  };
  // The names as CSV fields (quoted where needed, guarded against formulas).
  std::vector<std::string> names;
  for (const std::string& n : vehicle_names) names.push_back(CsvField(n));
  for (const auto& s : samples) {
    CRASHLAB_CHECK(s.vehicle >= 0 && s.vehicle < static_cast<int>(vehicle_names.size()),
                   "sample names an unknown vehicle");
    fixed(s.t_s, 6);
    out.append(names[s.vehicle]);
    out.push_back(',');
    fixed(s.x_m, 7);
    fixed(s.y_m, 7);
    fixed(s.heading_rad * kDegPerRad, 6);
    fixed(s.vx_mps, 6);
    fixed(s.vy_mps, 6);
    fixed(s.omega_radps * kDegPerRad, 6);
    integer(s.pwm_left, ',');
    integer(s.pwm_right, ',');
    integer(s.sensor_left, ',');
    integer(s.sensor_right, '\n');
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
