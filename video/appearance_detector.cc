// Appearance mode: look-alike objects (one colour for all, or no marker),
// found in the first frame and then each followed by its own template
// (docs/tracking.md, "Appearance mode").
#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>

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

// The pixels that may be the objects in the first frame: of their common
// colour, else unlike the background.
cv::Mat CandidateMask(const cv::Mat& bgr, const std::vector<VehicleToTrack>& vehicles,
                      const cv::Mat& background, double foreground_threshold) {
  cv::Mat mask;
  if (vehicles[0].color) {
    const ColorRange& c = *vehicles[0].color;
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

// The point within +-range px of `guess` about which the features within
// `radius` are most nearly point-symmetric (a disc, a box, a cap on a box):
// the object's centre, which a colour region's centroid is not when light
// falls on the object unevenly, and which a template carries along. Sub-pixel
// by a parabola through the best cost and its neighbours.
cv::Point2d SymmetricCentre(const cv::Mat& features, cv::Point2d guess, double radius, int range) {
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

}  // namespace

AppearanceDetector::AppearanceDetector(const std::vector<VehicleToTrack>& vehicles,
                                       const TrackerOptions& options, cv::Mat background)
    : vehicles_(vehicles), options_(options), background_(std::move(background)) {}

std::vector<std::optional<cv::Point2d>> AppearanceDetector::FindObjects(const cv::Mat& bgr,
                                                                        double* diameter_px) {
  const std::size_t n = vehicles_.size();
  const double expected = vehicles_[0].size_px;
  cv::Mat mask = CandidateMask(bgr, vehicles_, background_, options_.foreground_threshold);
  // A marker with an uncoloured middle (a ring, a logo) is closed, and its
  // holes filled, so that its region is the whole object.
  const int r = std::max(1, static_cast<int>(std::lround((expected > 0 ? expected : 20.0) / 12)));
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * r + 1, 2 * r + 1}));
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  struct Candidate {
    cv::Point2d centre;
    double diameter = 0.0, misfit = 0.0;
  };
  std::vector<Candidate> found;
  for (int i = 1; i < count; ++i) {
    const double w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const double area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < options_.min_area_px2) continue;
    const double d = std::max(w, h);
    // Compact, and no larger than the vehicle (when the calibration says how
    // big it is): an arm, a shadow or a strip of tape is neither. A marker
    // may be smaller than its vehicle (a cap on a robot).
    if (std::min(w, h) < 0.5 * d || area < 0.3 * w * h) continue;
    if (expected > 0 && (d < 0.2 * expected || d > 1.3 * expected)) continue;
    const cv::Point2d c(centroids.at<double>(i, 0), centroids.at<double>(i, 1));
    found.push_back({c, d, -area});
  }
  // The largest regions are the objects.
  std::sort(found.begin(), found.end(),
            [](const Candidate& a, const Candidate& b) { return a.misfit < b.misfit; });
  if (found.size() > n) found.resize(n);
  // Named left to right (then top to bottom): the caller names them
  // otherwise when it knows better (start pixels, a Tracker project).
  std::sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
    return a.centre.x < b.centre.x || (a.centre.x == b.centre.x && a.centre.y < b.centre.y);
  });
  std::vector<std::optional<cv::Point2d>> out(n);
  double sum = 0.0;
  for (std::size_t k = 0; k < found.size(); ++k) {
    out[k] = found[k].centre;
    sum += found[k].diameter;
  }
  // A region most of the vehicle's size is the vehicle itself, seen through
  // an uneven light (a puck): the calibration's size is the better measure.
  // A smaller one is a marker on it (a cap on a robot): its own size.
  const double mean = found.empty() ? 0.0 : sum / static_cast<double>(found.size());
  *diameter_px = expected > 0 && (found.empty() || mean > 0.6 * expected) ? expected : mean;
  return out;
}

void AppearanceDetector::TakeTemplate(std::size_t k, const cv::Mat& features, cv::Point2d centre) {
  cv::Mat patch;
  cv::getRectSubPix(features, {side_, side_}, cv::Point2f(centre), patch, CV_32F);
  templates_[k] = patch;
}

void AppearanceDetector::Start(const cv::Mat& bgr) {
  const std::size_t n = vehicles_.size();
  templates_.assign(n, cv::Mat());
  score_.assign(n, 0.0);
  starts_.assign(n, std::nullopt);
  std::vector<std::optional<cv::Point2d>> found = FindObjects(bgr, &diameter_px_);
  bool all_given = true;
  for (std::size_t k = 0; k < n; ++k) {
    all_given = all_given && k < options_.start_px.size() && options_.start_px[k].has_value();
  }
  // A given start is the point followed, as a click in Tracker is; a found
  // object's is its centre of symmetry (below).
  std::vector<bool> given(n, false);
  for (std::size_t k = 0; k < n; ++k) {
    if (k < options_.start_px.size() && options_.start_px[k]) {
      starts_[k] = cv::Point2d(options_.start_px[k]->x, options_.start_px[k]->y);
      given[k] = true;
    } else if (!all_given) {
      // The found objects not at a given start, in their order.
      for (const auto& f : found) {
        if (!f) continue;
        bool taken = false;
        for (std::size_t j = 0; j < n; ++j) {
          taken = taken || (starts_[j] && cv::norm(*starts_[j] - *f) < 0.5 * diameter_px_);
        }
        if (!taken) {
          starts_[k] = f;
          break;
        }
      }
    }
  }
  if (diameter_px_ <= 0.0) diameter_px_ = 20.0;
  side_ = std::max(7, static_cast<int>(std::lround(kTemplateDiameters * diameter_px_)) | 1);
  const int range = std::max(2, static_cast<int>(std::lround(0.3 * diameter_px_)));
  const int reach = range + std::max(static_cast<int>(0.6 * diameter_px_) + 1, side_ / 2) + 2;
  for (std::size_t k = 0; k < n; ++k) {
    if (!starts_[k]) continue;
    // The features around the object only (the whole frame's there).
    const cv::Rect around = cv::Rect(cvRound(starts_[k]->x) - reach, cvRound(starts_[k]->y) - reach,
                                     2 * reach + 1, 2 * reach + 1) &
                            cv::Rect(0, 0, bgr.cols, bgr.rows);
    const cv::Mat features = FeaturesOf(bgr, around);
    const cv::Point2d tl(around.tl());
    const cv::Point2d centre =
        SymmetricCentre(features, *starts_[k] - tl, 0.6 * diameter_px_, range) + tl;
    if (!given[k]) starts_[k] = centre;
    TakeTemplate(k, features, *starts_[k] - tl);
  }
  started_ = true;
}

void AppearanceDetector::Detect(const cv::Mat& bgr, const std::vector<Predictor>& predictors,
                                double t, int frame_index, std::vector<Detection>& rows,
                                TrackSummary& summary) {
  const std::size_t n = vehicles_.size();
  if (!started_) Start(bgr);
  struct Match {
    cv::Mat features;  // of the window
    cv::Rect window;
    cv::Mat response;
    cv::Point origin;  // the response's (0, 0) as a template centre in the frame
    cv::Point2d predicted;
    double reach = 0.0;
  };
  std::vector<Match> matches(n);
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < n; ++k) {
    if (templates_[k].empty()) continue;  // not found in the first frame
    Match& m = matches[k];
    const Predictor& p = predictors[k];
    m.predicted = p.seen ? p.At(t) : *starts_[k];
    const double since = p.seen ? std::max(1, frame_index - p.frame) : 1;
    const double moved = p.seen ? cv::norm(p.velocity_px_per_s) * (t - p.t_s) : 0.0;
    // Where it may be: its travel since seen, and an error of 0.4 diameters a
    // frame once its velocity is known (1.5 before: the second frame of a
    // clip that starts with the objects moving).
    const double error = p.updates == 0 ? 1.5 : 0.4;
    m.reach = error * diameter_px_ * since + moved;
    const int half = side_ / 2;
    cv::Rect window(static_cast<int>(std::floor(m.predicted.x - m.reach)) - half,
                    static_cast<int>(std::floor(m.predicted.y - m.reach)) - half,
                    static_cast<int>(std::ceil(2 * m.reach)) + side_ + 1,
                    static_cast<int>(std::ceil(2 * m.reach)) + side_ + 1);
    window &= cv::Rect(0, 0, bgr.cols, bgr.rows);
    if (window.width <= side_ || window.height <= side_) continue;
    m.window = window;
    m.features = FeaturesOf(bgr, window);
    cv::matchTemplate(m.features, templates_[k], m.response, cv::TM_CCOEFF_NORMED);
    m.origin = {window.x + half, window.y + half};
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
                 static_cast<int>(kExclusionDiameters * diameter_px_), cv::Scalar(-2.0), -1);
    }
    double score = 0.0;
    cv::Point peak;
    cv::minMaxLoc(m.response, nullptr, &score, nullptr, &peak);
    if (score < kMinScore) continue;
    chosen[k] = SubPixelPeak(m.response, peak) + cv::Point2d(m.origin);
    score_[k] = score;
  }
  // Touching objects are flagged; the others' templates take in this view.
  const auto touching = [&](std::size_t k) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j != k && chosen[j] && cv::norm(*chosen[j] - *chosen[k]) < kTouchDiameters * diameter_px_)
        return true;
    }
    return false;
  };
  for (std::size_t k = 0; k < n; ++k) {
    if (!chosen[k]) continue;
    Detection& r = rows[k];
    r.quality = TrackQuality::kOk;
    if (touching(k)) {
      r.quality = TrackQuality::kMerged;
      ++summary.merged_frames[k];
    } else {
      if (score_[k] > kUpdateScore) {
        cv::Mat patch;
        const cv::Point2d at = *chosen[k] - cv::Point2d(matches[k].window.tl());
        cv::getRectSubPix(matches[k].features, {side_, side_}, cv::Point2f(at), patch, CV_32F);
        templates_[k] = (1.0 - kTemplateRate) * templates_[k] + kTemplateRate * patch;
      }
    }
    r.u_px = chosen[k]->x;
    r.v_px = chosen[k]->y;
    r.area_px2 = 0.25 * M_PI * diameter_px_ * diameter_px_;
  }
}

}  // namespace crashlab::video
