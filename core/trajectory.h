// Trajectories: what the simulator writes (trajectory.csv) and what trackers
// and estimators read. docs/formats.md documents the columns.
#pragma once

#include <string>
#include <vector>

namespace crashlab::core {

// One vehicle's state at one instant, world frame, SI.
struct TrajectorySample {
  double t_s = 0.0;
  int vehicle = 0;  // index into the scenario's vehicles
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;  // unwrapped: continuous through +-180 degrees
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double omega_radps = 0.0;  // yaw rate, counter-clockwise positive
  int pwm_left = 0;          // last command sent to each motor, 0-255
  int pwm_right = 0;
  int sensor_left = 0;  // last ADC reading, 0-1023
  int sensor_right = 0;
};

// A vehicle's planar pose.
struct Pose {
  double x = 0.0, y = 0.0;  // [m]
  double heading = 0.0;     // [rad], unwrapped
};

// Pose of vehicle `v` at time t from `samples` taken every `dt_s` from t = 0
// (n vehicles' rows per step, as Simulate writes them), linear between
// samples. Before the first and after the last (a camera's exposure can reach
// past them) the vehicle carries on at that sample's velocity and yaw rate:
// a robot that starts cruising was already moving.
Pose PoseAt(const std::vector<TrajectorySample>& samples, int n, int v, double dt_s, double t_s);

// trajectory.csv text: header
// t_s,vehicle,x_m,y_m,heading_deg,vx_mps,vy_mps,omega_dps,pwm_left,pwm_right,sensor_left,sensor_right
// then one row per sample, vehicle by name, fixed decimals (0.1 um, 1 um/s, 1e-6 deg).
std::string TrajectoryCsv(const std::vector<std::string>& vehicle_names,
                          const std::vector<TrajectorySample>& samples);

}  // namespace crashlab::core
