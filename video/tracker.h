// Tracking vehicles in footage: coloured markers, ArUco tags, or motion
// against the background; identities kept by a constant-velocity predictor
// per vehicle (and, in motion mode, an assignment step, merged blobs split);
// gaps reported, never filled.
//
// Pixel tracking (TrackVideo) is separate from geometry (MapTracksToFloor):
// first image positions, then floor metres through a FloorMapping (a camera, on
// the plane of each vehicle's marker, or a Tracker calibration). Time is the container's
// presentation timestamp of each frame (read with libavformat; OpenCV's
// CAP_PROP_POS_MSEC where it agrees), never frame index over a nominal rate.
//
// Colour mode: a vehicle is its marker's own pixels, whatever surrounds them.
// One design serves a compact cap on a bigger grey robot and a puck that is
// its colour (with an uncoloured rim, spokes or dot):
//  - its core pixels: hue within half of max_hue_distance_deg of its core's
//    hue (saturated and bright enough, and in its band); they decide which
//    region is the vehicle's (most core pixels, within gate_px of the
//    prediction), so a structure or a floor of a neighbouring hue (a yellowish
//    scale bar, beige linoleum) never wins on pixel count. The core's hue is
//    the named one until the vehicle is found, then the marker's own (the
//    running median hue of its regions), at most half of max_hue_distance_deg
//    off the named one: lighting and compression move a marker's hue along
//    the picture, and its core follows it within the named band;
//  - its region: pixels of the whole hue band within marker_grow_px of core
//    pixels (so a floor of a neighbouring hue, farther away, stays out),
//    closed by marker_grow_px (bridging a puck's uncoloured spokes) and holes
//    filled (a dot, a pattern);
//  - its position: the region's centroid (image moments, sub-pixel).
// No floor model is needed: a tiled floor with dark grout, vignetting and
// shading from lamps, which break "the floor is the frame's median colour",
// do not enter. A cap's centroid is its centre, not the robot body's; a
// puck's coloured disc (rim excluded, which is symmetric) is the puck's. Two
// markers closer than twice marker_grow_px (as discs of their areas) are
// flagged "merged"; each keeps its own pixels (two vehicles have different
// hues), so no split is needed. Named marker colours are relative: each pixel
// goes to the nearest named hue among the vehicles tracked, so two vehicles
// need clearly different hues (blue next to cyan splits a bluish-cyan marker;
// use explicit hsv() ranges).
//
// ArUco mode: OpenCV's DICT_4X4_50 tags, corners refined to sub-pixel; the
// tag's id names the vehicle (no gating, no assignment). Its image position is
// the crossing of the tag's diagonals (the projective image of its centre);
// its corners are kept, and MapTracksToFloor maps them to the marker plane,
// giving the centre and the tag's forward axis ("up" on the printed tag) as
// the heading: defined at rest, unlike a blob's direction of travel.
//
// Motion mode: silhouettes, connected regions that differ from the clip's
// median background, holes filled (a vehicle at rest for most of the clip
// fades into it: use a marker for those); each vehicle takes the silhouette
// assigned to it (minimum total distance to the predictions, exhaustive over
// the few vehicles; size-gated); touching vehicles (one silhouette claimed by
// several) split the silhouette's pixels by k-means seeded with the
// predictions; quality "merged".
//
// Speed: frames are decoded ahead on a thread of their own. In colour and
// ArUco modes a vehicle with a recent prediction is looked for first in a
// window just big enough for its marker around the prediction, then, if it
// is not found there whole, within +-search_radius_px (the rest of the frame
// is not processed); otherwise in the whole frame. See docs/tracking.md.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "video/camera.h"
#include "video/clip.h"
#include "video/floor_mapping.h"
#include "video/geometry.h"

namespace crashlab::video {

struct TrkProject;

// A marker colour in HSV: hue in degrees, saturation and value as fractions
// 0..1.
//
// A named colour is a hue centre: a pixel (saturated and bright enough) is the
// marker of the vehicle whose named hue is nearest to its own among the
// vehicles being tracked, within TrackerOptions::max_hue_distance_deg. So a
// dim, compressed red that drifts towards orange is still "red" next to a
// "blue", and is split from an "orange" halfway. An explicit range is taken
// literally (hue wrapping through 0 when hue_min_deg > hue_max_deg).
struct ColorRange {
  std::optional<double> hue_center_deg;  // named colours only
  double hue_min_deg = 0.0;
  double hue_max_deg = 360.0;
  double saturation_min = 0.0;
  double saturation_max = 1.0;
  double value_min = 0.0;
  double value_max = 1.0;
  bool operator==(const ColorRange&) const = default;
};

// A marker colour: a name ("red" 0, "orange" 30, "yellow" 60, "green" 120,
// "cyan" 180, "blue" 225, "purple" 275, "magenta" 310, "pink" 335 degrees) or an explicit
// range "hsv(200-250, 0.2-1, 0.15-1)" (hue degrees, saturation, value).
// nullopt for anything else.
std::optional<ColorRange> ParseMarkerColor(const std::string& text);

// One vehicle to track.
struct VehicleToTrack {
  std::string name;
  std::optional<ColorRange> color;  // colour mode: required
  int aruco_id = -1;                // ArUco mode: required, 0-49 (DICT_4X4_50), unique
  // Appearance mode: the vehicle's size in the image (its length through the
  // calibration) [px]; 0: unknown (then taken from what is found).
  double size_px = 0.0;
  // Appearance mode: its width over its length (<= 1). Round or square from
  // above (a puck, a cap: over 0.8), it is found only as a compact region
  // and kept on its centre of symmetry; otherwise (a cart) as an elongated
  // one too, its box of these proportions where no region measures it.
  double aspect = 1.0;
  bool round() const { return aspect > 0.8; }
};

// colour: a distinct marker colour per vehicle; ArUco: a tag per vehicle;
// motion: moving silhouettes against the median background; appearance:
// look-alike objects (one colour, or none) followed by their templates.
enum class TrackMode { kColor, kMotion, kAruco, kAppearance };

struct TrackerOptions {
  TrackMode mode = TrackMode::kColor;
  // Motion mode: how many moving objects to follow (the vehicles' count).
  int count = 2;
  // Motion mode: a pixel belongs to a silhouette when some channel differs
  // from the clip's median background by more than this [0-255 grey levels].
  double foreground_threshold = 35.0;
  // Motion mode: silhouettes smaller than this are noise [px^2].
  double min_area_px2 = 40.0;
  // Colour mode: a region is a vehicle's when it holds at least this many
  // core pixels of the vehicle's colour [px^2].
  double min_marker_area_px2 = 20.0;
  // Colour mode, named colours: the farthest a pixel's hue may be from its
  // vehicle's named hue [deg]. Which region is the vehicle's is decided on
  // the pixels within half of it of the marker's own hue (see above).
  double max_hue_distance_deg = 60.0;
  // Colour mode: a vehicle's region takes in band pixels this close to its
  // core pixels, and is closed by this radius (bridging an uncoloured pattern
  // inside the marker) [px].
  double marker_grow_px = 5.0;
  // A detection farther than this from the vehicle's predicted position is
  // not the vehicle [px].
  double gate_px = 80.0;
  // Motion mode: a silhouette more than this many times larger or smaller
  // than the vehicle's running size is not the vehicle (two touching vehicles
  // make one of twice the size, so keep it above 2). Colour mode: a marker
  // region more than this many times larger than the vehicle's own (its
  // whole detections) is not the vehicle (a hand of a near hue over it) [-].
  double max_area_ratio = 2.6;
  // Colour and ArUco modes: a vehicle whose prediction is recent (seen in the
  // last 5 frames) is looked for within this distance of it only, and only
  // that window of the frame is processed; 0: always the whole frame. Keep it
  // above gate_px plus a marker's diameter in the image and twice
  // marker_grow_px (the default's margin: docs/tracking.md) [px].
  double search_radius_px = 140.0;
  // Motion mode: at most this many frames sampled for the median background.
  int background_samples = 64;
  // Moving slower than this, heading_deg is left empty: a blob's direction of
  // travel is undefined at rest (a tag's axis is not: ArUco rows always have
  // one) [m/s].
  double min_speed_for_heading_mps = 0.02;
  // Appearance mode: where each vehicle is (OpenCV pixels) in its start
  // frame (start_frame, default 0), in the vehicles' order; nullopt (or a
  // short list): found, in the first frame where it is whole in the picture.
  std::vector<std::optional<Point2>> start_px;
  std::vector<int> start_frame;
  // Appearance mode: what says which look-alike is which, per vehicle (in
  // the vehicles' order): hand marks (frame, OpenCV pixel), e.g. of a
  // Tracker project's track of its name. A vehicle found automatically takes,
  // of the look-alikes found with it, the one nearest its mark in the nearest
  // marked frame (when that is unambiguous); empty (or a short list): named by
  // position (see TrackNaming).
  std::vector<std::vector<std::pair<int, Point2>>> identity_marks_px;
  // Write the detections drawn on the footage here (empty: none).
  std::string overlay_path;
  // The overlay's floor frame: a floor point [m] to its image pixel (OpenCV),
  // nullopt where it does not show; empty: no axes drawn.
  std::function<std::optional<Point2>(Point2)> image_from_floor;

  // Throws core::InputError (field named) for a value out of range.
  void Check() const;
};

// How a row was obtained. A gap row has no position.
enum class TrackQuality { kOk, kBorder, kMerged, kGap, kTruncated };
// "ok", "border" (cut by the picture's edge: the region touches it, or the
// object's disc reaches past it; its position is biased inward and the fits
// leave it out), "merged" (split from a merged silhouette; colour mode:
// touching markers; left out of the fits too), "gap", "truncated".
const char* TrackQualityName(TrackQuality quality);

// One vehicle in one frame: where the tracker found it in the image and, once
// mapped (MapTracksToFloor), on the floor. tracks.csv holds these; the
// estimators read them back as core::TrackPoint (core/tracks.h).
struct Detection {
  double t_s = 0.0;  // container timestamp [s]
  int frame = 0;     // 0-based decoded frame index
  int vehicle = 0;   // index into the vehicles
  TrackQuality quality = TrackQuality::kOk;
  double u_px = 0.0, v_px = 0.0;  // image position (OpenCV: pixel centres at integers)
  double area_px2 = 0.0;          // silhouette, marker region or tag area
  // ArUco mode: the tag's corners in OpenCV's order (top-left, top-right,
  // bottom-right, bottom-left of the printed tag: front-left, front-right,
  // rear-right, rear-left of a vehicle whose tag is "up" forward) [px].
  std::optional<std::array<Point2, 4>> marker_corners_px;
  // Filled by MapTracksToFloor:
  std::optional<Point2> floor_m;  // floor position [m] (x, y of the marker's centre)
  // From +x counter-clockwise: the tag's forward axis (ArUco mode), else the
  // direction of travel.
  std::optional<double> heading_rad;
  // The heading is the direction of travel (from neighbouring positions), not
  // the body's own axis (a tag's): no measure of the body's rotation.
  bool heading_from_travel = false;

  bool found() const {
    return quality != TrackQuality::kGap && quality != TrackQuality::kTruncated;
  }
};

// A run of frames in which a vehicle was not found.
struct TrackGap {
  int vehicle = 0;
  int first_frame = 0, last_frame = 0;
  double first_t_s = 0.0, last_t_s = 0.0;
};

// Appearance mode: how a vehicle got its name among look-alikes (objects
// of one description).
enum class TrackNaming {
  kGiven,        // started at a given pixel (--init, a project's first mark)
  kMarks,        // found, and named after the nearest of the hand marks
  kLeftToRight,  // found with all its look-alikes in one frame, named left to right there
  kOrderSeen,    // found before its look-alikes were all whole together: named as they came
  kAlone,        // found, the only vehicle of its description
};

struct TrackSummary {
  int frames_read = 0;
  int frames_in_container = -1;  // as the container claims; -1 unknown
  bool truncated = false;        // decoding stopped before the container's end
  std::string truncation;        // what happened, when truncated
  int width_px = 0, height_px = 0;
  bool image_sequence = false;
  std::string time_source;         // how frame times are known (ClipInfo::time_source)
  std::vector<int> found_frames;   // per vehicle
  std::vector<int> merged_frames;  // per vehicle
  std::vector<TrackGap> gaps;
  // Appearance mode: each vehicle's diameter as measured in the picture
  // [px] (0: not measured), and the frame it was started in (-1: never).
  std::vector<double> measured_size_px;
  std::vector<int> start_frames;
  std::vector<TrackNaming> naming;
  // What the tracker's checks of itself found doubtful, each naming the
  // vehicle, the frames and what is off (match score, drift off the
  // object's centre).
  std::vector<std::string> warnings;
  double seconds = 0.0;  // wall-clock time of the run
  std::string BriefReport() const;
};

struct TrackResult {
  std::vector<Detection> points;  // frame-major, then by vehicle; one row per (frame, vehicle)
  TrackSummary summary;
};

// Tracks `vehicles` through the clip (a video file or an image sequence,
// video/clip.h). `progress` (may be
// empty) is called after every frame with (frames done, frames expected or -1).
// Throws core::InputError naming the video for a missing or unreadable file, a
// file that is not a video, a video without a decodable frame, a colour-mode
// vehicle without a colour (or two with the same), an ArUco-mode vehicle
// without an id in 0-49 (or two sharing one), and a vehicle never found
// (naming it). A video cut
// short is not thrown: the frames up to the failure are tracked, a
// "truncated" row per vehicle marks the failure, and summary.truncated is set.
TrackResult TrackVideo(const ClipSource& clip, const std::vector<VehicleToTrack>& vehicles,
                       const TrackerOptions& options,
                       const std::function<void(int, int)>& progress = {});

// Floor positions: MapTracksToFloor (video/floor_mapping.h).

// tracks.csv text: header t_s,frame,vehicle,x_m,y_m,heading_deg,u_px,v_px,quality, one row
// per (frame, vehicle), vehicle by name; empty fields where there is no value
// (gap and truncated rows; heading at rest; x/y of a pixel whose ray misses
// the floor; t_s of the truncated row, which has no frame). heading_deg is the
// tag's axis (ArUco) or the direction of travel, in (-180, 180], not unwrapped. Fixed decimals: t 1
// us, x/y 1 um, heading 0.001 deg, u/v 0.001 px.
std::string TracksCsv(const std::vector<std::string>& vehicle_names, const TrackResult& result);

}  // namespace crashlab::video
