// The tracking loop (TrackVideo): frames from the reader, each vehicle looked
// for by the mode's detector near its prediction, predictions and gaps
// carried from frame to frame, the run summarised. The stages are declared in
// video/tracker_internal.h.
#include "video/tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "core/error.h"
#include "video/container_time.h"
#include "video/tracker_internal.h"

namespace crashlab::video {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kArucoDictionarySize = 50;  // DICT_4X4_50

// Throws core::InputError for vehicles the mode cannot track (see TrackVideo
// in tracker.h).
void CheckVehicles(const std::string& video_path, const std::vector<VehicleToTrack>& vehicles,
                   const TrackerOptions& options) {
  if (vehicles.empty()) throw core::InputError(video_path, 0, "vehicles", "no vehicles to track");
  const bool color_mode = options.mode == TrackMode::kColor;
  if (color_mode) {
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      if (!vehicles[i].color) {
        throw core::InputError(
            "", 0, "vehicles[" + std::to_string(i) + "].marker.color",
            "vehicle '" + vehicles[i].name + "' has no marker colour; colour mode needs one");
      }
    }
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (*vehicles[i].color == *vehicles[j].color) {
          throw core::InputError(
              "", 0, "vehicles[" + std::to_string(i) + "].marker.color",
              "vehicles '" + vehicles[j].name + "' and '" + vehicles[i].name +
                  "' have the same marker colour; colour mode cannot tell them apart "
                  "(use --mode motion)");
        }
      }
    }
  } else if (options.mode == TrackMode::kAruco) {
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      const std::string field = "vehicles[" + std::to_string(i) + "].marker.aruco_id";
      if (vehicles[i].aruco_id < 0 || vehicles[i].aruco_id >= kArucoDictionarySize) {
        throw core::InputError("", 0, field,
                               "vehicle '" + vehicles[i].name +
                                   "' has no ArUco id in 0-49 (DICT_4X4_50); aruco mode needs one");
      }
      for (std::size_t j = 0; j < i; ++j) {
        if (vehicles[i].aruco_id == vehicles[j].aruco_id) {
          throw core::InputError("", 0, field,
                                 "vehicles '" + vehicles[j].name + "' and '" + vehicles[i].name +
                                     "' share ArUco id " + std::to_string(vehicles[i].aruco_id) +
                                     "; the id names the vehicle");
        }
      }
    }
  } else if (options.mode == TrackMode::kAppearance) {
    // Each is found by its own description: a colour, or none.
  } else if (static_cast<int>(vehicles.size()) != options.count) {
    throw core::InputError("", 0, "count",
                           "motion mode follows --count " + std::to_string(options.count) +
                               " objects but " + std::to_string(vehicles.size()) +
                               " vehicles were given");
  }
}

// How far back a vehicle started after the first frame is followed from its
// start (FrameTracker::TrackBack) [frames]: the frames are decoded again and
// held, so the number is bounded (60 frames of 1080p: 370 MB).
constexpr int kMaxBackFrames = 60;

// What is carried from frame to frame: each vehicle's prediction and open
// gap, and the state of the mode's detector.
class FrameTracker {
 public:
  // `background`: motion mode's median background (else empty). `summary`
  // collects the counts and gaps; it must outlive the tracker.
  FrameTracker(const std::vector<VehicleToTrack>& vehicles, const TrackerOptions& options,
               cv::Mat background, TrackSummary& summary)
      : vehicles_(vehicles),
        options_(options),
        summary_(summary),
        background_(std::move(background)),
        predictors_(vehicles.size()),
        open_gaps_(vehicles.size()),
        oversized_(vehicles.size()),
        appearance_(vehicles, options, background_) {}

  // Frame `frame_index` at time `t`: `rows`, one per vehicle (a gap row where
  // it was not found), with the predictions and gaps brought up to date.
  // False, with summary.truncation saying why, when the frame cannot be
  // tracked (then nothing changes).
  bool Track(const cv::Mat& bgr, double t, int frame_index, std::vector<Detection>& rows) {
    const std::size_t n = vehicles_.size();
    rows.assign(n, Detection{});
    for (std::size_t k = 0; k < n; ++k) {
      rows[k].t_s = t;
      rows[k].frame = frame_index;
      rows[k].vehicle = static_cast<int>(k);
      rows[k].quality = TrackQuality::kGap;
    }
    if (options_.mode == TrackMode::kColor) {
      std::vector<double> oversized;
      std::vector<std::optional<double>> hues;
      if (frame_index % kFloorLookFrames == 0) floor_ = LookAtFloor(bgr);
      DetectColor(bgr, vehicles_, options_, predictors_, t, frame_index, floor_, rows, oversized,
                  hues, summary_);
      for (std::size_t k = 0; k < n; ++k) {
        if (oversized[k] > 0) {
          oversized_[k].push_back({frame_index, oversized[k] / predictors_[k].whole_area_px2});
        }
        // Smoothed as the running areas are, about the circle of hues.
        std::optional<double>& hue = predictors_[k].hue_deg;
        if (hues[k]) hue = hue ? *hue + 0.2 * std::remainder(*hues[k] - *hue, 360.0) : *hues[k];
      }
    } else if (options_.mode == TrackMode::kAruco) {
      aruco_.Detect(bgr, vehicles_, options_, predictors_, t, frame_index, rows);
    } else if (options_.mode == TrackMode::kAppearance) {
      appearance_.Detect(bgr, predictors_, t, frame_index, rows, summary_);
    } else {
      if (background_.size() != bgr.size()) {
        summary_.truncation =
            "frame " + std::to_string(frame_index) + " differs in size from the background";
        return false;
      }
      DetectMotion(bgr, background_, options_, predictors_, t, frame_index, rows, summary_);
    }
    Account(rows, t, frame_index);
    return true;
  }

  // After the last frame: the gaps still open are closed, and the
  // detector's checks of itself summarised.
  void Finish() {
    for (std::size_t k = 0; k < open_gaps_.size(); ++k) {
      if (open_gaps_[k]) summary_.gaps.push_back(*open_gaps_[k]);
    }
    if (options_.mode == TrackMode::kAppearance) appearance_.Finish(summary_);
    WarnOversized();
  }

  const std::vector<Predictor>& predictors() const { return predictors_; }

  // Appearance mode, after TrackBack: AppearanceDetector::ShiftOntoCentres.
  void ShiftOntoCentres(TrackResult& result) const {
    if (options_.mode == TrackMode::kAppearance) appearance_.ShiftOntoCentres(result.points);
  }

  // Appearance mode, after Finish: each vehicle started after the clip's
  // first frame followed backward from its start through the frames before
  // it (at most kMaxBackFrames, decoded again), its gap rows there filled
  // (AppearanceDetector::TrackBack), its gap and count brought up to date.
  void TrackBack(const ClipSource& source, TrackResult& result) {
    if (options_.mode != TrackMode::kAppearance) return;
    const std::size_t n = vehicles_.size();
    int latest = 0, earliest = std::numeric_limits<int>::max();
    for (std::size_t k = 0; k < n; ++k) {
      const int s = appearance_.StartFrame(k);
      if (s <= 0) continue;
      latest = std::max(latest, s);
      earliest = std::min(earliest, std::max(0, s - kMaxBackFrames));
    }
    if (latest == 0 || static_cast<std::size_t>(latest + 1) * n > result.points.size()) return;
    std::unique_ptr<Clip> clip = OpenClip(source);
    FrameReader reader(*clip);
    std::vector<cv::Mat> frames;
    int f = 0;
    for (const Decoded* next; f < latest && (next = reader.Next()) != nullptr; ++f) {
      if (f >= earliest) frames.push_back(next->bgr.clone());
    }
    if (f < latest) return;
    for (std::size_t k = 0; k < n; ++k) {
      const int s = appearance_.StartFrame(k);
      if (s <= 0) continue;
      const int filled = appearance_.TrackBack(k, frames, earliest, result.points);
      if (filled == 0) continue;
      summary_.found_frames[k] += filled;
      for (auto g = summary_.gaps.begin(); g != summary_.gaps.end(); ++g) {
        if (g->vehicle != static_cast<int>(k) || g->last_frame != s - 1) continue;
        g->last_frame = s - 1 - filled;
        if (g->last_frame < g->first_frame) {
          summary_.gaps.erase(g);
        } else {
          g->last_t_s = result.points[static_cast<std::size_t>(g->last_frame) * n + k].t_s;
        }
        break;
      }
    }
  }

 private:
  // A found vehicle's prediction and running area are updated and its gap
  // closed; a missing one's row loses its position and opens or extends a gap.
  void Account(std::vector<Detection>& rows, double t, int frame_index) {
    for (std::size_t k = 0; k < rows.size(); ++k) {
      Detection& r = rows[k];
      if (r.found()) {
        predictors_[k].Update({r.u_px, r.v_px}, t, frame_index);
        if (r.quality != TrackQuality::kMerged) {
          double& a = predictors_[k].area_px2;
          a = a > 0 ? 0.8 * a + 0.2 * r.area_px2 : r.area_px2;
        }
        if (r.quality == TrackQuality::kOk) {
          double& a = predictors_[k].whole_area_px2;
          a = a > 0 ? 0.8 * a + 0.2 * r.area_px2 : r.area_px2;
        }
        ++summary_.found_frames[k];
        if (open_gaps_[k]) {
          summary_.gaps.push_back(*open_gaps_[k]);
          open_gaps_[k].reset();
        }
      } else {
        r.u_px = r.v_px = kNaN;
        if (!open_gaps_[k]) {
          open_gaps_[k] = TrackGap{static_cast<int>(k), frame_index, frame_index, t, t};
        } else {
          open_gaps_[k]->last_frame = frame_index;
          open_gaps_[k]->last_t_s = t;
        }
      }
    }
  }

  // Colour mode: the frames where a region of a vehicle's colour was refused
  // as far larger than its own marker (DetectColor) said, naming it: its rows
  // there are gaps, or another region of the colour.
  void WarnOversized() {
    for (std::size_t k = 0; k < oversized_.size(); ++k) {
      const auto& refused = oversized_[k];
      if (refused.empty()) continue;
      std::vector<int> frames;
      double largest = 0.0;
      for (const auto& [frame, ratio] : refused) {
        frames.push_back(frame);
        largest = std::max(largest, ratio);
      }
      char buf[100];
      std::snprintf(buf, sizeof buf, "up to %.1f times its marker's area", largest);
      summary_.warnings.push_back(
          "vehicle '" + vehicles_[k].name + "': in " + FrameList(frames) +
          " a region of its marker colour " + buf +
          " lay where it was looked for and was refused (a gap there, unless another region "
          "of the colour was taken): something of a like hue (a hand, skin, a coloured object) "
          "touched or covered it; check the overlay there");
    }
  }

  const std::vector<VehicleToTrack>& vehicles_;
  const TrackerOptions& options_;
  TrackSummary& summary_;
  const cv::Mat background_;  // motion mode
  std::vector<Predictor> predictors_;
  std::vector<std::optional<TrackGap>> open_gaps_;
  ArucoDetector aruco_;  // ArUco mode
  FloorLook floor_;      // colour mode
  // Colour mode, per vehicle: (frame, its area over the marker's) of each
  // region refused as far larger than its marker.
  std::vector<std::vector<std::pair<int, double>>> oversized_;
  AppearanceDetector appearance_;
};

// Decoding stopped before the container's announced end (or at a frame that
// could not be tracked, summary.truncation saying why after `frames` good
// ones up to `last_t`): the summary says so and a "truncated" row per vehicle
// marks it. Otherwise nothing changes.
void MarkTruncation(int frames, double last_t, std::size_t n, TrackResult& result) {
  TrackSummary& summary = result.summary;
  if (summary.truncation.empty() &&
      !(summary.frames_in_container > 0 && frames < summary.frames_in_container)) {
    return;
  }
  summary.truncated = true;
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "decoding stopped after %d of the %d frames the container announces (last good "
                "t=%.6f s)%s%s; "
                "the file is cut short or damaged",
                frames, summary.frames_in_container, last_t, summary.truncation.empty() ? "" : ": ",
                summary.truncation.c_str());
  summary.truncation = buf;
  for (std::size_t k = 0; k < n; ++k) {
    Detection r;
    r.t_s = kNaN;
    r.frame = frames;
    r.vehicle = static_cast<int>(k);
    r.quality = TrackQuality::kTruncated;
    r.u_px = r.v_px = kNaN;
    result.points.push_back(r);
  }
}

// Throws core::InputError naming the first vehicle never found in `frames`
// frames, and how it was looked for.
void CheckAllFound(const std::string& video_path, const std::vector<VehicleToTrack>& vehicles,
                   const TrackerOptions& options, int frames, const TrackSummary& summary) {
  const std::size_t n = vehicles.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (summary.found_frames[k] == 0) {
      const std::string how =
          options.mode == TrackMode::kColor
              ? "no region of its marker colour " + ColorText(*vehicles[k].color) + " in any frame"
          : options.mode == TrackMode::kAruco
              ? "no ArUco tag (DICT_4X4_50) with id " + std::to_string(vehicles[k].aruco_id) +
                    " in any frame"
          : options.mode == TrackMode::kAppearance
              ? std::string("no whole object (not cut by the picture's edge) ") +
                    (vehicles[k].color ? "of the colour " + ColorText(*vehicles[k].color)
                                       : "unlike the clip's median background") +
                    " and at most 1.35 times the vehicle's stated size, other than the vehicles "
                    "already followed, in any frame (check its colour and size, or give its "
                    "start pixel with --init NAME:u,v@FRAME)"
              : "fewer than " + std::to_string(n) + " moving objects in every frame";
      throw core::InputError(video_path, 0, "vehicles[" + std::to_string(k) + "]",
                             "vehicle '" + vehicles[k].name + "' was never found in " +
                                 std::to_string(frames) + " frames: " + how);
    }
  }
}

// A vehicle found by its marker colour in fewer than half the frames read:
// most likely its colour is described wrongly and a few frames' stray pixels
// of that colour stood in for it (a puck described as blue that is grey,
// found in 1 of 33 frames); said, naming it, beside the gaps.
void WarnSeldomFound(const std::vector<VehicleToTrack>& vehicles, const TrackerOptions& options,
                     TrackSummary& summary) {
  if (options.mode != TrackMode::kColor) return;
  for (std::size_t k = 0; k < vehicles.size(); ++k) {
    const int found = summary.found_frames[k];
    if (!vehicles[k].color || found == 0 || 2 * found >= summary.frames_read) continue;
    summary.warnings.push_back("vehicle '" + vehicles[k].name +
                               "' was found by its marker colour " + ColorText(*vehicles[k].color) +
                               " in only " + std::to_string(found) + " of " +
                               std::to_string(summary.frames_read) +
                               " frames: its colour in the vehicles file may be wrong, check the "
                               "track on the overlay");
  }
}

}  // namespace

// "frames 3, 5-9 and 12" of a sorted list.
std::string FrameList(const std::vector<int>& frames) {
  std::string out;
  std::size_t runs = 0;
  for (std::size_t i = 0; i < frames.size();) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (runs > 0) out += ", ";
    if (runs == 6) {
      out += "...";
      break;
    }
    out += std::to_string(frames[i]);
    if (j > i) {
      out += '-';
      out += std::to_string(frames[j]);
    }
    ++runs;
    i = j + 1;
  }
  return (frames.size() > 1 ? "frames " : "frame ") + out;
}

void TrackerOptions::Check() const {
  auto bad = [](const char* field, const std::string& what) {
    throw core::InputError("", 0, field, what);
  };
  if (count < 1 || count > 6) bad("count", "expected 1 to 6 objects");
  if (!(foreground_threshold > 0 && foreground_threshold < 255))
    bad("foreground_threshold", "expected 0 < t < 255");
  if (!(min_area_px2 >= 1)) bad("min_area_px2", "expected >= 1");
  if (!(min_marker_area_px2 >= 1)) bad("min_marker_area_px2", "expected >= 1");
  if (!(max_hue_distance_deg > 0 && max_hue_distance_deg <= 180))
    bad("max_hue_distance_deg", "expected 0 < d <= 180");
  if (!(marker_grow_px >= 0 && marker_grow_px <= 50)) bad("marker_grow_px", "expected 0 to 50 px");
  if (!(gate_px > 0)) bad("gate_px", "expected > 0");
  if (!(max_area_ratio > 1)) bad("max_area_ratio", "expected > 1");
  if (background_samples < 3) bad("background_samples", "expected >= 3");
  if (!(min_speed_for_heading_mps >= 0)) bad("min_speed_for_heading_mps", "expected >= 0");
  if (!(search_radius_px == 0 || search_radius_px >= gate_px))
    bad("search_radius_px", "expected 0 (whole frame) or >= gate_px");
}

std::string TrackSummary::BriefReport() const {
  std::ostringstream s;
  s << frames_read << " frames";
  if (frames_in_container >= 0) s << " of " << frames_in_container;
  s << " (" << width_px << "x" << height_px;
  if (image_sequence) s << ", images";
  char took[32];
  std::snprintf(took, sizeof took, "%.2g", seconds);  // a wall-clock time: two figures
  s << ") in " << took << " s";
  if (seconds > 0) s << " (" << static_cast<int>(frames_read / seconds) << " frames/s)";
  s << "; found per vehicle:";
  for (std::size_t i = 0; i < found_frames.size(); ++i) {
    s << " " << found_frames[i];
    if (i < merged_frames.size() && merged_frames[i] > 0)
      s << " (" << merged_frames[i] << " merged)";
  }
  s << "; " << gaps.size() << " gap(s)";
  if (!time_source.empty()) s << "; times: " << time_source;
  if (truncated) s << "; TRUNCATED: " << truncation;
  return s.str();
}

namespace {

// One pass of the tracking loop over the clip (TrackVideo, without its check
// that every vehicle was found).
TrackResult TrackOnce(const ClipSource& source, const std::vector<VehicleToTrack>& vehicles,
                      const TrackerOptions& options,
                      const std::function<void(int, int)>& progress) {
  const auto started = std::chrono::steady_clock::now();
  const std::string video_path = source.Name();

  std::unique_ptr<Clip> clip = OpenClip(source);
  TrackResult result;
  TrackSummary& summary = result.summary;
  summary.frames_in_container = clip->info().frames;
  summary.image_sequence = clip->info().image_sequence;
  summary.time_source = clip->info().time_source;
  const double nominal_fps = clip->info().nominal_fps;  // playback rate of the overlay only
  const std::size_t n = vehicles.size();
  summary.found_frames.assign(n, 0);
  summary.merged_frames.assign(n, 0);

  cv::Mat background;
  const bool plain = std::any_of(vehicles.begin(), vehicles.end(),
                                 [](const VehicleToTrack& v) { return !v.color; });
  if (options.mode == TrackMode::kMotion || (options.mode == TrackMode::kAppearance && plain)) {
    background = MedianBackground(source, options.background_samples, summary.frames_in_container);
  }
  FrameTracker tracker(vehicles, options, std::move(background), summary);
  std::unique_ptr<Overlay> overlay;
  FrameReader reader(*clip);
  int frame_index = 0;
  double last_t = 0.0;
  for (const Decoded* next; (next = reader.Next()) != nullptr; ++frame_index) {
    const cv::Mat& bgr = next->bgr;
    if (frame_index == 0) {
      summary.width_px = bgr.cols;
      summary.height_px = bgr.rows;
      overlay = std::make_unique<Overlay>(options.overlay_path, nominal_fps, bgr.size());
    } else if (bgr.cols != summary.width_px || bgr.rows != summary.height_px) {
      summary.truncation = "frame " + std::to_string(frame_index) + " changes the image size";
      break;
    }
    const std::optional<double> t = next->t_s;
    if (!t) {
      summary.truncation = "frame " + std::to_string(frame_index) + " has no timestamp";
      break;
    }
    last_t = *t;
    std::vector<Detection> rows;
    if (!tracker.Track(bgr, *t, frame_index, rows)) break;
    if (overlay && overlay->enabled()) {
      cv::Mat drawn = bgr.clone();
      DrawTracks(drawn, rows, vehicles, tracker.predictors(), *t, frame_index,
                 options.image_from_floor);
      overlay->Write(drawn);
    }
    result.points.insert(result.points.end(), rows.begin(), rows.end());
    if (progress) progress(frame_index + 1, summary.frames_in_container);
  }
  summary.frames_read = frame_index;
  tracker.Finish();
  tracker.TrackBack(source, result);
  tracker.ShiftOntoCentres(result);
  std::stable_sort(summary.gaps.begin(), summary.gaps.end(),
                   [](const TrackGap& a, const TrackGap& b) {
                     return a.first_frame < b.first_frame ||
                            (a.first_frame == b.first_frame && a.vehicle < b.vehicle);
                   });
  if (frame_index == 0)
    throw core::InputError(video_path, 0, "", "the video has no decodable frame");
  MarkTruncation(frame_index, last_t, n, result);
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (overlay) {
    const bool all_found = std::find(summary.found_frames.begin(), summary.found_frames.end(), 0) ==
                           summary.found_frames.end();
    if (all_found) overlay->Commit();
  }
  return result;
}

}  // namespace

TrackResult TrackVideo(const ClipSource& source, const std::vector<VehicleToTrack>& vehicles,
                       const TrackerOptions& options,
                       const std::function<void(int, int)>& progress) {
  options.Check();
  CheckVehicles(source.Name(), vehicles, options);
  TrackResult result = TrackOnce(source, vehicles, options, progress);
  // A vehicle never found by its colour: its colour is likely described
  // wrongly. Followed by its looks instead (appearance mode, unlike the
  // background), and said.
  std::vector<VehicleToTrack> plain = vehicles;
  std::vector<std::string> lost;
  if (options.mode == TrackMode::kColor || options.mode == TrackMode::kAppearance) {
    for (std::size_t k = 0; k < vehicles.size(); ++k) {
      if (result.summary.found_frames[k] == 0 && vehicles[k].color) {
        lost.push_back("vehicle '" + vehicles[k].name + "' has no region of its marker colour " +
                       ColorText(*vehicles[k].color) + " in any frame");
        plain[k].color.reset();
      }
    }
  }
  if (!lost.empty()) {
    TrackerOptions looks = options;
    looks.mode = TrackMode::kAppearance;
    const double first_seconds = result.summary.seconds;
    result = TrackOnce(source, plain, looks, progress);
    result.summary.seconds += first_seconds;
    for (const std::string& what : lost) {
      result.summary.warnings.insert(
          result.summary.warnings.begin(),
          what +
              ": followed by its looks instead (appearance mode, unlike the clip's median "
              "background); its colour in the vehicles file is likely wrong, check the track "
              "on the overlay");
    }
    CheckAllFound(source.Name(), plain, looks, result.summary.frames_read, result.summary);
    return result;
  }
  CheckAllFound(source.Name(), vehicles, options, result.summary.frames_read, result.summary);
  WarnSeldomFound(vehicles, options, result.summary);
  return result;
}

}  // namespace crashlab::video
