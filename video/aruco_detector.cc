// ArUco mode: each vehicle's DICT_4X4_50 tag (its id names the vehicle),
// found by OpenCV's detector in a window about its prediction (or the whole
// frame), its corners refined by aligning the tag's whole pattern
// (video/tag_alignment.h); from the second frame on, followed: last frame's
// tag moved to the prediction and aligned, no search.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "video/tag_alignment.h"
#include "video/tracker_internal.h"

namespace crashlab::video {

cv::Point2d DiagonalsCross(const cv::Point2d c[4]) {
  const cv::Point2d d1 = c[2] - c[0], d2 = c[3] - c[1], w = c[1] - c[0];
  const double den = d1.x * d2.y - d1.y * d2.x;
  if (std::fabs(den) < 1e-12) return 0.25 * (c[0] + c[1] + c[2] + c[3]);
  const double s = (w.x * d2.y - w.y * d2.x) / den;
  return c[0] + s * d1;
}

class ArucoDetector::Impl {
 public:
  Impl()
      : dictionary_(cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50)),
        params_(cv::aruco::DetectorParameters::create()),
        sized_params_(cv::aruco::DetectorParameters::create()) {
    // The alignment (Refined) starts from these: it needs them within a
    // pixel or so.
    params_->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
    sized_params_->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
  }

  // One frame: each vehicle's tag, looked for in its search windows while its
  // prediction is recent (the first that holds it with kTagMarginPx to
  // spare), else (or when not there) in the whole frame. The tag's id names
  // the vehicle, so no gate applies.
  void Detect(const cv::Mat& bgr, const std::vector<VehicleToTrack>& vehicles,
              const TrackerOptions& options, const std::vector<Predictor>& predictors, double t,
              int frame_index, std::vector<Detection>& rows) {
    const std::size_t n = vehicles.size();
    const cv::Rect all(cv::Point(0, 0), bgr.size());
    std::vector<bool> found(n, false);
    last_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      // Followed from the previous frame: its tag moved to the prediction and
      // aligned with this frame, no search needed. The pattern is the tag's
      // own, so a correlation of kFollowCorrelation (rendered footage:
      // 0.97-0.99; another tag's pattern or a quarter turn at most 0.79,
      // TagAligner tests) confirms the identity; else the tag is searched
      // for. Not with search_radius_px 0 (every frame searched whole).
      if (options.search_radius_px > 0.0 && last_[k] && predictors[k].frame == frame_index - 1) {
        Tag guess = *last_[k];
        const cv::Point2d shift = predictors[k].At(t) - DiagonalsCross(guess.corners);
        for (cv::Point2d& c : guess.corners) c += shift;
        if (const std::optional<Tag> tag = Align(bgr, guess, kFollowCorrelation, kFollowMovePx)) {
          Store(*tag, bgr.size(), rows[k]);
          last_[k] = *tag;
          found[k] = true;
          continue;
        }
      }
      last_[k].reset();
      for (const cv::Rect& win : SearchWindows(predictors[k], t, frame_index,
                                               options.search_radius_px, kTagPadPx, bgr.size())) {
        if (win == all) break;
        const std::vector<Tag> tags = Find(bgr, win, std::sqrt(predictors[k].area_px2));
        const Tag* tag = Take(tags, vehicles, k, predictors[k].At(t));
        if (tag == nullptr) continue;
        last_[k] = Refined(bgr, *tag);
        Store(*last_[k], bgr.size(), rows[k]);
        found[k] = true;
        if (Inside(tag->Box(), kTagMarginPx, win, bgr.size())) break;
      }
    }
    if (std::find(found.begin(), found.end(), false) == found.end()) return;
    const std::vector<Tag> tags = Find(bgr, all);
    for (std::size_t k = 0; k < n; ++k) {
      if (found[k]) continue;
      if (const Tag* tag = Take(tags, vehicles, k, predictors[k].At(t))) {
        last_[k] = Refined(bgr, *tag);
        Store(*last_[k], bgr.size(), rows[k]);
      }
    }
  }

 private:
  // Room around a tag for the adaptive threshold and the corner refinement.
  static constexpr double kTagPadPx = 16.0;
  static constexpr int kTagMarginPx = 8;

  struct Tag {
    int id;
    cv::Point2d corners[4];
    cv::Rect Box() const {
      double x0 = corners[0].x, x1 = x0, y0 = corners[0].y, y1 = y0;
      for (const cv::Point2d& c : corners) {
        x0 = std::min(x0, c.x);
        x1 = std::max(x1, c.x);
        y0 = std::min(y0, c.y);
        y1 = std::max(y1, c.y);
      }
      return cv::Rect(cv::Point(cvFloor(x0), cvFloor(y0)),
                      cv::Point(cvCeil(x1) + 1, cvCeil(y1) + 1));
    }
  };

  // The tags in `win`. With the side of the tag looked for (from its last
  // area; 0: unknown), one adaptive threshold of a third of it and only
  // outlines of about its perimeter, instead of OpenCV's three thresholds for
  // tags of any size.
  std::vector<Tag> Find(const cv::Mat& bgr, cv::Rect win, double expected_side_px = 0.0) {
    cv::cvtColor(bgr(win), gray_, cv::COLOR_BGR2GRAY);
    std::vector<std::vector<cv::Point2f>> corners, rejected;
    std::vector<int> ids;
    cv::Ptr<cv::aruco::DetectorParameters> params = params_;
    if (expected_side_px > 0.0) {
      params = sized_params_;
      const int w = 2 * std::clamp(static_cast<int>(expected_side_px / 6.0), 1, 11) + 1;
      params->adaptiveThreshWinSizeMin = params->adaptiveThreshWinSizeMax = w;
      const double size = std::max(win.width, win.height);
      params->minMarkerPerimeterRate = 0.5 * 4.0 * expected_side_px / size;
      params->maxMarkerPerimeterRate = 2.0 * 4.0 * expected_side_px / size;
    }
    cv::aruco::detectMarkers(gray_, dictionary_, corners, ids, params, rejected);
    std::vector<Tag> tags(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) {
      tags[i].id = ids[i];
      for (int c = 0; c < 4; ++c) {
        tags[i].corners[c] = cv::Point2d(corners[i][static_cast<std::size_t>(c)].x + win.x,
                                         corners[i][static_cast<std::size_t>(c)].y + win.y);
      }
    }
    return tags;
  }

  // The tag of vehicle k (nearest the prediction should an id appear twice).
  static const Tag* Take(const std::vector<Tag>& tags, const std::vector<VehicleToTrack>& vehicles,
                         std::size_t k, cv::Point2d predicted) {
    const Tag* best = nullptr;
    double best_d = std::numeric_limits<double>::infinity();
    for (const Tag& tag : tags) {
      if (tag.id != vehicles[k].aruco_id) continue;
      const double d = cv::norm(DiagonalsCross(tag.corners) - predicted);
      if (d < best_d) {
        best_d = d;
        best = &tag;
      }
    }
    return best;
  }

  // The tag's corners refined by aligning its whole pattern with the image
  // (video/tag_alignment.h), from the detector's corners; where that fails,
  // or moves a corner by more than kMaxRefinePx, the detector's corners.
  Tag Refined(const cv::Mat& bgr, const Tag& tag) {
    return Align(bgr, tag, -1.0, kMaxRefinePx).value_or(tag);
  }

  // `start` aligned with the image: the tag, if the alignment converges with
  // a correlation of at least min_correlation and moves no corner by more
  // than max_move_px.
  std::optional<Tag> Align(const cv::Mat& bgr, const Tag& start, double min_correlation,
                           double max_move_px) {
    auto it = aligners_.find(start.id);
    if (it == aligners_.end()) it = aligners_.emplace(start.id, TagAligner(start.id)).first;
    // Room for the move, and for the template's half cell of quiet zone
    // beyond the black square (a twelfth of its side) at any rotation.
    const cv::Rect box = start.Box();
    const int pad = 4 + static_cast<int>(std::ceil(max_move_px)) +
                    static_cast<int>(std::ceil(std::max(box.width, box.height) / 12.0));
    const cv::Rect roi = (box + cv::Size(2 * pad, 2 * pad) - cv::Point(pad, pad)) &
                         cv::Rect(cv::Point(0, 0), bgr.size());
    if (roi.width < 8 || roi.height < 8) return std::nullopt;
    cv::cvtColor(bgr(roi), refine_gray_, cv::COLOR_BGR2GRAY);
    std::array<cv::Point2d, 4> corners;
    for (std::size_t i = 0; i < 4; ++i) corners[i] = start.corners[i] - cv::Point2d(roi.tl());
    const std::optional<TagAlignment> a = it->second.Align(refine_gray_, corners);
    if (!a || !(a->correlation >= min_correlation)) return std::nullopt;
    Tag out = start;
    for (std::size_t i = 0; i < 4; ++i) {
      const cv::Point2d q = a->corners[i] + cv::Point2d(roi.tl());
      if (!(cv::norm(q - start.corners[i]) <= max_move_px)) return std::nullopt;
      out.corners[i] = q;
    }
    return out;
  }

  static void Store(const Tag& tag, cv::Size size, Detection& r) {
    const cv::Point2d c = DiagonalsCross(tag.corners);
    r.u_px = c.x;
    r.v_px = c.y;
    std::array<Point2, 4> corners;
    std::vector<cv::Point2f> quad;
    bool border = false;
    for (int i = 0; i < 4; ++i) {
      const cv::Point2d& p = tag.corners[i];
      corners[static_cast<std::size_t>(i)] = {p.x, p.y};
      quad.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
      border = border || p.x < 1 || p.y < 1 || p.x > size.width - 2 || p.y > size.height - 2;
    }
    r.marker_corners_px = corners;
    r.area_px2 = cv::contourArea(quad);
    r.quality = border ? TrackQuality::kBorder : TrackQuality::kOk;
  }

  static constexpr double kMaxRefinePx = 1.5;  // from the detector's corners
  static constexpr double kFollowCorrelation = 0.9;
  static constexpr double kFollowMovePx = 4.0;  // from the prediction

  cv::Ptr<cv::aruco::Dictionary> dictionary_;
  cv::Ptr<cv::aruco::DetectorParameters> params_, sized_params_;
  cv::Mat gray_, refine_gray_;
  std::map<int, TagAligner> aligners_;
  std::vector<std::optional<Tag>> last_;  // each vehicle's tag in the previous frame
};

ArucoDetector::ArucoDetector() : impl_(std::make_unique<Impl>()) {}

ArucoDetector::~ArucoDetector() = default;

void ArucoDetector::Detect(const cv::Mat& bgr, const std::vector<VehicleToTrack>& vehicles,
                           const TrackerOptions& options, const std::vector<Predictor>& predictors,
                           double t, int frame_index, std::vector<Detection>& rows) {
  impl_->Detect(bgr, vehicles, options, predictors, t, frame_index, rows);
}

}  // namespace crashlab::video
