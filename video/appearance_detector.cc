// Appearance mode: objects followed by their looks, each found by its own
// description (a colour, or none), in the first frame where it is whole, and
// then followed by its own template (docs/tracking.md, "Appearance mode").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/error.h"
#include "video/tracker_internal.h"

namespace crashlab::video {
namespace {

// A template's side, in object diameters: the object and a rim of floor.
constexpr double kTemplateDiameters = 1.2;
// Below this normalised correlation the object is not in its window.
constexpr double kMinScore = 0.35;
// Above this the template takes in a little of the new view.
constexpr double kUpdateScore = 0.5;
constexpr double kTemplateRate = 0.2;
// Two objects closer than this many diameters touch: "merged".
constexpr double kTouchDiameters = 1.1;
// Another object's peak is not taken within this many diameters of one chosen.
constexpr double kExclusionDiameters = 0.75;
// The prediction's pull: the score loses this much at the window's edge.
constexpr double kPriorWeight = 0.2;
// A found object is searched for first within this many diameters (plus
// three times its last miss) of its prediction.
constexpr double kNarrowDiameters = 0.1;
// The symmetry that centres an object is taken over this many diameters.
constexpr double kSymmetryDiameters = 0.55;
// A match whose template peak lies farther than this many diameters from the
// object's centre of symmetry has drifted: re-centred, and counted.
constexpr double kDriftDiameters = 0.08;
// A found object less asymmetric than this (Asymmetry: 0 symmetric, about 1
// unstructured) is re-centred on its symmetry every frame.
constexpr double kMaxAsymmetry = 0.3;
// The checks say so when more than this share of a vehicle's frames fails.
constexpr double kWarnShare = 0.2;
// A found object not kept on its centre is moved onto it when it shows its
// centre (ShiftOntoCentres) in at least this many frames.
constexpr std::size_t kMinCentredFrames = 3;

cv::Point2d SubPixelPeak(const cv::Mat& response, cv::Point peak) {
  cv::Point2d p(peak.x, peak.y);
  const auto offset = [](double a, double b, double c) {
    const double d = a - 2.0 * b + c;
    return d < 0.0 ? std::clamp(0.5 * (a - c) / d, -0.5, 0.5) : 0.0;
  };
  if (peak.x > 0 && peak.x + 1 < response.cols) {
    p.x += offset(response.at<float>(peak.y, peak.x - 1), response.at<float>(peak.y, peak.x),
                  response.at<float>(peak.y, peak.x + 1));
  }
  if (peak.y > 0 && peak.y + 1 < response.rows) {
    p.y += offset(response.at<float>(peak.y - 1, peak.x), response.at<float>(peak.y, peak.x),
                  response.at<float>(peak.y + 1, peak.x));
  }
  return p;
}

// The pixels that may be vehicle `v`: of its colour, else unlike the
// background.
// A plain round object's region holds a disc at least this share of its
// stated size across.
constexpr double kMinDiscOfStated = 0.6;
// The disc is the object in a region at most this many times its stated
// size across (a puck and its shadow, blur or the finger that pushed it; not
// a banner of text, a wall, a person).
constexpr double kMaxRegionOfDisc = 2.0;
// A round object's region is round: its box's sides within this ratio (the
// aspect VehicleToTrack::round() takes for round).
constexpr double kRoundAspect = 0.8;

cv::Mat CandidateMask(const cv::Mat& bgr, const VehicleToTrack& v, const cv::Mat& background,
                      double foreground_threshold) {
  cv::Mat mask;
  if (v.color) {
    const ColorRange& c = *v.color;
    cv::Mat hsv;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    double h0 = c.hue_min_deg, h1 = c.hue_max_deg;
    if (c.hue_center_deg) {  // a named colour: within 30 degrees of it
      h0 = *c.hue_center_deg - 30.0;
      h1 = *c.hue_center_deg + 30.0;
    }
    const double s0 = std::max(c.saturation_min, kSatMin) * 255.0;
    const double v0 = std::max(c.value_min, kValMin) * 255.0;
    const double s1 = c.saturation_max * 255.0, v1 = c.value_max * 255.0;
    const auto range = [&](double a, double b) {
      cv::Mat m;
      cv::inRange(hsv, cv::Scalar(a / 2.0, s0, v0), cv::Scalar(b / 2.0, s1, v1), m);
      return m;
    };
    if (h0 < 0.0) {
      mask = range(0.0, h1) | range(h0 + 360.0, 360.0);
    } else if (h1 > 360.0) {
      mask = range(h0, 360.0) | range(0.0, h1 - 360.0);
    } else {
      mask = range(h0, h1);
    }
  } else {
    cv::Mat diff;
    cv::absdiff(bgr, background, diff);
    std::vector<cv::Mat> ch;
    cv::split(diff, ch);
    mask = cv::max(cv::max(ch[0], ch[1]), ch[2]) > foreground_threshold;
  }
  return mask;
}

// The point within +-range px of `guess` about which the features within
// `radius` are most nearly point-symmetric (a disc, a box, a cap on a box):
// the object's centre, which a colour region's centroid is not when light
// falls on the object unevenly, and which a template carries along. Sub-pixel
// by a parabola through the best cost and its neighbours.
cv::Point2d SymmetricCentre(const cv::Mat& features, cv::Point2d guess, double radius, int range,
                            double* asymmetry = nullptr) {
  const int r = std::max(2, static_cast<int>(std::lround(radius)));
  const cv::Point g(cvRound(guess.x), cvRound(guess.y));
  const int side = 2 * range + 1;
  cv::Mat cost(side, side, CV_64F, cv::Scalar(1e9));
  // Every other pixel of the half disc: enough for the sum.
  const int step = r > 24 ? 2 : 1;
  for (int dy = -range; dy <= range; ++dy) {
    for (int dx = -range; dx <= range; ++dx) {
      const cv::Point c = g + cv::Point(dx, dy);
      if (c.x - r < 0 || c.y - r < 0 || c.x + r >= features.cols || c.y + r >= features.rows)
        continue;
      double diff = 0.0, energy = 0.0;
      for (int y = 0; y <= r; y += step) {
        for (int x = (y == 0 ? 1 : -r); x <= r; x += step) {
          if (x * x + y * y > r * r) continue;
          const float a = features.at<float>(c.y + y, c.x + x);
          const float b = features.at<float>(c.y - y, c.x - x);
          diff += (a - b) * (a - b);
          energy += a * a + b * b;
        }
      }
      cost.at<double>(dy + range, dx + range) = energy > 0 ? diff / energy : 1e9;
    }
  }
  cv::Point best;
  double least = 0.0;
  cv::minMaxLoc(cost, &least, nullptr, &best, nullptr);
  if (asymmetry != nullptr) *asymmetry = least;
  if (least >= 1e9) return guess;  // too near the frame's edge to tell
  cv::Point2d out(g.x + best.x - range, g.y + best.y - range);
  const auto offset = [](double a, double b, double c) {
    const double d = a - 2.0 * b + c;
    return d > 0.0 ? std::clamp(0.5 * (a - c) / d, -0.5, 0.5) : 0.0;
  };
  if (best.x > 0 && best.x + 1 < side) {
    out.x += offset(cost.at<double>(best.y, best.x - 1), cost.at<double>(best.y, best.x),
                    cost.at<double>(best.y, best.x + 1));
  }
  if (best.y > 0 && best.y + 1 < side) {
    out.y += offset(cost.at<double>(best.y - 1, best.x), cost.at<double>(best.y, best.x),
                    cost.at<double>(best.y + 1, best.x));
  }
  return out;
}

// How far the features within `radius` of `c` are from point symmetry:
// sum (a - b)^2 over pairs of opposite pixels, over their summed squared
// deviations from the disc's mean: 0 for a symmetric object, about 1 for an
// unstructured one. 1 when too near the frame's edge to tell.
double Asymmetry(const cv::Mat& features, cv::Point2d c, double radius) {
  const int r = std::max(2, static_cast<int>(std::lround(radius)));
  const cv::Point g(cvRound(c.x), cvRound(c.y));
  if (g.x - r < 0 || g.y - r < 0 || g.x + r >= features.cols || g.y + r >= features.rows)
    return 1.0;
  double sum = 0.0;
  int count = 0;
  for (int y = -r; y <= r; ++y) {
    for (int x = -r; x <= r; ++x) {
      if (x * x + y * y > r * r) continue;
      sum += features.at<float>(g.y + y, g.x + x);
      ++count;
    }
  }
  const double mean = sum / count;
  double diff = 0.0, spread = 0.0;
  for (int y = 0; y <= r; ++y) {
    for (int x = (y == 0 ? 1 : -r); x <= r; ++x) {
      if (x * x + y * y > r * r) continue;
      const double a = features.at<float>(g.y + y, g.x + x) - mean;
      const double b = features.at<float>(g.y - y, g.x - x) - mean;
      diff += (a - b) * (a - b);
      spread += a * a + b * b;
    }
  }
  return spread > 0.0 ? diff / spread : 1.0;
}

// A template's size for an object of `extent`: the object and a rim of
// floor, odd sides.
cv::Size TemplateSize(cv::Size2d extent) {
  const auto odd = [](double s) {
    return std::max(7, static_cast<int>(std::lround(kTemplateDiameters * s)) | 1);
  };
  return {odd(extent.width), odd(extent.height)};
}
}  // namespace

// What the templates are made of: the grey image, smoothed a little (the
// normalised correlation discounts a change of brightness and contrast: a
// puck that turns from green to white in a bright patch of floor keeps its
// pattern in grey, where a colour template loses it).
cv::Mat Features(const cv::Mat& bgr) {
  cv::Mat grey, out;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(out, CV_32F);
  cv::GaussianBlur(out, out, {0, 0}, 1.0);
  return out;
}

// The features of `rect` of the frame: computed over it and a margin (then
// equal to the whole frame's there), since a window is all a frame needs.
cv::Mat FeaturesOf(const cv::Mat& bgr, cv::Rect rect) {
  constexpr int kMargin = 4;  // the smoothing's reach
  const cv::Rect grown = cv::Rect(rect.x - kMargin, rect.y - kMargin, rect.width + 2 * kMargin,
                                  rect.height + 2 * kMargin) &
                         cv::Rect(0, 0, bgr.cols, bgr.rows);
  return Features(bgr(grown))(rect - grown.tl());
}

cv::Size2d MeasuredExtent(std::optional<cv::Size2d> region, const VehicleToTrack& v) {
  const double stated_px = v.size_px;
  if (!region) {
    const double s = stated_px > 0 ? stated_px : 20.0;
    return {s, v.round() ? s : std::max(7.0, v.aspect * s)};
  }
  if (stated_px <= 0.0) return *region;
  const double d = std::max(region->width, region->height);
  // A round object (a puck: its colour is itself) found smaller than most of
  // its stated size is seen through uneven light: the stated size is the
  // better measure.
  if (v.round() && d < 0.8 * stated_px && d > 0.6 * stated_px) return {stated_px, stated_px};
  const double cap = kMaxSizeOverStated * stated_px;
  return {std::min(region->width, cap), std::min(region->height, cap)};
}

bool Whole(cv::Point2d c, cv::Size2d extent, cv::Size size) {
  const double mx = 0.5 * extent.width + 1.0, my = 0.5 * extent.height + 1.0;
  return c.x >= mx && c.y >= my && c.x <= size.width - 1 - mx && c.y <= size.height - 1 - my;
}

AppearanceDetector::AppearanceDetector(const std::vector<VehicleToTrack>& vehicles,
                                       const TrackerOptions& options, cv::Mat background)
    : vehicles_(vehicles),
      options_(options),
      background_(std::move(background)),
      masks_(vehicles.size()),
      start_frame_(vehicles.size(), -1),
      diameter_px_(vehicles.size(), 0.0),
      extent_px_(vehicles.size()),
      tsize_(vehicles.size()),
      recentre_(vehicles.size(), false),
      starts_(vehicles.size()),
      templates_(vehicles.size()),
      start_templates_(vehicles.size()),
      score_(vehicles.size(), 0.0),
      weak_frames_(vehicles.size()),
      drift_frames_(vehicles.size()),
      worst_drift_px_(vehicles.size(), 0.0),
      waiting_since_(vehicles.size(), -1),
      naming_(vehicles.size(), TrackNaming::kGiven),
      centre_offsets_(vehicles.size()),
      miss_px_(vehicles.size(), -1.0) {}

std::vector<AppearanceDetector::Candidate> AppearanceDetector::FindObjects(const cv::Mat& bgr,
                                                                           std::size_t k) {
  const double expected = vehicles_[k].size_px;
  const double scale = expected > 0 ? expected : 20.0;
  cv::Mat mask = CandidateMask(bgr, vehicles_[k], background_, options_.foreground_threshold);
  // A marker with an uncoloured middle (a ring, a logo) is closed, and its
  // holes filled (outer contours), so that its region is the whole object.
  // A plain round object's region, unlike the background, is whole already:
  // closed as widely it would join its shadow, a hand beside it or a ghost
  // of the background, and be dropped as too large or cut by the edge.
  const bool plain_round = !vehicles_[k].color && vehicles_[k].round();
  const int r = std::max(1, static_cast<int>(std::lround(scale / (plain_round ? 40 : 10))));
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1}));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  struct Blob {
    cv::Rect box;
    double area = 0.0;
    cv::Point2d moment;  // area-weighted centre
    std::vector<cv::Point> outline;
    double disc_r = 0.0;  // the largest disc inside it (plain round objects)
    cv::Point2d disc_centre;
  };
  std::vector<Blob> blobs;
  for (const auto& c : contours) {
    const cv::Moments m = cv::moments(c);
    if (m.m00 < options_.min_area_px2) continue;
    Blob b{cv::boundingRect(c), m.m00, {m.m10, m.m01}, c, 0.0, {}};
    if (plain_round) {
      // The largest disc inside the region, holes filled: the object itself
      // where its region holds more (its shadow, motion blur, the finger
      // that pushed it), and nothing round in a hand or a smear.
      cv::Mat inside = cv::Mat::zeros(b.box.height + 2, b.box.width + 2, CV_8U);
      cv::drawContours(inside, std::vector<std::vector<cv::Point>>{c}, 0, 255, cv::FILLED,
                       cv::LINE_8, cv::noArray(), 0, {1 - b.box.x, 1 - b.box.y});
      cv::Mat dist;
      cv::distanceTransform(inside, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      cv::Point at;
      cv::minMaxLoc(dist, nullptr, &b.disc_r, nullptr, &at);
      b.disc_centre = cv::Point2d(at.x - 1 + b.box.x, at.y - 1 + b.box.y);
    }
    blobs.push_back(std::move(b));
  }
  // A logo that reaches the object's rim splits its colour into pieces: the
  // pieces close together whose union is no larger than the object are one.
  const double join = 0.15 * scale;
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t a = 0; a < blobs.size() && !merged; ++a) {
      for (std::size_t b = a + 1; b < blobs.size() && !merged; ++b) {
        const cv::Rect grown(blobs[a].box.x - cvRound(join), blobs[a].box.y - cvRound(join),
                             blobs[a].box.width + 2 * cvRound(join),
                             blobs[a].box.height + 2 * cvRound(join));
        const cv::Rect u = blobs[a].box | blobs[b].box;
        if ((grown & blobs[b].box).area() == 0) continue;
        if (expected > 0 && std::max(u.width, u.height) > kMaxSizeOverStated * expected) continue;
        blobs[a].box = u;
        blobs[a].area += blobs[b].area;
        blobs[a].moment += blobs[b].moment;
        blobs[a].outline.insert(blobs[a].outline.end(), blobs[b].outline.begin(),
                                blobs[b].outline.end());
        if (blobs[b].disc_r > blobs[a].disc_r) {
          blobs[a].disc_r = blobs[b].disc_r;
          blobs[a].disc_centre = blobs[b].disc_centre;
        }
        blobs.erase(blobs.begin() + static_cast<long>(b));
        merged = true;
      }
    }
  }
  std::vector<Candidate> found;
  for (const Blob& b : blobs) {
    const cv::Rect& box = b.box;
    // Cut by the picture's edge: not whole, so neither its centre nor its
    // looks are known yet.
    if (box.x == 0 || box.y == 0 || box.x + box.width >= bgr.cols ||
        box.y + box.height >= bgr.rows) {
      continue;
    }
    const double w = box.width, h = box.height, d = std::max(w, h);
    // A plain round object holds a disc of most of its stated size (stated
    // 25 % too large, 0.8 of it) and no larger than the largest it may be.
    const bool disc = !plain_round || expected <= 0 ||
                      (2.0 * b.disc_r >= kMinDiscOfStated * expected &&
                       2.0 * b.disc_r <= kMaxSizeOverStated * expected);
    if (plain_round && disc && expected > 0 &&
        (d > kMaxSizeOverStated * expected || std::min(w, h) < kRoundAspect * d) &&
        d <= kMaxRegionOfDisc * expected) {
      // Larger than the object, not much, or not round as the object is:
      // the disc inside it is the object (the rest is its shadow, or a dark
      // patch it joins).
      const double across = 2.0 * b.disc_r;
      found.push_back({b.disc_centre, {across, across}, CV_PI * b.disc_r * b.disc_r, true});
      continue;
    }
    if (expected > 0 && (d < 0.2 * expected || d > kMaxSizeOverStated * expected)) continue;
    // Compact (its convex hull, which a logo's notch in a ring of colour
    // does not change, fills most of its box; as long as wide as the vehicle
    // is, or a fifth of its length when it is not round: a cart seen from
    // the side), and no larger than the vehicle: an arm, a shadow or a strip
    // of tape is not. A marker may be smaller than its vehicle (a cap on a
    // robot).
    std::vector<cv::Point> hull;
    cv::convexHull(b.outline, hull);
    const double min_aspect = vehicles_[k].round() ? 0.5 : 0.2;
    const bool compact =
        disc && std::min(w, h) >= min_aspect * d && cv::contourArea(hull) >= 0.5 * w * h;
    found.push_back({b.moment / b.area, {w, h}, b.area, compact});
  }
  // The largest regions are the objects.
  std::sort(found.begin(), found.end(),
            [](const Candidate& a, const Candidate& b) { return a.area > b.area; });
  return found;
}

void AppearanceDetector::SetUp(std::size_t k, const cv::Mat& bgr, cv::Point2d at, bool given,
                               cv::Size2d extent, int frame_index) {
  const double d = std::max(extent.width, extent.height);
  const int range = std::max(2, static_cast<int>(std::lround(0.3 * d)));
  const cv::Size tsize = TemplateSize(extent);
  const int reach = range +
                    std::max(static_cast<int>(kSymmetryDiameters * d) + 1,
                             std::max(tsize.width, tsize.height) / 2) +
                    2;
  // The features around the object only (the whole frame's there).
  const cv::Rect around =
      cv::Rect(cvRound(at.x) - reach, cvRound(at.y) - reach, 2 * reach + 1, 2 * reach + 1) &
      cv::Rect(0, 0, bgr.cols, bgr.rows);
  const cv::Mat features = FeaturesOf(bgr, around);
  const cv::Point2d tl(around.tl());
  diameter_px_[k] = d;
  extent_px_[k] = extent;
  tsize_[k] = tsize;
  // A given start is the point followed, as a click in Tracker is; a found
  // round object's is its centre of symmetry, where it has one (a puck, a cap
  // seen from above: it is kept there every frame). A found object of another
  // shape keeps its region's centroid: seen from the side (a cart on a rail)
  // the strongest symmetry near it may be the rail's, anywhere along it.
  const cv::Point2d centre =
      vehicles_[k].round() ? SymmetricCentre(features, at - tl, kSymmetryDiameters * d, range) + tl
                           : at;
  const double asymmetry = Asymmetry(features, centre - tl, kSymmetryDiameters * d);
  recentre_[k] = !given && vehicles_[k].round() && asymmetry < kMaxAsymmetry;
  starts_[k] = given ? at : centre;
  start_frame_[k] = frame_index;
  cv::Mat patch;
  cv::getRectSubPix(features, tsize, cv::Point2f(*starts_[k] - tl), patch, CV_32F);
  templates_[k] = patch;
  start_templates_[k] = patch.clone();
}

bool AppearanceDetector::MatchWindow(std::size_t k, const cv::Mat& bgr, double reach,
                                     Match& m) const {
  const cv::Size ts = tsize_[k];
  const int hw = ts.width / 2, hh = ts.height / 2;
  // The window may reach past the picture's edge (padded by replicating it),
  // so that an object near the edge is still matched where it is.
  const cv::Rect window(static_cast<int>(std::floor(m.predicted.x - reach)) - hw,
                        static_cast<int>(std::floor(m.predicted.y - reach)) - hh,
                        static_cast<int>(std::ceil(2 * reach)) + ts.width + 1,
                        static_cast<int>(std::ceil(2 * reach)) + ts.height + 1);
  const cv::Rect inside = window & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (inside.width <= ts.width / 2 || inside.height <= ts.height / 2) return false;
  m.window = window;
  m.features = FeaturesOf(bgr, inside);
  if (inside != window) {
    cv::copyMakeBorder(m.features, m.features, inside.y - window.y, window.br().y - inside.br().y,
                       inside.x - window.x, window.br().x - inside.br().x, cv::BORDER_REPLICATE);
  }
  cv::matchTemplate(m.features, templates_[k], m.response, cv::TM_CCOEFF_NORMED);
  m.origin = {window.x + hw, window.y + hh};
  // The prediction pulls: a look-alike farther off must match better.
  const double pull = kPriorWeight / (m.reach * m.reach);
  for (int y = 0; y < m.response.rows; ++y) {
    float* row = m.response.ptr<float>(y);
    const double dy = m.origin.y + y - m.predicted.y;
    for (int x = 0; x < m.response.cols; ++x) {
      const double dx = m.origin.x + x - m.predicted.x;
      row[x] -= static_cast<float>(pull * (dx * dx + dy * dy));
    }
  }
  return true;
}

void AppearanceDetector::Detect(const cv::Mat& bgr, const std::vector<Predictor>& predictors,
                                double t, int frame_index, std::vector<Detection>& rows,
                                TrackSummary& summary) {
  const std::size_t n = vehicles_.size();
  if (std::find(start_frame_.begin(), start_frame_.end(), -1) != start_frame_.end()) {
    StartMissing(bgr, predictors, t, frame_index);
  }
  std::vector<Match> matches(n);
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < n; ++k) {
    if (templates_[k].empty()) continue;  // not found yet
    Match& m = matches[k];
    const Predictor& p = predictors[k];
    m.predicted = p.seen ? p.At(t) : *starts_[k];
    const double since = p.seen ? std::max(1, frame_index - p.frame) : 1;
    const double moved = p.seen ? cv::norm(p.velocity_px_per_s) * (t - p.t_s) : 0.0;
    // Where it may be: its travel since seen, and an error of 0.4 diameters a
    // frame once its velocity is known (1.5 before: the second frame of a
    // clip that starts with the objects moving).
    const double error = p.updates == 0 ? 1.5 : 0.4;
    m.reach = error * diameter_px_[k] * since + moved;
    // Searched first near the prediction, as far as it has lately missed
    // (most of the work of a frame is this match): the whole reach again
    // where the best match there lies at that window's edge or is weak.
    const double narrow = since == 1 && p.updates >= 2 && miss_px_[k] >= 0.0
                              ? kNarrowDiameters * diameter_px_[k] + 3.0 * miss_px_[k] + 2.0
                              : m.reach;
    if (narrow < m.reach) {
      if (!MatchWindow(k, bgr, narrow, m)) continue;
      double score = 0.0;
      cv::Point peak;
      cv::minMaxLoc(m.response, nullptr, &score, nullptr, &peak);
      const bool edge = peak.x <= 1 || peak.y <= 1 || peak.x >= m.response.cols - 2 ||
                        peak.y >= m.response.rows - 2;
      if ((edge || score < kUpdateScore) && !MatchWindow(k, bgr, m.reach, m)) continue;
    } else if (!MatchWindow(k, bgr, m.reach, m)) {
      continue;
    }
    order.push_back(k);
  }
  // The surest object first; no two take the same place.
  std::vector<double> best(n, -1.0);
  for (std::size_t k : order) cv::minMaxLoc(matches[k].response, nullptr, &best[k]);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return best[a] > best[b]; });
  std::vector<std::optional<cv::Point2d>> chosen(n);
  for (std::size_t k : order) {
    Match& m = matches[k];
    for (std::size_t j = 0; j < n; ++j) {
      if (!chosen[j]) continue;
      cv::circle(m.response,
                 cv::Point(cvRound(chosen[j]->x) - m.origin.x, cvRound(chosen[j]->y) - m.origin.y),
                 static_cast<int>(kExclusionDiameters * diameter_px_[j]), cv::Scalar(-2.0), -1);
    }
    double score = 0.0;
    cv::Point peak;
    cv::minMaxLoc(m.response, nullptr, &score, nullptr, &peak);
    if (score < kMinScore) continue;
    chosen[k] = SubPixelPeak(m.response, peak) + cv::Point2d(m.origin);
    score_[k] = score;
  }
  // Touching objects are flagged; so are objects cut by the picture's edge
  // (or so near it that their template is): both keep their templates. The
  // others are re-centred on their symmetry, and their templates take in
  // this view there.
  const auto touching = [&](std::size_t k) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j != k && chosen[j] &&
          cv::norm(*chosen[j] - *chosen[k]) <
              kTouchDiameters * 0.5 * (diameter_px_[j] + diameter_px_[k]))
        return true;
    }
    return false;
  };
  for (std::size_t k = 0; k < n; ++k) {
    if (!chosen[k]) continue;
    Detection& r = rows[k];
    r.quality = TrackQuality::kOk;
    const double d = diameter_px_[k];
    if (touching(k)) {
      r.quality = TrackQuality::kMerged;
      ++summary.merged_frames[k];
    } else if (!Whole(*chosen[k], extent_px_[k], bgr.size())) {
      r.quality = TrackQuality::kBorder;
    } else {
      const Match& m = matches[k];
      const cv::Point2d tl(m.window.tl());
      if (recentre_[k]) {
        const int range = std::max(2, static_cast<int>(std::lround(0.1 * d)));
        const cv::Point2d centre =
            SymmetricCentre(m.features, *chosen[k] - tl, kSymmetryDiameters * d, range) + tl;
        const double drift = cv::norm(centre - *chosen[k]);
        if (drift < 0.25 * d) {
          if (drift > kDriftDiameters * d) drift_frames_[k].push_back(frame_index);
          worst_drift_px_[k] = std::max(worst_drift_px_[k], drift);
          chosen[k] = centre;
        }
      } else if (naming_[k] != TrackNaming::kGiven && vehicles_[k].round()) {
        // Found, but not kept on its centre (it started asymmetric: a hand
        // beside it, light): where its centre lies whenever it shows one.
        const int range = std::max(2, static_cast<int>(std::lround(0.3 * d)));
        double asymmetry = 1.0;
        const cv::Point2d centre = SymmetricCentre(m.features, *chosen[k] - tl,
                                                   kSymmetryDiameters * d, range, &asymmetry) +
                                   tl;
        if (asymmetry < kMaxAsymmetry && cv::norm(centre - *chosen[k]) < 0.25 * d) {
          centre_offsets_[k].push_back(centre - *chosen[k]);
        }
      }
      if (score_[k] > kUpdateScore) {
        cv::Mat patch;
        cv::getRectSubPix(m.features, tsize_[k], cv::Point2f(*chosen[k] - tl), patch, CV_32F);
        cv::addWeighted(templates_[k], 1.0 - kTemplateRate, patch, kTemplateRate, 0.0,
                        templates_[k]);
      }
    }
    if (score_[k] < kUpdateScore) weak_frames_[k].push_back(frame_index);
    miss_px_[k] = cv::norm(*chosen[k] - matches[k].predicted);
    r.u_px = chosen[k]->x;
    r.v_px = chosen[k]->y;
    r.area_px2 = 0.25 * M_PI * d * d;
  }
}

int AppearanceDetector::TrackBack(std::size_t k, const std::vector<cv::Mat>& earlier,
                                  int first_frame, std::vector<Detection>& points) {
  const std::size_t n = vehicles_.size();
  const int start = start_frame_[k];
  if (start <= first_frame || start_templates_[k].empty()) return 0;
  const auto row = [&](int frame, std::size_t j) -> Detection& {
    return points[static_cast<std::size_t>(frame) * n + j];
  };
  // Its velocity at the start: to the next found row within 3 frames.
  const Detection& s0 = row(start, k);
  cv::Point2d at(s0.u_px, s0.v_px), velocity(0.0, 0.0);
  double t_at = s0.t_s;
  for (int f = start + 1; f <= start + 3 && static_cast<std::size_t>(f + 1) * n <= points.size();
       ++f) {
    const Detection& r = row(f, k);
    if (r.found() && r.t_s > t_at) {
      velocity = (cv::Point2d(r.u_px, r.v_px) - at) / (r.t_s - t_at);
      break;
    }
  }
  const double d = diameter_px_[k];
  const cv::Size ts = tsize_[k];
  const int hw = ts.width / 2, hh = ts.height / 2;
  int filled = 0;
  for (int f = start - 1; f >= first_frame; --f) {
    const cv::Mat& bgr = earlier[static_cast<std::size_t>(f - first_frame)];
    Detection& r = row(f, k);
    const double dt = r.t_s - t_at;  // < 0
    const cv::Point2d predicted = at + velocity * dt;
    const double reach = 0.4 * d + cv::norm(velocity) * std::fabs(dt);
    const cv::Rect window(static_cast<int>(std::floor(predicted.x - reach)) - hw,
                          static_cast<int>(std::floor(predicted.y - reach)) - hh,
                          static_cast<int>(std::ceil(2 * reach)) + ts.width + 1,
                          static_cast<int>(std::ceil(2 * reach)) + ts.height + 1);
    const cv::Rect inside = window & cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (inside.width <= hw || inside.height <= hh) break;
    cv::Mat features, response;
    cv::copyMakeBorder(FeaturesOf(bgr, inside), features, inside.y - window.y,
                       window.br().y - inside.br().y, inside.x - window.x,
                       window.br().x - inside.br().x, cv::BORDER_REPLICATE);
    cv::matchTemplate(features, start_templates_[k], response, cv::TM_CCOEFF_NORMED);
    const cv::Point origin(window.x + hw, window.y + hh);
    // Not where another vehicle is.
    bool touching = false;
    for (std::size_t j = 0; j < n; ++j) {
      const Detection& other = row(f, j);
      if (j == k || !other.found()) continue;
      cv::circle(response,
                 cv::Point(cvRound(other.u_px) - origin.x, cvRound(other.v_px) - origin.y),
                 static_cast<int>(kExclusionDiameters * diameter_px_[j]), cv::Scalar(-2.0), -1);
    }
    double score = 0.0;
    cv::Point peak;
    cv::minMaxLoc(response, nullptr, &score, nullptr, &peak);
    if (score < kMinScore) break;
    cv::Point2d found = SubPixelPeak(response, peak) + cv::Point2d(origin);
    // Followed out of the picture while its centre is in it (at least half
    // of it shows, as where Tracker's hand marks begin on a puck entering
    // the picture): a match whose centre lies on the padding past the edge is
    // not a measurement. Such rows are `border`, left out of every fit.
    if (found.x < 0.0 || found.y < 0.0 || found.x > bgr.cols - 1 || found.y > bgr.rows - 1) break;
    for (std::size_t j = 0; j < n; ++j) {
      const Detection& other = row(f, j);
      touching = touching || (j != k && other.found() &&
                              cv::norm(cv::Point2d(other.u_px, other.v_px) - found) <
                                  kTouchDiameters * 0.5 * (diameter_px_[j] + d));
    }
    r.quality = touching                                  ? TrackQuality::kMerged
                : Whole(found, extent_px_[k], bgr.size()) ? TrackQuality::kOk
                                                          : TrackQuality::kBorder;
    if (r.quality == TrackQuality::kOk && recentre_[k]) {
      const int range = std::max(2, static_cast<int>(std::lround(0.1 * d)));
      const cv::Point2d tl(window.tl());
      const cv::Point2d centre =
          SymmetricCentre(features, found - tl, kSymmetryDiameters * d, range) + tl;
      if (cv::norm(centre - found) < 0.25 * d) found = centre;
    }
    r.u_px = found.x;
    r.v_px = found.y;
    r.area_px2 = 0.25 * M_PI * d * d;
    if (dt < 0) velocity = 0.5 * velocity + 0.5 * (at - found) / -dt;
    at = found;
    t_at = r.t_s;
    ++filled;
  }
  return filled;
}

void AppearanceDetector::ShiftOntoCentres(std::vector<Detection>& points) const {
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const std::vector<cv::Point2d>& o = centre_offsets_[k];
    if (o.size() < kMinCentredFrames) continue;
    const auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    std::vector<double> xs, ys;
    for (const cv::Point2d& p : o) xs.push_back(p.x), ys.push_back(p.y);
    const cv::Point2d shift(median(xs), median(ys));
    std::vector<double> spread;
    for (const cv::Point2d& p : o) spread.push_back(cv::norm(p - shift));
    if (median(spread) > kDriftDiameters * diameter_px_[k]) continue;  // no one offset
    for (Detection& r : points) {
      if (r.vehicle != static_cast<int>(k) || !r.found()) continue;
      r.u_px += shift.x;
      r.v_px += shift.y;
    }
  }
}

void AppearanceDetector::Finish(TrackSummary& summary) const {
  const std::size_t n = vehicles_.size();
  summary.measured_size_px = diameter_px_;
  summary.start_frames = start_frame_;
  summary.naming = naming_;
  for (std::size_t k = 0; k < n; ++k) {
    const int found = k < summary.found_frames.size() ? summary.found_frames[k] : 0;
    if (found == 0) continue;
    const std::string who = "vehicle '" + vehicles_[k].name + "'";
    char buf[400];
    if (weak_frames_[k].size() > kWarnShare * found) {
      std::snprintf(buf, sizeof buf,
                    "%s matches its own looks poorly (normalised correlation under %.1f) in %zu "
                    "of %d frames (%s): the track may follow something else; check it on the "
                    "overlay",
                    who.c_str(), kUpdateScore, weak_frames_[k].size(), found,
                    FrameList(weak_frames_[k]).c_str());
      summary.warnings.push_back(buf);
    }
    if (drift_frames_[k].size() > kWarnShare * found) {
      std::snprintf(buf, sizeof buf,
                    "%s: its template drifted off the object's centre of symmetry by up to %.1f "
                    "px (%.0f %% of its %.0f px diameter) in %zu of %d frames (%s), re-centred "
                    "each time: an object that is not point-symmetric (a cart seen from the "
                    "side, a logo) may be followed off its centre",
                    who.c_str(), worst_drift_px_[k], 100.0 * worst_drift_px_[k] / diameter_px_[k],
                    diameter_px_[k], drift_frames_[k].size(), found,
                    FrameList(drift_frames_[k]).c_str());
      summary.warnings.push_back(buf);
    }
  }
}

}  // namespace crashlab::video
