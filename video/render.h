// Rendering simulated crashes to realistic footage, with ground truth.
//
// The scene: a textured tile floor, the lamps, and each vehicle as a box with
// its wheels and a top marker (an ArUco tag from OpenCV's 4x4_50 dictionary,
// or a coloured cap), drawn through the full camera model (pose, intrinsics,
// OpenCV lens distortion). Realism: motion blur (sub-frames integrated over
// the exposure), sensor noise, vignetting, optional JPEG-style compression
// before the H.264 encode. Deterministic: same inputs and seed, same bytes.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "core/trajectory.h"
#include "video/camera.h"

namespace crashlab::video {

// The camera a scenario's camera block describes. Fields left automatic
// (height_m = 0, no look_at) are chosen to frame every vehicle's whole path in
// `trajectory` with a margin.
Camera CameraForScene(const core::CameraSpec& spec, const std::vector<core::VehicleSpec>& vehicles,
                      const std::vector<core::TrajectorySample>& trajectory);

struct RenderOptions {
  double fps = 30.0;                // frames per second of the footage
  double exposure_s = 1.0 / 120.0;  // shutter open time [s]; 0: no motion blur
  int subframes = 8;                // poses integrated over the exposure (1: none)
  double noise_sigma = 2.0;         // sensor noise, 1 sigma [8-bit grey levels]
  double vignetting = 0.25;         // relative darkening at the image corners, 0..1
  int jpeg_quality = 0;             // 0: off; 1-100: each frame round-trips through JPEG
  unsigned long long seed = 0;      // render noise stream (core::RandomStream::kRenderNoise)

  // Throws core::InputError naming the field for a value out of range.
  void Check() const;
};

// Where a vehicle truly was in one frame: at the frame's timestamp (the middle
// of its exposure), and the pixel of its marker's centre (top of the chassis).
struct TruthSample {
  double t_s = 0.0;
  int frame = 0;
  int vehicle = 0;
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
  double u_px = 0.0, v_px = 0.0;
};

struct RenderSummary {
  int frames = 0;
  double wall_s = 0.0;  // not deterministic; never written to a file
  std::string BriefReport() const;
};

struct RenderResult {
  std::vector<TruthSample> truth;  // frame-major, vehicles in scenario order
  RenderSummary summary;
};

// Called after each frame with (frames done, frames in all).
using RenderProgress = std::function<void(int, int)>;

// Renders `trajectory` (one sample per vehicle per physics step: simulate
// with output rate = physics rate) as H.264 MP4 footage written atomically to
// `video_path`. Frame k is stamped k / fps and exposed over
// [k / fps - exposure / 2, k / fps + exposure / 2] (clipped to the simulation).
// Throws core::InputError when the video cannot be written.
RenderResult RenderFootage(const core::Scenario& scenario,
                           const std::vector<core::TrajectorySample>& trajectory,
                           const Camera& camera, const RenderOptions& options,
                           const std::filesystem::path& video_path,
                           const RenderProgress& progress = {});

// truth.csv: t_s,frame,vehicle,x_m,y_m,heading_deg,u_px,v_px
std::string TruthCsv(const std::vector<std::string>& vehicle_names,
                     const std::vector<TruthSample>& truth);

}  // namespace crashlab::video
