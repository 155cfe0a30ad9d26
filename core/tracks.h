// Tracks: where each vehicle was seen on the floor, and when. What a tracker
// writes (tracks.csv), what the simulator writes (trajectory.csv reads as
// tracks too) and what every estimator reads; the one type of an observed
// position in crashlab. (video/ has, per frame, the pixel detections these
// come from.)
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace crashlab::core {

// One observed position.
struct TrackPoint {
  double t_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double sigma_m = 0.0;  // 1-sigma per axis [m]; 0: not given
  int line = 0;          // line in the source file, for error messages (0: none)
};

// A position's 1-sigma, where one is given: within these [m].
inline constexpr double kMinPositionSigmaM = 1e-7;
inline constexpr double kMaxPositionSigmaM = 1.0;
// Times [s] and positions [m] of a tracks file are at most this in magnitude.
inline constexpr double kMaxTrackValue = 1e6;

struct VehicleTrack {
  std::string name;
  std::vector<TrackPoint> points;   // strictly increasing t_s
  std::vector<double> heading_rad;  // parallel to points; NaN where the file has none
  // Parallel to points: the heading is the body's own axis (heading_source
  // "axis", or no such column: the simulator's trajectory), not the
  // direction of travel ("travel"), so its rate is the body's rotation.
  std::vector<bool> heading_is_axis;
};

struct TracksFile {
  std::string source;
  std::vector<VehicleTrack> vehicles;  // in order of first appearance
  int skipped_rows = 0;                // rows without a position (vehicle not found)
};

// The position of `track` at `t_s` [m], linear between its points; its first
// or last point outside its span. The track must have a point.
std::array<double, 2> PositionAt(const VehicleTrack& track, double t_s);

// The margin kept beyond the sum of two vehicles' half-diagonals before they
// may be in contact [m]: tracking noise and a frame's travel.
inline constexpr double kContactMarginM = 0.02;

struct VehicleSpec;  // core/scenario.h
// How close two vehicles' centres may come before they can touch [m]: the sum
// of their half-diagonals (their footprints' corners) plus `margin_m`.
double ContactReachM(const VehicleSpec& a, const VehicleSpec& b, double margin_m);

// How two tracks approach each other over the span both are tracked: at each
// point of `a` in it, the distance of its centre from `b`'s (PositionAt).
struct TrackApproach {
  std::optional<double> first_within_s;  // the first such time within reach; none: never
  double closest_m = 1e300;              // the closest approach (1e300: no common span)
  double closest_t_s = 0.0;
  double span_end_s = 0.0;  // where the common span ends
};
// Where `a` first comes within `reach_m` of `b` (core::ContactReachM: the
// first possible contact), and its closest approach.
TrackApproach ApproachOf(const VehicleTrack& a, const VehicleTrack& b, double reach_m);

// Reads a tracks CSV (docs/tracking.md: tracks.csv; the simulator's
// trajectory.csv reads too). Required columns: t_s, vehicle, x_m, y_m; optional:
// heading_deg, sigma_m, quality; any others are ignored. Rows with empty x_m
// or y_m, and rows whose quality is "merged" (a tracker's split of touching
// blobs, biased where the impact is measured) or "border" (an object cut by
// the picture's edge, biased inward), are skipped (counted). Throws core::InputError
// naming the file, line and column for a missing column, a field that is not a number (NaN and inf
// included), a sigma_m neither 0 (not given) nor in [kMinPositionSigmaM, kMaxPositionSigmaM], a
// wrong number of fields, a time or position of magnitude over kMaxTrackValue, or time not
// increasing for a vehicle.
TracksFile ParseTracksCsv(const std::string& text, const std::string& source);
// The file at `path`, read through ReadInputFile (size-capped, BOM stripped).
TracksFile LoadTracksCsv(const std::string& path);

}  // namespace crashlab::core
