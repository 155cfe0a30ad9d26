// Appearance mode: starting the objects not started yet (where they are
// given, or found whole), and telling look-alikes apart (docs/tracking.md,
// "Which look-alike is which").
#include <algorithm>
#include <cmath>
#include <limits>

#include "video/tracker_internal.h"

namespace crashlab::video {
namespace {

// Look-alikes found automatically wait at most this many frames to be whole
// in the picture together, so that they are named left to right (the tracker
// then goes back through the frames they waited: kMaxBackFrames covers it).
constexpr int kMaxWaitFrames = 30;
// A hand mark tells which look-alike is which only within this many frames
// of the frame it is looked at in.
constexpr int kMaxMarkFrames = 15;
// A look-alike's region at least this share of the largest one found with
// it measures it; a smaller one is taken to be the largest one's size.
constexpr double kAlikeShare = 0.8;

}  // namespace

namespace {

// The mean of `features` on each ring of 1 px about `c`, out to `radius`;
// empty where the rings leave the picture.
std::vector<double> RadialProfile(const cv::Mat& features, cv::Point c, int radius) {
  if (c.x - radius < 0 || c.y - radius < 0 || c.x + radius >= features.cols ||
      c.y + radius >= features.rows) {
    return {};
  }
  std::vector<double> sum(radius + 1, 0.0), count(radius + 1, 0.0);
  for (int y = -radius; y <= radius; ++y) {
    const float* row = features.ptr<float>(c.y + y);
    for (int x = -radius; x <= radius; ++x) {
      const int ring = static_cast<int>(std::sqrt(static_cast<double>(x * x + y * y)));
      if (ring > radius) continue;
      sum[ring] += row[c.x + x];
      count[ring] += 1.0;
    }
  }
  for (int i = 0; i <= radius; ++i) sum[i] /= count[i];
  return sum;
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || a.size() != b.size()) return 0.0;
  const double n = static_cast<double>(a.size());
  double ma = 0.0, mb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i] / n;
    mb += b[i] / n;
  }
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += (a[i] - ma) * (b[i] - mb);
    aa += (a[i] - ma) * (a[i] - ma);
    bb += (b[i] - mb) * (b[i] - mb);
  }
  // A featureless patch (a sleeve, bare floor) is like nothing.
  return aa > 1e-9 && bb > 1.0 * n ? ab / std::sqrt(aa * bb) : 0.0;
}

}  // namespace

double AppearanceDetector::RadialLikeness(const cv::Mat& bgr, cv::Point2d a, cv::Point2d b,
                                          double d) {
  const int radius = std::max(3, static_cast<int>(std::lround(0.6 * d)));
  const int reach = std::max(2, static_cast<int>(std::lround(0.2 * d)));
  const cv::Rect frame(0, 0, bgr.cols, bgr.rows);
  const auto window = [&](cv::Point2d p, int r) {
    return cv::Rect(cvRound(p.x) - r, cvRound(p.y) - r, 2 * r + 1, 2 * r + 1) & frame;
  };
  const cv::Rect wa = window(a, radius), wb = window(b, radius + reach);
  const std::vector<double> ref =
      RadialProfile(FeaturesOf(bgr, wa), cv::Point(cvRound(a.x), cvRound(a.y)) - wa.tl(), radius);
  const cv::Mat fb = FeaturesOf(bgr, wb);
  const int step = d > 40.0 ? 2 : 1;
  double best = 0.0;
  for (int dy = -reach; dy <= reach; dy += step) {
    for (int dx = -reach; dx <= reach; dx += step) {
      const cv::Point at = cv::Point(cvRound(b.x) + dx, cvRound(b.y) + dy) - wb.tl();
      best = std::max(best, Correlation(ref, RadialProfile(fb, at, radius)));
    }
  }
  return best;
}

void AppearanceDetector::StartMissing(const cv::Mat& bgr, const std::vector<Predictor>& predictors,
                                      double t, int frame_index) {
  const std::size_t n = vehicles_.size();
  // Where the started ones are now: a found object there is theirs.
  std::vector<std::pair<cv::Point2d, double>> taken;
  for (std::size_t j = 0; j < n; ++j) {
    if (start_frame_[j] < 0) continue;
    const cv::Point2d p = predictors[j].seen ? predictors[j].At(t) : *starts_[j];
    taken.push_back({p, diameter_px_[j]});
  }
  // Given starts first.
  for (std::size_t k = 0; k < n; ++k) {
    const int given_frame = k < options_.start_frame.size() ? options_.start_frame[k] : 0;
    if (start_frame_[k] >= 0 || k >= options_.start_px.size() || !options_.start_px[k] ||
        given_frame != frame_index) {
      continue;
    }
    const cv::Point2d at(options_.start_px[k]->x, options_.start_px[k]->y);
    // Its size: the region of its description about the start, if any.
    std::optional<cv::Size2d> region;
    for (const Candidate& c : FindObjects(bgr, k)) {
      if (std::fabs(c.centre.x - at.x) < 0.5 * c.extent.width &&
          std::fabs(c.centre.y - at.y) < 0.5 * c.extent.height) {
        region = c.extent;
        break;
      }
    }
    SetUp(k, bgr, at, true, MeasuredExtent(region, vehicles_[k]), frame_index);
    taken.push_back({at, diameter_px_[k]});
  }
  // The others, found: the vehicles of one description (a colour, or none)
  // share its regions, coloured ones first (a plain vehicle's regions, unlike
  // the background, hold the coloured ones too).
  std::vector<bool> done(n, false);
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < n; ++k) {
      if (done[k] || start_frame_[k] >= 0 || (k < options_.start_px.size() && options_.start_px[k]))
        continue;
      if ((pass == 0) != vehicles_[k].color.has_value()) continue;
      std::vector<std::size_t> group;
      for (std::size_t j = k; j < n; ++j) {
        if (!done[j] && start_frame_[j] < 0 &&
            !(j < options_.start_px.size() && options_.start_px[j]) &&
            vehicles_[j].color == vehicles_[k].color) {
          group.push_back(j);
        }
      }
      for (std::size_t j : group) done[j] = true;
      std::vector<Candidate> found;
      for (const Candidate& c : FindObjects(bgr, k)) {
        if (!c.compact || !Whole(c.centre, MeasuredExtent(c.extent, vehicles_[k]), bgr.size())) {
          continue;
        }
        bool theirs = false;
        for (const auto& [p, d] : taken) theirs = theirs || cv::norm(p - c.centre) < 0.75 * d;
        if (!theirs) found.push_back(c);
      }
      StartGroup(group, std::move(found), bgr, frame_index, taken);
    }
  }
}

std::optional<cv::Point2d> AppearanceDetector::MarkNear(std::size_t k, int frame_index) const {
  if (k >= options_.identity_marks_px.size()) return std::nullopt;
  std::optional<cv::Point2d> mark;
  int nearest = kMaxMarkFrames + 1;
  for (const auto& [frame, p] : options_.identity_marks_px[k]) {
    if (std::abs(frame - frame_index) < nearest) {
      nearest = std::abs(frame - frame_index);
      mark = cv::Point2d(p.x, p.y);
    }
  }
  return mark;
}

void AppearanceDetector::StartGroup(const std::vector<std::size_t>& group,
                                    std::vector<Candidate> found, const cv::Mat& bgr,
                                    int frame_index,
                                    std::vector<std::pair<cv::Point2d, double>>& taken) {
  // Look-alikes stated alike are alike: found together, each is the size of
  // the largest of them, unless it is nearly as large itself (light falling
  // unevenly shrinks a region: the tethered striker turns white in a bright
  // patch), and the stated size, a hint, only bounds it (MeasuredExtent).
  const VehicleToTrack& first = vehicles_[group.front()];
  std::optional<cv::Size2d> largest;
  const auto across = [](cv::Size2d e) { return std::max(e.width, e.height); };
  for (const Candidate& c : found) {
    if (first.round() && first.size_px > 0 && across(c.extent) >= 0.6 * first.size_px &&
        (!largest || across(c.extent) > across(*largest))) {
      largest = c.extent;
    }
  }
  if (found.size() < 2) largest.reset();
  // A plain round one beside a puck already followed of about its stated
  // size (one described by a colour: the hidden clip's green and grey
  // pucks) takes that puck's measured size, as look-alikes found together
  // take the largest's, and looks like it.
  std::optional<std::pair<cv::Point2d, double>> like;
  if (!first.color && first.round() && first.size_px > 0) {
    double closest = 0.3;
    for (const auto& [p, d] : taken) {
      const double off = std::fabs(d / first.size_px - 1.0);
      if (off < closest) {
        closest = off;
        like = {p, d};
      }
    }
  }
  if (like) largest = cv::Size2d(like->second, like->second);
  const auto start = [&](std::size_t v, const Candidate& c, TrackNaming naming) {
    const double stated = vehicles_[v].size_px;
    cv::Size2d extent = MeasuredExtent(c.extent, vehicles_[v]);
    if (largest && std::fabs(stated - first.size_px) <= 0.01 * first.size_px) {
      const cv::Size2d own =
          across(c.extent) >= kAlikeShare * across(*largest) ? c.extent : *largest;
      const double d = std::min(across(own), kMaxSizeOverStated * stated);
      extent = {d, d};
    }
    SetUp(v, bgr, c.centre, false, extent, frame_index);
    if (!Whole(*starts_[v], extent_px_[v], bgr.size())) {
      start_frame_[v] = -1;  // its centre is not whole in the picture: the next frame
      templates_[v] = cv::Mat();
      starts_[v].reset();
      return;
    }
    naming_[v] = group.size() == 1 && naming != TrackNaming::kMarks ? TrackNaming::kAlone : naming;
    taken.push_back({*starts_[v], diameter_px_[v]});
  };
  // By the marks: an object and a vehicle's mark each other's nearest, the
  // other marks at least twice as far from it.
  std::vector<std::optional<cv::Point2d>> marks;
  for (std::size_t v : group) marks.push_back(MarkNear(v, frame_index));
  std::vector<bool> started(group.size(), false);
  for (std::size_t c = 0; c < found.size(); ++c) {
    double best = std::numeric_limits<double>::infinity(), second = best;
    std::size_t who = group.size();
    for (std::size_t i = 0; i < group.size(); ++i) {
      if (!marks[i]) continue;
      const double d = cv::norm(*marks[i] - found[c].centre);
      if (d < best) {
        second = best;
        best = d;
        who = i;
      } else {
        second = std::min(second, d);
      }
    }
    if (who == group.size() || started[who] || second < 2.0 * best) continue;
    bool nearest = true;  // and the object is the mark's nearest
    for (std::size_t o = 0; o < found.size(); ++o) {
      nearest = nearest && (o == c || cv::norm(*marks[who] - found[o].centre) > best);
    }
    if (!nearest) continue;
    started[who] = true;
    start(group[who], found[c], TrackNaming::kMarks);
    found[c].area = -1.0;  // taken
  }
  std::erase_if(found, [](const Candidate& c) { return c.area < 0; });
  std::vector<std::size_t> rest;
  for (std::size_t i = 0; i < group.size(); ++i) {
    if (!started[i]) rest.push_back(group[i]);
  }
  if (rest.empty() || found.empty()) return;
  // The others left to right (then top to bottom) in the first frame where
  // all of them are whole; once they have waited kMaxWaitFrames for that,
  // those found, as they come. The caller names them otherwise when it knows
  // better (start pixels, hand marks).
  TrackNaming naming = TrackNaming::kLeftToRight;
  if (found.size() < rest.size()) {
    for (std::size_t v : rest) {
      if (waiting_since_[v] < 0) waiting_since_[v] = frame_index;
    }
    if (frame_index - waiting_since_[rest.front()] < kMaxWaitFrames) return;
    naming = TrackNaming::kOrderSeen;
  }
  if (found.size() > rest.size()) {
    // Plain round look-alikes: those that look most like a puck already
    // followed of about their size (one described by a colour), else like
    // the largest found, ring by ring (a puck, not the hand beside it);
    // others, the largest.
    if (!first.color && first.round() && first.size_px > 0) {
      std::vector<std::pair<double, std::size_t>> likeness;
      for (std::size_t i = 0; i < found.size(); ++i) {
        const double l = !like && i == 0 ? 1.0
                                         : RadialLikeness(bgr, like ? like->first : found[0].centre,
                                                          found[i].centre, first.size_px);
        likeness.push_back({-l, i});
      }
      std::stable_sort(likeness.begin(), likeness.end());
      std::vector<Candidate> kept;
      for (const auto& [l, i] : likeness) kept.push_back(found[i]);
      found = std::move(kept);
    }
    found.resize(rest.size());
  }
  std::sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
    return a.centre.x < b.centre.x || (a.centre.x == b.centre.x && a.centre.y < b.centre.y);
  });
  for (std::size_t i = 0; i < found.size(); ++i) start(rest[i], found[i], naming);
}

}  // namespace crashlab::video
