// Stress clips crashlab makes itself from a real one (issue #23, item 6):
// datasets/real/pucks_collide (two air pucks, blue and red, 320x240, 29.97
// fps) and Tracker's hand marks of it, changed so that the looks stay real
// and the truth is known exactly:
//   edge cut     frames 3-32 cropped to the picture's columns 59-309 (the
//                crop's left edge 0.3 diameters left of the blue puck's first
//                mark, the right one short of the copyright text): both
//                pucks start cut by an edge; truth: the marks shifted;
//   jpeg 15 fps  the odd frames, resized to 240x180 (the same aspect) and
//                written as JPEG images of quality 60, at half the rate;
//                truth: the marks scaled by 0.75, their frames halved;
//   hand         a skin-toned, blurred hand (palm, four fingers, thumb and
//                arm, down from the top edge) over the blue puck in frames
//                4-14, covering it in about 7; truth: the marks; a mark under
//                the hand (a third of the puck's disc covered) may be a gap
//                or a flagged row, never an unflagged row 3 px off;
//   grey puck    the blue puck turned dark grey with a white centre, in
//                every frame (masked about its own pixels near its marks).
// Each is written as an image sequence (PNG; the JPEG clip's own JPEGs) and
// a Tracker project (stress.trk) holding the source's calibration mapped to
// the clip's pixels and the truth as its tracks, then tracked with crashlab's
// defaults (pipeline::Track) and a vehicles file with the teacher's own
// names (V1 the blue puck, V2 the red; none starts from the marks), in the
// ways each row names: their colours as written, none, or the grey puck
// without one or described by its old colour.
//
// Per hand-marked track, as bench/real_footage holds its clips: RMSE to the
// truth <= hypot(1.5 px, the marks' own scatter) (the scatter of the
// derived marks, so in the clip's pixels), 0 swaps, every truth frame
// tracked (a "merged" or "border" row within 3 px counts; an object cut by
// the edge may be a gap). The rows made to trip a check (the hand; the grey
// puck described as blue) pass so, or with a warning (or a refusal) naming
// the vehicle of the track that missed: a wrong track with no warning fails.
//
// Usage: stress_footage [--real DIR] [--keep DIR] [--verbose 1]
//   --real  the real-footage folder (datasets/real);
//   --keep  write the stress clips and their tracks there and keep them
//           (default: this run's scratch folder, removed);
//   exit 1 when a row misses its limit or the source clip is not found (the
//   suite runs it: ctest -R StressFootage -V).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bench/clip_frames.h"
#include "bench/flags.h"
#include "bench/footage_score.h"
#include "core/error.h"
#include "core/output_dir.h"
#include "core/scenario.h"
#include "pipeline/track.h"
#include "video/trk.h"

namespace {
namespace fs = std::filesystem;
using crashlab::video::TrkProject;
using Mark = crashlab::bench::Mark;
using crashlab::bench::Format;

constexpr char kVideo[] = "pucks_collide/videos/PucksCollide.mp4";
constexpr char kTrk[] = "pucks_collide/PucksCollide.trk";
constexpr char kTrkUnit[] = "cm";
constexpr char kVehicles[] = "datasets/vehicles/pucks.yaml";

// The real clip the stress clips are made from.
struct Source {
  std::vector<cv::Mat> frames;
  TrkProject project;
  std::vector<std::string> track_names;  // the marked tracks, blue then red
  std::vector<std::vector<Mark>> marks;  // theirs, OpenCV pixels
  double diameter_px = 0.0;              // the pucks' stated diameter in the picture
};

// A stress clip: its frames and, from the source's pixels, the map
// u' = scale (u + 1/2) - 1/2 - crop_u (Tracker's pixels scale about the
// picture's corner), frame' = (frame - first) / step.
struct Stress {
  std::string name;
  std::vector<cv::Mat> frames;
  bool jpeg = false;
  double scale = 1.0, crop_u = 0.0, crop_v = 0.0;
  int first = 0, step = 1;
  // Per track, the frames (the clip's) whose mark is under the hand.
  std::vector<std::set<int>> covered;
};

// One row: a stress clip tracked with its vehicles described one way.
struct Row {
  std::string clip, way;
  std::vector<std::string> colours;  // V1's, V2's ("": none)
  bool trips = false;                // made to trip a check: a warning may pass it
};

Source LoadSource(const fs::path& real) {
  Source s;
  s.frames = crashlab::bench::ClipFrames((real / kVideo).string());
  if (s.frames.empty()) {
    throw crashlab::core::InputError((real / kVideo).string(), 0, "", "no frames decoded");
  }
  crashlab::video::TrkOptions o;
  o.length_unit = kTrkUnit;
  s.project = crashlab::video::LoadTrk((real / kTrk).string(), o);
  const int w = s.frames[0].cols, h = s.frames[0].rows;
  for (const auto& t : s.project.tracks) {
    if (t.kind != "PointMass" || t.points.size() < 3) continue;
    s.track_names.push_back(t.name);
    s.marks.push_back(crashlab::bench::MarksOf(t, s.project, w, h));
  }
  const auto& c = s.project.coords.front();
  const double side_m = crashlab::core::LoadVehiclesFile(kVehicles).vehicles.front().length_m;
  s.diameter_px =
      side_m / s.project.metres_per_unit * c.xscale_px_per_unit * s.project.ScaleToVideo(w, h).x;
  return s;
}

// A track's position at `frame`: its marks interpolated (extrapolated from
// the nearest two beyond them).
cv::Point2d At(const std::vector<Mark>& marks, double frame) {
  std::size_t i = 1;
  while (i + 1 < marks.size() && marks[i].frame < frame) ++i;
  const Mark &a = marks[i - 1], &b = marks[i];
  const double t = (frame - a.frame) / (b.frame - a.frame);
  return {a.u + t * (b.u - a.u), a.v + t * (b.v - a.v)};
}

// Both pucks cut by the picture's edge in the first frame: the clip starts
// at the blue puck's first mark, its left edge 0.3 diameters left of it.
Stress EdgeCut(const Source& src) {
  Stress s;
  s.name = "edge cut";
  const Mark& first = src.marks[0].front();
  s.first = first.frame;
  s.crop_u = std::round(first.u - 0.3 * src.diameter_px);
  // The right edge short of the copyright text written down the picture's
  // right side (columns 311 on): no edge of an object but the pucks'.
  const cv::Rect window(static_cast<int>(s.crop_u), 0, 310 - static_cast<int>(s.crop_u),
                        src.frames[0].rows);
  for (std::size_t f = s.first; f < src.frames.size(); ++f) {
    s.frames.push_back(src.frames[f](window).clone());
  }
  return s;
}

// A school's old camera: 240x180 JPEGs of quality 60 at 15 fps (the odd
// frames: the marks are on frames 3, 7, ...).
Stress Jpeg(const Source& src) {
  Stress s;
  s.name = "jpeg 15 fps";
  s.jpeg = true;
  s.scale = 240.0 / src.frames[0].cols;
  s.first = 1;
  s.step = 2;
  for (std::size_t f = s.first; f < src.frames.size(); f += s.step) {
    cv::Mat small;
    cv::resize(src.frames[f], small, cv::Size(240, 180), 0, 0, cv::INTER_AREA);
    s.frames.push_back(small);
  }
  return s;
}

// Where the hand's palm is at `frame` (none outside frames 4-14): above the
// blue puck, drifting past it from behind, down from the top and back.
std::optional<cv::Point2d> PalmAt(const Source& src, int frame) {
  // The palm's height above the puck [diameters], frame by frame from 4.
  static const double kAbove[] = {3.0, 1.9, 0.8, 0.0, 0.0, 0.0, 0.0, 0.0, 0.8, 1.9, 3.0};
  if (frame < 4 || frame > 14) return std::nullopt;
  const cv::Point2d puck = At(src.marks[0], frame);
  const double d = src.diameter_px;
  return cv::Point2d(puck.x + 0.08 * d * (frame - 9), puck.y - kAbove[frame - 4] * d);
}

// A hand's opacity, 0-1, for a palm at `palm`, its fingers pointing down
// the picture and its arm up off the top edge; pucks `d` px across.
cv::Mat HandAlpha(cv::Size size, cv::Point2d palm, double d) {
  cv::Mat alpha(size, CV_32F, cv::Scalar(0));
  const auto ellipse = [&](cv::Point2d c, double a, double b, double angle_deg) {
    cv::ellipse(alpha, cv::RotatedRect(cv::Point2f(c), cv::Size2f(2 * a, 2 * b), angle_deg),
                cv::Scalar(1), cv::FILLED, cv::LINE_AA);
  };
  ellipse(palm, 0.8 * d, 0.65 * d, 0.0);
  const double spread[] = {-0.55, -0.18, 0.18, 0.55}, tilt[] = {8.0, 3.0, -3.0, -8.0};
  for (int i = 0; i < 4; ++i) {
    ellipse(palm + cv::Point2d(spread[i] * d, 1.0 * d), 0.16 * d, 0.5 * d, tilt[i]);
  }
  ellipse(palm + cv::Point2d(0.85 * d, 0.1 * d), 0.15 * d, 0.42 * d, -40.0);
  const std::vector<cv::Point> arm = {
      cv::Point(cvRound(palm.x - 0.6 * d), cvRound(palm.y)),
      cv::Point(cvRound(palm.x + 0.6 * d), cvRound(palm.y)),
      cv::Point(cvRound(palm.x + 0.9 * d), cvRound(palm.y - 8 * d)),
      cv::Point(cvRound(palm.x - 0.4 * d), cvRound(palm.y - 8 * d))};
  cv::fillConvexPoly(alpha, arm, cv::Scalar(1), cv::LINE_AA);
  // A camera's soft edge (the hand is out of focus and moving).
  cv::GaussianBlur(alpha, alpha, cv::Size(0, 0), 1.5);
  return alpha;
}

// The hand over the blue puck (see the header); the marks under it noted.
Stress Hand(const Source& src) {
  Stress s;
  s.name = "hand";
  s.covered.resize(src.marks.size());
  cv::RNG rng(23);  // fixed: the same clip every run
  for (int f = 0; f < static_cast<int>(src.frames.size()); ++f) {
    cv::Mat frame = src.frames[f].clone();
    if (const auto palm = PalmAt(src, f)) {
      const cv::Mat alpha = HandAlpha(frame.size(), *palm, src.diameter_px);
      // Skin (BGR) lit from above, its texture a blurred noise.
      cv::Mat skin(frame.size(), CV_32FC3, cv::Scalar(105, 140, 200));
      cv::Mat noise(frame.size(), CV_32FC3);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, 12.0);
      cv::GaussianBlur(noise, noise, cv::Size(0, 0), 2.0);
      skin += noise;
      cv::Mat f32, a3;
      frame.convertTo(f32, CV_32FC3);
      cv::merge(std::vector<cv::Mat>{alpha, alpha, alpha}, a3);
      f32 = f32.mul(cv::Scalar(1, 1, 1) - a3) + skin.mul(a3);
      f32.convertTo(frame, CV_8UC3);
      for (std::size_t k = 0; k < src.marks.size(); ++k) {
        for (const Mark& m : src.marks[k]) {
          if (m.frame != f) continue;
          // Under the hand: a third of the puck's disc covered.
          cv::Mat disc(frame.size(), CV_8U, cv::Scalar(0));
          cv::circle(disc, cv::Point(cvRound(m.u), cvRound(m.v)), cvRound(0.5 * src.diameter_px),
                     cv::Scalar(255), cv::FILLED);
          const double covered = cv::mean(alpha > 0.5, disc)[0] / 255.0;
          if (covered > 1.0 / 3.0) s.covered[k].insert(f);
        }
      }
    }
    s.frames.push_back(frame);
  }
  return s;
}

// The blue puck dark grey with a white centre: its pixels (the bright ones
// within a radius and a half of the puck's centre, found about the
// interpolated marks, nearer it than the red puck) turned grey at 45 % of
// their brightness, a white disc a fifth of the diameter across at the centre.
Stress Grey(const Source& src) {
  Stress s;
  s.name = "grey puck";
  const double r = 0.5 * src.diameter_px;
  for (int f = 0; f < static_cast<int>(src.frames.size()); ++f) {
    cv::Mat frame = src.frames[f].clone(), grey;
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
    const cv::Point2d other = At(src.marks[1], f);
    // The puck's own centre: the mean of its bright pixels, three times over
    // (the marks interpolated across the impact miss it by a few px).
    cv::Point2d c = At(src.marks[0], f);
    for (int it = 0; it < 3; ++it) {
      cv::Point2d sum(0, 0);
      int n = 0;
      for (int v = std::max(0, cvFloor(c.y - 1.5 * r));
           v < std::min(frame.rows, cvCeil(c.y + 1.5 * r)); ++v) {
        for (int u = std::max(0, cvFloor(c.x - 1.5 * r));
             u < std::min(frame.cols, cvCeil(c.x + 1.5 * r)); ++u) {
          const cv::Point2d p(u, v);
          if (cv::norm(p - c) > 1.5 * r || cv::norm(p - c) > cv::norm(p - other)) continue;
          if (grey.at<uchar>(v, u) < 60) continue;
          sum += p;
          ++n;
        }
      }
      if (n > 0) c = sum / n;
    }
    for (int v = 0; v < frame.rows; ++v) {
      for (int u = 0; u < frame.cols; ++u) {
        const cv::Point2d p(u, v);
        const double d = cv::norm(p - c);
        if (d > r + 4.0 || d > cv::norm(p - other)) continue;
        const auto g = static_cast<uchar>(d < 0.2 * r ? 235 : 0.45 * grey.at<uchar>(v, u));
        frame.at<cv::Vec3b>(v, u) = {g, g, g};
      }
    }
    s.frames.push_back(frame);
  }
  return s;
}

// A source mark in the stress clip's pixels and frames; false where the
// clip does not hold its frame.
bool MapMark(const Stress& s, const Mark& m, Mark* out) {
  const int df = m.frame - s.first;
  if (df < 0 || df % s.step != 0 || df / s.step >= static_cast<int>(s.frames.size())) return false;
  *out = {df / s.step, s.scale * (m.u + 0.5) - 0.5 - s.crop_u,
          s.scale * (m.v + 0.5) - 0.5 - s.crop_v};
  return true;
}

// Tracker's XML (video/trk.h reads it): a property of `type` holding
// `inner` (a value, or other properties); one holding an object of
// org.opensourcephysics's class `cls`.
std::string Property(const std::string& name, const std::string& type, const std::string& inner) {
  std::string xml = "<property name=\"";
  xml += name;
  xml += "\" type=\"";
  xml += type;
  xml += "\">";
  xml += inner;
  xml += "</property>\n";
  return xml;
}
std::string ObjectProperty(const std::string& name, const std::string& cls,
                           const std::string& inner) {
  return Property(name, "object",
                  "\n<object class=\"org.opensourcephysics." + cls + "\">\n" + inner + "</object>");
}

// The Tracker project of `s`: the source's calibration and the truth in the
// clip's pixels (Tracker's convention), its frames the images `first_image`...
std::string StressTrk(const Stress& s, const Source& src, const std::string& first_image) {
  const auto& c = src.project.coords.front();
  const auto number = [](double x) { return Format("%.17g", x); };
  std::string tracks;
  for (std::size_t t = 0; t < src.marks.size(); ++t) {
    std::string points;
    for (const Mark& m : src.marks[t]) {
      Mark d;
      if (!MapMark(s, m, &d)) continue;
      const double k = crashlab::video::kTrackerPixelOffsetPx;
      points += ObjectProperty(
          std::string(1, '[') + std::to_string(d.frame) + ']',
          "cabrillo.tracker.PointMass$FrameData",
          Property("x", "double", number(d.u + k)) + Property("y", "double", number(d.v + k)));
    }
    tracks += ObjectProperty("item", "cabrillo.tracker.PointMass",
                             Property("name", "string", src.track_names[t]) +
                                 Property("framedata", "array", std::string(1, '\n') + points));
  }
  const std::string frame0 =
      ObjectProperty("[0]", "media.core.ImageCoordSystem$FrameData",
                     Property("xorigin", "double", number(s.scale * c.xorigin_px - s.crop_u)) +
                         Property("yorigin", "double", number(s.scale * c.yorigin_px - s.crop_v)) +
                         Property("angle", "double", number(c.angle_rad * 180.0 / M_PI)) +
                         Property("xscale", "double", number(s.scale * c.xscale_px_per_unit)) +
                         Property("yscale", "double", number(s.scale * c.yscale_px_per_unit)));
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<object class=\"org.opensourcephysics.cabrillo.tracker.TrackerPanel\">\n" +
         Property("width", "double", number(s.frames[0].cols)) +
         Property("height", "double", number(s.frames[0].rows)) +
         Property("length_unit", "string", src.project.length_unit) +
         ObjectProperty("videoclip", "media.core.VideoClip",
                        ObjectProperty("video", "media.core.ImageVideo",
                                       Property("path", "string", first_image)) +
                            Property("startframe", "int", "0")) +
         ObjectProperty(
             "clipcontrol", "media.core.StepperClipControl",
             Property("delta_t", "double", number(1000 * src.project.delta_t_s * s.step))) +
         ObjectProperty("coords", "media.core.ImageCoordSystem",
                        Property("framedata", "array", std::string(1, '\n') + frame0)) +
         Property("tracks", "collection", std::string(1, '\n') + tracks) + "</object>\n";
}

// The clip as images in `dir` (frame000.png ...) and stress.trk beside them,
// so a teacher could open it in Tracker. The images' pattern.
std::string WriteStress(const Stress& s, const Source& src, const fs::path& dir) {
  fs::create_directories(dir);
  const std::string ext = s.jpeg ? ".jpg" : ".png";
  const std::vector<int> params = s.jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 60}
                                         : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 1};
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    std::vector<uchar> bytes;
    cv::imencode(ext, s.frames[f], bytes, params);
    const fs::path path = dir / ("frame" + Format("%03.0f", static_cast<double>(f)) + ext);
    crashlab::core::WriteOutputFile(path, std::string(bytes.begin(), bytes.end()), path.string());
  }
  const fs::path trk = dir / "stress.trk";
  crashlab::core::WriteOutputFile(trk, StressTrk(s, src, "frame000" + ext), trk.string());
  return (dir / ("frame%03d" + ext)).string();
}

// One track of a row scored: the line printed, the table's row, passed or not.
struct TrackRow {
  std::string table;
  bool pass = false;
};

// Track `k` of `s` (truth `marks`) against `out`'s rows (see the header).
TrackRow ScoreRow(const Stress& s, const Row& row, std::size_t k, const std::string& track_name,
                  const std::vector<std::vector<Mark>>& truth,
                  const crashlab::pipeline::TrackOutput& out) {
  crashlab::bench::Rows rows;
  for (const auto& d : out.result.points) rows[{d.vehicle, d.frame}] = &d;
  std::vector<Mark> whole, under;
  for (const Mark& m : truth[k]) {
    (k < s.covered.size() && s.covered[k].count(m.frame) ? under : whole).push_back(m);
  }
  const int w = out.result.summary.width_px, h = out.result.summary.height_px;
  const crashlab::bench::Score sc = crashlab::bench::ScoreTrack(
      whole, rows, static_cast<int>(out.names.size()), out.result.summary.measured_size_px, w, h);
  // Under the hand: a gap or a flagged row is honest; an unflagged row off
  // the mark is a wrong position.
  int wrong = 0;
  for (const Mark& m : under) {
    const auto it = rows.find({sc.vehicle, m.frame});
    if (it != rows.end() && it->second->quality == crashlab::video::TrackQuality::kOk &&
        std::hypot(it->second->u_px - m.u, it->second->v_px - m.v) > 3.0) {
      ++wrong;
    }
  }
  const double scatter = crashlab::bench::MarksScatter(
      truth[k], crashlab::bench::ClosestFrame(truth[0], truth[1]), 1, false);
  const double limit = std::hypot(1.5, scatter);
  // A vehicle described by a colour must follow its own puck (V1 the blue
  // one); described by looks alone, either name is right.
  const bool described = !row.colours[0].empty() || !row.colours[1].empty();
  const bool identity = sc.vehicle >= 0 && (!described || sc.vehicle == static_cast<int>(k));
  const bool correct =
      identity && sc.rmse_px <= limit && sc.swaps == 0 && sc.missing == 0 && wrong == 0;
  const std::string vehicle = out.names[k];
  bool named = false;
  for (const std::string& warning : out.warnings) {
    named = named || warning.find("vehicle '" + vehicle + "'") != std::string::npos;
  }
  TrackRow r;
  r.pass = correct || (row.trips && named);
  const std::string followed =
      sc.vehicle >= 0 ? out.names[static_cast<std::size_t>(sc.vehicle)] : std::string(1, '-');
  std::printf(
      "  %-13s %-8s -> %-3s RMSE %5.2f px (limit %.2f = hypot(1.5, scatter %.2f)), %2d marks, %d "
      "merged/border, %d cut, %zu under the hand (%d wrong), %d swaps, %d not tracked%s  %s\n",
      row.way.c_str(), track_name.c_str(), followed.c_str(), sc.rmse_px, limit, scatter,
      sc.compared, sc.merged, sc.cut, under.size(), wrong, sc.swaps, sc.missing,
      identity ? "" : (", should be " + vehicle).c_str(),
      correct  ? "ok"
      : r.pass ? "ok (warned, naming it)"
               : "FAIL");
  r.table = "| " + s.name + " | " + row.way + " | " + track_name + " | " + followed + " | " +
            Format("%.2f", sc.rmse_px) + " | " + Format("%.2f", limit) + " | " +
            std::to_string(sc.compared) + " | " + std::to_string(sc.merged) + " | " +
            std::to_string(sc.cut) + " | " + std::to_string(under.size()) + " (" +
            std::to_string(wrong) + " wrong) | " + std::to_string(sc.swaps) + " | " +
            std::to_string(sc.missing) + " | " + (named ? "yes" : "no") + " | " +
            (correct  ? "pass"
             : r.pass ? "pass (warned)"
                      : "FAIL") +
            " |";
  return r;
}

// One row: the clip in `dir` tracked with its vehicles described as the row
// says; its tracks' table rows appended to `table`; whether all pass.
bool RunRow(const Stress& s, const Source& src, const std::string& images, const fs::path& dir,
            const Row& row, std::vector<std::string>* table) {
  const fs::path vehicles = dir / "vehicles.yaml";
  crashlab::bench::WriteVehicles(crashlab::core::LoadVehiclesFile(kVehicles), {"V1", "V2"},
                                 row.colours, 1.0, vehicles);
  crashlab::pipeline::TrackOptions o;
  o.video = images;
  o.trk = (dir / "stress.trk").string();
  o.vehicles = vehicles.string();
  o.out = (dir / ("tracks " + row.way)).string();
  fs::remove_all(o.out);
  crashlab::pipeline::TrackOutput out;
  try {
    out = crashlab::pipeline::Track(o, {});
  } catch (const crashlab::core::InputError& e) {
    // Refused, naming the vehicle: not silent, so a row made to trip passes.
    const bool named = row.trips && std::string(e.what()).find("vehicle '") != std::string::npos;
    std::printf("  %-13s refused: %s  %s\n", row.way.c_str(), e.what(),
                named ? "ok (named)" : "FAIL");
    table->push_back("| " + s.name + " | " + row.way + " | (refused) | | | | | | | | | | yes | " +
                     (named ? "pass (refused, naming it)" : "FAIL") + " |");
    return named;
  }
  const TrkProject project = crashlab::video::LoadTrk(o.trk);
  const int w = out.result.summary.width_px, h = out.result.summary.height_px;
  std::vector<std::vector<Mark>> truth;
  for (const std::string& name : src.track_names) {
    truth.push_back(crashlab::bench::MarksOf(*project.FindTrack(name), project, w, h));
  }
  bool ok = true;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const TrackRow r = ScoreRow(s, row, k, src.track_names[k], truth, out);
    table->push_back(r.table);
    ok = r.pass && ok;
  }
  for (const std::string& warning : out.warnings) {
    std::printf("  %-13s warning: %s\n", "", warning.c_str());
  }
  return ok;
}

constexpr char kUsage[] =
    "Usage: stress_footage [--real DIR] [--keep DIR] [--verbose 1]\n"
    "Stress clips made from datasets/real/pucks_collide (an edge cut, 240x180 JPEG at 15 fps,\n"
    "a hand over a puck, a puck of another look), tracked with defaults against its hand\n"
    "marks. --keep DIR keeps the clips and their tracks there. Exit 1 past a limit.\n";

}  // namespace

int main(int argc, char** argv) {
  fs::path real = "datasets/real", keep;
  const auto set = [&](const std::string& flag, const std::string& value) {
    if (flag == "--real") {
      real = value;
    } else if (flag == "--keep") {
      keep = value;
    } else if (flag == "--verbose") {
      crashlab::bench::g_print_marks = value != "0";
    } else {
      return false;
    }
    return true;
  };
  crashlab::bench::ParseFlags(argc, argv, kUsage, set);
  const std::vector<std::string> colours = {"blue", "red"}, none = {"", ""};
  const std::vector<Row> rows = {
      // One a line (clang-format would pack them), as the table prints them.
      // clang-format off
      {"edge cut", "colours", colours},
      {"edge cut", "no colour", none},
      {"jpeg 15 fps", "colours", colours},
      {"jpeg 15 fps", "no colour", none},
      {"hand", "colours", colours, true},
      {"hand", "no colour", none, true},
      {"grey puck", "it plain", {"", "red"}},
      {"grey puck", "no colour", none},
      {"grey puck", "it as blue", colours, true},
      // clang-format on
  };
  const fs::path base = keep.empty() ? crashlab::bench::Scratch() : keep;
  bool ok = true;
  std::vector<std::string> table;
  try {
    const Source src = LoadSource(real);
    for (const Stress& s : {EdgeCut(src), Jpeg(src), Hand(src), Grey(src)}) {
      const fs::path dir = base / s.name;
      const std::string images = WriteStress(s, src, dir);
      std::printf("%s (%zu frames %dx%d)\n", s.name.c_str(), s.frames.size(), s.frames[0].cols,
                  s.frames[0].rows);
      for (const Row& row : rows) {
        if (row.clip != s.name) continue;
        ok = RunRow(s, src, images, dir, row, &table) && ok;
      }
    }
  } catch (const std::exception& e) {
    std::printf("ERROR %s\n", e.what());
    ok = false;
  }
  std::printf(
      "\n| clip | vehicles | track | followed by | RMSE [px] | limit [px] | marks | merged/border "
      "| cut | under the hand | swaps | not tracked | warning naming it | result |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& line : table) std::printf("%s\n", line.c_str());
  if (keep.empty()) {
    std::error_code ec;
    fs::remove_all(crashlab::bench::Scratch(), ec);
  }
  return ok ? 0 : 1;
}
