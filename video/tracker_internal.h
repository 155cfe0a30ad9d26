// The stages of TrackVideo (video/tracker.h), internal to video/: not part of
// the public API, included by no file outside video/ (it carries OpenCV
// types). One file per stage:
//   clip.cc             opening a clip (video file, image sequence, images in
//                       a zip), each frame with its time;
//   frame_reader.cc     decoding ahead on a thread, each frame's container
//                       timestamp;
//   search_windows.cc   each vehicle's constant-velocity prediction and the
//                       windows of the frame it is looked for in;
//   marker_color.cc     named marker colours, ParseMarkerColor;
//   color_detector.cc   colour mode: each vehicle's marker region;
//   aruco_detector.cc   ArUco mode: each vehicle's tag;
//   motion_detector.cc  motion mode: silhouettes against the median
//                       background, assigned to vehicles, merged ones split;
//   track_overlay.cc    the detections drawn on the footage;
//   tracker.cc          the tracking loop (TrackVideo) and its summary.
// MapTracksToFloor (floor_mapping.cc) uses DiagonalsCross only; TracksCsv
// (tracks_csv.cc) the public types only.
//
// Pixels are OpenCV's (integers at pixel centres); times are container
// timestamps in seconds; a frame index is 0-based in decoding order.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "video/clip.h"
#include "video/tracker.h"

namespace crashlab::video {

// ---------------------------------------------------------------- frames (frame_reader.cc)

struct Decoded {
  cv::Mat bgr;                // always 3 channels
  std::optional<double> t_s;  // the frame's time; nullopt when it has none
};

// A clip being read, frame by frame, in decoding order (clip.cc).
class Clip {
 public:
  virtual ~Clip() = default;
  const ClipInfo& info() const { return info_; }
  // The next frame into `out`; false at the end or at the first frame that
  // fails to decode.
  virtual bool Read(Decoded& out) = 0;

 protected:
  ClipInfo info_;
};

// Opens `source` (see ClipSource), throwing like ProbeClip.
std::unique_ptr<Clip> OpenClip(const ClipSource& source);

// Decodes ahead on a thread of its own, so that decoding the next frames and
// tracking this one overlap (on two cores, tracking then costs little more
// than decoding). A few frame buffers circulate between the two threads,
// reused, never copied. Reads from `clip`, which must outlive the reader and
// is not to be used by anyone else while it lives.
class FrameReader {
 public:
  explicit FrameReader(Clip& clip);
  ~FrameReader();
  FrameReader(const FrameReader&) = delete;
  FrameReader& operator=(const FrameReader&) = delete;

  // The next frame in decoding order, or nullptr after the last one (or the
  // first that fails to decode). The frame returned before is given back.
  // Rethrows what the decoding thread threw.
  const Decoded* Next();

 private:
  static constexpr int kSlots = 6;

  void Run();

  Clip& clip_;
  std::vector<Decoded> slots_;
  std::deque<int> free_, ready_;  // slot indices
  int current_ = -1;              // held by the consumer
  bool stop_ = false, ended_ = false;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
};

// Frame `frame_index`'s time [s]: the container's presentation timestamp
// (`container_times`, from ContainerFrameTimes), checked against the
// decoder's own `decoder_t_s` where that is valid (later than the previous
// frame's `previous_t_s`; OpenCV gives 0 for the frames drained from the
// decoder at the end). nullopt when the frame has no valid timestamp at all.
std::optional<double> FrameTime(const std::vector<double>& container_times, int frame_index,
                                double decoder_t_s, double previous_t_s);

// ---------------------------------------------------------------- prediction (search_windows.cc)

// Constant velocity in the image, in pixels per second of container time.
struct Predictor {
  bool seen = false;
  cv::Point2d position;
  cv::Point2d velocity_px_per_s{0, 0};
  double t_s = 0.0;
  int frame = -1;
  int updates = 0;
  double area_px2 = 0.0;  // running silhouette area (unmerged detections)
  // Colour mode: running area of the whole ("ok") detections only, the
  // vehicle's own size (a marker cut by the edge is smaller) [px^2]; 0 none.
  double whole_area_px2 = 0.0;
  // Colour mode, a named colour: running hue of the marker's found regions
  // (the median of each) [deg], which its core is taken about; none before
  // it is first found.
  std::optional<double> hue_deg;

  cv::Point2d At(double t) const { return position + velocity_px_per_s * (t - t_s); }

  void Update(cv::Point2d p, double t, int f) {
    if (seen && t > t_s) {
      const cv::Point2d v = (p - position) / (t - t_s);
      // Smoothed a little: centroids of merged blobs are noisier.
      velocity_px_per_s = updates == 0 ? v : 0.3 * velocity_px_per_s + 0.7 * v;
      ++updates;
    }
    seen = true;
    position = p;
    t_s = t;
    frame = f;
  }
};

// A prediction younger than this many frames is trusted: the vehicle is
// looked for near it (gated, and only a window of the frame is processed).
inline constexpr int kRecentFrames = 5;

bool Recent(const Predictor& p, int frame_index);

// Where vehicle `p` is looked for, in turn, while its prediction is recent:
// a window just big enough for its marker (from its running area), `pad_px`
// around it and how far it may have strayed from the prediction (its motion
// since it was seen, at least kStrayPx); then, if it is not found there whole,
// the square of +-search_radius_px. Otherwise, the whole frame.
inline constexpr double kStrayPx = 16.0;

std::vector<cv::Rect> SearchWindows(const Predictor& p, double t, int frame_index,
                                    double search_radius_px, double pad_px, cv::Size size);

// Whether `box` (in the frame), grown by `margin_px`, lies within `window`
// wherever it lies within the frame: then what was found in the window is
// what the whole frame would give.
bool Inside(cv::Rect box, int margin_px, cv::Rect window, cv::Size frame);

// ---------------------------------------------------------------- colours (marker_color.cc)

// Saturation and value floors of the named colours [0-1]: low enough for the
// washed out colours of compressed footage, high enough to exclude grey and
// black.
inline constexpr double kSatMin = 0.18;
inline constexpr double kValMin = 0.15;

// A colour as a message shows it: "(hue 0 deg, saturation >= 0.18, ...)" or
// "hsv(200-250, 0.2-1, 0.15-1)".
std::string ColorText(const ColorRange& r);

// "frames 3, 5-9 and 12" of a sorted list, for a warning (tracker.cc).
std::string FrameList(const std::vector<int>& frames);

// ---------------------------------------------------------------- colour mode (color_detector.cc)

// What the floor looks like, from every 8th pixel of the frame (the floor
// fills most of a view from above): its median colour, and its hue when it
// is itself coloured (a beige linoleum, not a black air table: its median
// pixel is saturated and bright enough to pass for a marker colour), then the
// most common hue of its saturated pixels.
struct FloorLook {
  cv::Scalar median_bgr;
  std::optional<double> hue_deg;
  int saturation_p90 = 0;  // nine in ten of its pixels are less saturated [0-255]
};

// A marker of a hue near a coloured floor's is at least this much more
// saturated than the floor's 90th percentile [0-255].
inline constexpr int kFloorSaturationMargin = 40;

// The floor changes slowly (lighting, a shadow): looked at again every
// kFloorLookFrames frames.
inline constexpr int kFloorLookFrames = 15;

FloorLook LookAtFloor(const cv::Mat& bgr);

// Colour mode, one frame: each vehicle's marker region, in the first of its
// search windows that holds it whole; its row (rows[k], a gap row on entry)
// filled where found; touching markers flagged "merged" (counted in
// summary.merged_frames). A region more than max_area_ratio times the
// vehicle's own (Predictor::whole_area_px2) is refused: per vehicle, the
// area of one refused where it would have been taken, else 0, in
// `oversized_px2`. A named colour's core is taken about the vehicle's own
// hue (Predictor::hue_deg), at most half of max_hue_distance_deg off its
// named hue; per vehicle, the hue of the region found, in `hues_deg`.
void DetectColor(const cv::Mat& bgr, const std::vector<VehicleToTrack>& vehicles,
                 const TrackerOptions& options, const std::vector<Predictor>& predictors, double t,
                 int frame_index, const FloorLook& floor, std::vector<Detection>& rows,
                 std::vector<double>& oversized_px2, std::vector<std::optional<double>>& hues_deg,
                 TrackSummary& summary);

// ---------------------------------------------------------------- ArUco mode (aruco_detector.cc)

// Where a quadrilateral's diagonals cross: a tag's diagonals meet at the
// projective image of its centre (a perspective map keeps lines and
// incidence). The corners' mean when the diagonals are parallel.
cv::Point2d DiagonalsCross(const cv::Point2d c[4]);

// ArUco mode: each vehicle's tag, followed from frame to frame (the state:
// each vehicle's tag in the previous frame, the detector's parameters, a
// TagAligner per tag id).
class ArucoDetector {
 public:
  ArucoDetector();
  ~ArucoDetector();
  ArucoDetector(const ArucoDetector&) = delete;
  ArucoDetector& operator=(const ArucoDetector&) = delete;

  // One frame: each vehicle's tag, looked for in its search windows while its
  // prediction is recent, else (or when not there) in the whole frame; its
  // row (rows[k], a gap row on entry) filled where found, with the tag's
  // corners. The tag's id names the vehicle, so no gate applies.
  void Detect(const cv::Mat& bgr, const std::vector<VehicleToTrack>& vehicles,
              const TrackerOptions& options, const std::vector<Predictor>& predictors, double t,
              int frame_index, std::vector<Detection>& rows);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------- motion mode (motion_detector.cc)

// Median of at most about `samples` frames spread over the clip (read with a
// capture of its own): the background that unmarked moving objects stand out
// from. Throws core::InputError naming the video when no frame decodes.
cv::Mat MedianBackground(const ClipSource& source, int samples, int frames_in_container);

// Motion mode, one frame (the same size as `background`): silhouettes
// assigned to the vehicles (rows.size() of them; rows[k] a gap row on entry,
// filled where found); a silhouette claimed by several is split between them
// ("merged", counted in summary.merged_frames).
void DetectMotion(const cv::Mat& bgr, const cv::Mat& background, const TrackerOptions& options,
                  const std::vector<Predictor>& predictors, double t, int frame_index,
                  std::vector<Detection>& rows, TrackSummary& summary);

// ---------------------------------------------------------------- appearance mode
// (appearance_detector.cc)

// Appearance mode: objects followed by their looks, each found by its own
// description (its colour, or none: unlike the median background). Each is
// placed at its start pixel (TrackerOptions::start_px, in its start frame) or
// found in the first frame where it is whole in the picture (not cut by the
// edge): a compact region of its description no larger than 1.35 times its
// stated size in the image (VehicleToTrack::size_px, a hint), which an arm, a
// shadow or a strip of tape is not; look-alikes are named after their hand
// marks (TrackerOptions::identity_marks_px) where they have them, else left
// to right in the first frame where they are all whole (TrackNaming). Its centre is refined on its
// point symmetry and its size measured on its outline (the stated size only bounds the search).
// From then on each object is its template (the first view, slowly taking in new ones), matched in
// a window around its prediction with a sub-pixel peak, and re-centred on its symmetry every frame
// (so the template cannot drift off the object); the surest object is placed first and no other may
// take its place, so look-alikes never swap; touching objects are flagged "merged", objects cut by
// the picture's edge "border".
// The object's box in the picture [px]: its region's (a marker smaller than
// its vehicle, a cap on a robot, is its own size), no more than 1.35 times
// the stated size (a hint read off the picture by eye); the stated size and
// proportions where no region was measured (appearance_detector.cc).
cv::Size2d MeasuredExtent(std::optional<cv::Size2d> region, const VehicleToTrack& v);
// A found region may be this much larger than the stated size (a hint,
// read off the picture by eye) and still be the object.
inline constexpr double kMaxSizeOverStated = 1.35;
// Whether an object of `extent` about `c` lies wholly in a frame of `size`.
bool Whole(cv::Point2d c, cv::Size2d extent, cv::Size size);

class AppearanceDetector {
 public:
  AppearanceDetector(const std::vector<VehicleToTrack>& vehicles, const TrackerOptions& options,
                     cv::Mat background);

  // One frame: rows[k] (a gap row on entry) filled where vehicle k is found.
  // A vehicle not yet started is looked for in every frame until it is found
  // whole (or its start frame comes, options.start_frame).
  void Detect(const cv::Mat& bgr, const std::vector<Predictor>& predictors, double t,
              int frame_index, std::vector<Detection>& rows, TrackSummary& summary);

  // After the last frame: each vehicle's measured size and the checks it
  // failed (size, match score, drift off its centre), into the summary.
  void Finish(TrackSummary& summary) const;

  // After TrackBack: each found round object not kept on its centre of
  // symmetry (it started asymmetric: a hand beside it, uneven light) is
  // followed by the point its template started on; where in at least 3
  // frames it showed a centre of symmetry at one offset from that point
  // (their median distance from the median offset under 8 % of its size),
  // its rows in `points` are moved by that offset onto its centre.
  void ShiftOntoCentres(std::vector<Detection>& points) const;

  // Vehicle k's start frame (-1: never started).
  int StartFrame(std::size_t k) const { return start_frame_[k]; }
  // Vehicle k, started after the clip's first frame, followed backward from
  // its start (as Tracker's autotracker goes back from a key frame) by the
  // template it started with, through `earlier`: the frames just before its
  // start, latest last, the first of them frame `first_frame`. `points` are
  // the clip's rows (n a frame, frame by frame); k's rows there are filled
  // back from its start until its match fails or less than three quarters of
  // it would show: "border" where it reaches past the picture's edge,
  // "merged" where it touches another vehicle. Returns how many were filled.
  int TrackBack(std::size_t k, const std::vector<cv::Mat>& earlier, int first_frame,
                std::vector<Detection>& points);

 private:
  struct Candidate {
    cv::Point2d centre;
    cv::Size2d extent;  // its box [px]
    double area = 0.0;
    bool compact = false;  // of an object's shape (not an arm, a strip of tape)
  };
  // The whole regions of vehicle k's description in the frame (its colour,
  // else unlike the background) no larger than it, largest first.
  std::vector<Candidate> FindObjects(const cv::Mat& bgr, std::size_t k);
  // Vehicles not started yet, started where they are found whole in this
  // frame (or at their given start); those found are set up (centre, size,
  // template).
  void StartMissing(const cv::Mat& bgr, const std::vector<Predictor>& predictors, double t,
                    int frame_index);
  void SetUp(std::size_t k, const cv::Mat& bgr, cv::Point2d at, bool given, cv::Size2d extent,
             int frame_index);
  // Look-alikes `group` (none started yet) among the whole objects of their
  // description `found` in this frame (largest first): a vehicle with a hand
  // mark near this frame takes the object nearest it, where that is
  // unambiguous; the others are named left to right once as many objects are
  // found as they are (see kMaxWaitFrames). Each started one joins `taken`.
  void StartGroup(const std::vector<std::size_t>& group, std::vector<Candidate> found,
                  const cv::Mat& bgr, int frame_index,
                  std::vector<std::pair<cv::Point2d, double>>& taken);
  // One vehicle's template matched about its prediction this frame.
  struct Match {
    cv::Mat features;  // of the window
    cv::Rect window;
    cv::Mat response;
    cv::Point origin;  // the response's (0, 0) as a template centre in the frame
    cv::Point2d predicted;
    double reach = 0.0;  // how far it may be from the prediction [px]
  };
  // Vehicle k's template matched over a window `reach` about m.predicted
  // (the response pulled towards the prediction as over m.reach); false
  // where the window lies outside the picture.
  bool MatchWindow(std::size_t k, const cv::Mat& bgr, double reach, Match& m) const;
  // How alike the objects of about `d` px across at `a` and near `b` look,
  // ring by ring from their centres (rotation does not change it): the
  // correlation of their grey radial profiles, the best within a fifth of
  // `d` of `b` (1 the same, about 0 unalike or featureless).
  static double RadialLikeness(const cv::Mat& bgr, cv::Point2d a, cv::Point2d b, double d);
  // Vehicle k's hand mark in the marked frame nearest `frame_index`
  // (TrackerOptions::identity_marks_px), if within kMaxMarkFrames.
  std::optional<cv::Point2d> MarkNear(std::size_t k, int frame_index) const;

  const std::vector<VehicleToTrack>& vehicles_;
  const TrackerOptions& options_;
  const cv::Mat background_;
  std::vector<cv::Mat> masks_;         // this frame's candidate masks, by vehicle
  std::vector<int> start_frame_;       // where each was started; -1 not yet
  std::vector<double> diameter_px_;    // each object's measured size (larger side)
  std::vector<cv::Size2d> extent_px_;  // each object's measured box
  std::vector<cv::Size> tsize_;        // each template's size [px], odd sides
  std::vector<bool> recentre_;         // kept on its centre of symmetry
  std::vector<std::optional<cv::Point2d>> starts_;
  std::vector<cv::Mat> templates_;        // of the smoothed grey image, CV_32F
  std::vector<cv::Mat> start_templates_;  // each as it started (TrackBack)
  std::vector<double> score_;             // this frame's match of each
  // The checks of each vehicle: frames matched poorly, frames whose template
  // peak had drifted off the object's centre, the largest drift.
  std::vector<std::vector<int>> weak_frames_, drift_frames_;
  std::vector<double> worst_drift_px_;
  std::vector<int> waiting_since_;  // first frame some of its look-alikes were found (-1: not yet)
  std::vector<TrackNaming> naming_;
  // Found round objects not kept on their centres: their centre of symmetry
  // less the followed point, in the frames where it showed one.
  std::vector<std::vector<cv::Point2d>> centre_offsets_;
  // How far each was from its prediction when last found [px]; -1 unknown.
  std::vector<double> miss_px_;
};

// What appearance mode's templates are made of: the grey image, smoothed a
// little (appearance_detector.cc); FeaturesOf: of `rect` of the frame only
// (equal to the whole frame's there).
cv::Mat Features(const cv::Mat& bgr);
cv::Mat FeaturesOf(const cv::Mat& bgr, cv::Rect rect);

// ---------------------------------------------------------------- overlay (track_overlay.cc)

// The overlay video (TrackerOptions::overlay_path), written to a temporary
// file beside it and moved into place by Commit(); removed if never
// committed. An empty path: disabled (enabled() is false, Commit() does
// nothing).
class Overlay {
 public:
  // Throws core::InputError naming `path` when the video cannot be written.
  Overlay(const std::string& path, double fps, cv::Size size);
  ~Overlay();
  Overlay(const Overlay&) = delete;
  Overlay& operator=(const Overlay&) = delete;

  bool enabled() const { return !path_.empty(); }
  void Write(const cv::Mat& frame) {
    writer_.write(frame);
    ++frames_;
  }
  // Throws core::InputError naming the path when the video was written
  // incompletely (FFmpeg says nothing of a full disk: it is read back) or
  // cannot be moved into place.
  void Commit();

 private:
  std::string path_, tmp_;
  cv::VideoWriter writer_;
  int frames_ = 0;
};

// One frame's rows drawn on `frame`: a found vehicle's region (or tag) and
// name in its marker's colour, a missing one's prediction marked "(gap)",
// the floor frame's origin and axes (a round length each, labelled: the
// scale), the frame's index and time.
void DrawTracks(cv::Mat& frame, const std::vector<Detection>& rows,
                const std::vector<VehicleToTrack>& vehicles,
                const std::vector<Predictor>& predictors, double t_s, int frame_index,
                const std::function<std::optional<Point2>(Point2)>& image_from_floor);

}  // namespace crashlab::video
