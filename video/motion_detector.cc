// Motion mode: unmarked vehicles as silhouettes against the clip's median
// background (video/tracker.h), assigned to the vehicles by distance to their
// predictions; a silhouette claimed by several vehicles split between them by
// k-means.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "core/error.h"
#include "video/tracker_internal.h"

namespace crashlab::video {
namespace {

struct Blob {
  int label = 0;         // in the label image
  double area = 0.0;     // filled pixel count
  cv::Point2d centroid;  // image moments of the filled region
  cv::Rect box;
  bool touches_border = false;
};

// Pixels differing from the reference (a colour or an image) in some channel.
cv::Mat Foreground(const cv::Mat& bgr, const cv::Mat& reference, double threshold) {
  cv::Mat diff;
  cv::absdiff(bgr, reference, diff);
  std::vector<cv::Mat> ch;
  cv::split(diff, ch);
  cv::Mat m = cv::max(cv::max(ch[0], ch[1]), ch[2]);
  cv::Mat mask = m > threshold;
  const cv::Mat k3 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  const cv::Mat k5 = cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5});
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, k3);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, k5);
  return mask;
}

// Outer contours filled (holes such as a marker's white pattern belong to
// the vehicle), labelled 1..n in `labels`.
std::vector<Blob> FindBlobs(const cv::Mat& mask, double min_area, cv::Mat& labels) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  labels = cv::Mat::zeros(mask.size(), CV_32S);
  std::vector<Blob> blobs;
  // Deterministic order: by the contour's first point (OpenCV scans rows).
  for (std::size_t i = 0; i < contours.size(); ++i) {
    const cv::Rect box = cv::boundingRect(contours[i]);
    if (box.area() < min_area) continue;
    const int label = static_cast<int>(blobs.size()) + 1;
    cv::drawContours(labels, contours, static_cast<int>(i), cv::Scalar(label), cv::FILLED);
    const cv::Mat region = labels(box) == label;
    const cv::Moments m = cv::moments(region, true);
    if (m.m00 < min_area) {
      labels(box).setTo(0, region);
      continue;
    }
    Blob b;
    b.label = label;
    b.area = m.m00;
    b.centroid = {box.x + m.m10 / m.m00, box.y + m.m01 / m.m00};
    b.box = box;
    b.touches_border = box.x == 0 || box.y == 0 || box.x + box.width == mask.cols ||
                       box.y + box.height == mask.rows;
    blobs.push_back(b);
  }
  return blobs;
}

// Splits the pixels of one blob between `seeds.size()` vehicles: Lloyd's
// k-means on pixel positions from the given seeds (deterministic: no random
// start). Returns each cluster's centroid and pixel count.
std::vector<std::pair<cv::Point2d, double>> SplitBlob(const cv::Mat& labels, const Blob& blob,
                                                      std::vector<cv::Point2d> seeds) {
  std::vector<cv::Point> pixels;
  cv::findNonZero(labels(blob.box) == blob.label, pixels);
  const std::size_t k = seeds.size();
  std::vector<cv::Point2d> sums(k);
  std::vector<double> counts(k);
  for (int iter = 0; iter < 30; ++iter) {
    std::fill(sums.begin(), sums.end(), cv::Point2d(0, 0));
    std::fill(counts.begin(), counts.end(), 0.0);
    for (const cv::Point& p : pixels) {
      const cv::Point2d q(p.x + blob.box.x, p.y + blob.box.y);
      std::size_t best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < k; ++j) {
        const cv::Point2d d = q - seeds[j];
        const double dd = d.dot(d);
        if (dd < best_d) {
          best_d = dd;
          best = j;
        }
      }
      sums[best] += q;
      counts[best] += 1.0;
    }
    double moved = 0.0;
    for (std::size_t j = 0; j < k; ++j) {
      if (counts[j] == 0.0) continue;  // keeps its seed
      const cv::Point2d c = sums[j] / counts[j];
      moved = std::max(moved, cv::norm(c - seeds[j]));
      seeds[j] = c;
    }
    if (moved < 1e-4) break;
  }
  std::vector<std::pair<cv::Point2d, double>> out;
  for (std::size_t j = 0; j < k; ++j) out.emplace_back(seeds[j], counts[j]);
  return out;
}

// Minimum total distance assignment of vehicles to blobs (each blob at most
// once; "none" costs the gate). Exhaustive: the vehicle counts here are small.
void AssignRecursive(const std::vector<std::vector<double>>& cost, double none_cost,
                     std::size_t vehicle, std::vector<int>& current, std::vector<bool>& used,
                     double total, double& best_total, std::vector<int>& best) {
  if (total >= best_total) return;
  if (vehicle == cost.size()) {
    best_total = total;
    best = current;
    return;
  }
  for (std::size_t b = 0; b < used.size(); ++b) {
    if (used[b] || !std::isfinite(cost[vehicle][b])) continue;
    used[b] = true;
    current[vehicle] = static_cast<int>(b);
    AssignRecursive(cost, none_cost, vehicle + 1, current, used, total + cost[vehicle][b],
                    best_total, best);
    used[b] = false;
  }
  current[vehicle] = -1;
  AssignRecursive(cost, none_cost, vehicle + 1, current, used, total + none_cost, best_total, best);
}

std::vector<int> Assign(const std::vector<std::vector<double>>& cost, double none_cost,
                        std::size_t blobs) {
  std::vector<int> current(cost.size(), -1), best(cost.size(), -1);
  std::vector<bool> used(blobs, false);
  double best_total = std::numeric_limits<double>::infinity();
  AssignRecursive(cost, none_cost, 0, current, used, 0.0, best_total, best);
  return best;
}

// Unmarked objects are named in the order found (left to right) at the first
// frame that shows exactly that many silhouettes: all of them apart and
// nothing else moving (not a cut or a fade). Each vehicle's blob; none (-1)
// for every vehicle in another frame.
std::vector<int> NameAtFirstSight(const std::vector<Blob>& blobs, std::size_t n) {
  std::vector<int> chosen(n, -1);
  if (blobs.size() != n) return chosen;
  std::vector<int> order(blobs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return blobs[a].area > blobs[b].area; });
  order.resize(n);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return blobs[a].centroid.x < blobs[b].centroid.x ||
           (blobs[a].centroid.x == blobs[b].centroid.x &&
            blobs[a].centroid.y < blobs[b].centroid.y);
  });
  for (std::size_t k = 0; k < n; ++k) chosen[k] = order[k];
  return chosen;
}

// The cost of vehicle k taking candidate blob c: its distance from the
// prediction, within the gate while the prediction is recent; infinite for a
// blob far from the vehicle's size.
std::vector<std::vector<double>> AssignmentCosts(const std::vector<Blob>& blobs,
                                                 const std::vector<int>& candidates,
                                                 const std::vector<Predictor>& predictors,
                                                 const std::vector<cv::Point2d>& predicted,
                                                 const TrackerOptions& options, int frame_index) {
  const std::size_t n = predictors.size();
  std::vector<std::vector<double>> cost(n, std::vector<double>(candidates.size()));
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const cv::Point2d p = blobs[candidates[c]].centroid;
      const double dist = cv::norm(p - predicted[k]);
      const bool recent = frame_index - predictors[k].frame <= kRecentFrames;
      // A silhouette far from the vehicle's size is something else (a cut,
      // a title, a hand); twice the size is allowed: a merged pair.
      const double ratio =
          predictors[k].area_px2 > 0 ? blobs[candidates[c]].area / predictors[k].area_px2 : 1.0;
      if (ratio > options.max_area_ratio || ratio < 1.0 / options.max_area_ratio) {
        cost[k][c] = std::numeric_limits<double>::infinity();
        continue;
      }
      // Lost for a while: any blob is better than none, nearer ones first.
      cost[k][c] = recent
                       ? (dist <= options.gate_px ? dist : std::numeric_limits<double>::infinity())
                       : options.gate_px * dist / (dist + options.gate_px);
    }
  }
  return cost;
}

// Each vehicle's blob (-1 none), by distance to the predictions among the
// largest blobs; then a vehicle left without a blob whose prediction lies on
// another vehicle's blob shares it: the two have merged.
std::vector<int> AssignByPrediction(const std::vector<Blob>& blobs, const cv::Mat& labels,
                                    const std::vector<Predictor>& predictors,
                                    const std::vector<cv::Point2d>& predicted,
                                    const TrackerOptions& options, int frame_index) {
  const std::size_t n = predictors.size();
  std::vector<int> chosen(n, -1);
  std::vector<int> candidates(blobs.size());
  std::iota(candidates.begin(), candidates.end(), 0);
  std::stable_sort(candidates.begin(), candidates.end(),
                   [&](int a, int b) { return blobs[a].area > blobs[b].area; });
  if (candidates.size() > 2 * n + 2) candidates.resize(2 * n + 2);
  const std::vector<std::vector<double>> cost =
      AssignmentCosts(blobs, candidates, predictors, predicted, options, frame_index);
  const std::vector<int> a = Assign(cost, options.gate_px, candidates.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (a[k] >= 0) chosen[k] = candidates[a[k]];
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (chosen[k] >= 0) continue;
    const cv::Point q(cvRound(predicted[k].x), cvRound(predicted[k].y));
    int hit = -1;
    if (q.x >= 0 && q.y >= 0 && q.x < labels.cols && q.y < labels.rows && labels.at<int>(q) > 0) {
      for (std::size_t b = 0; b < blobs.size(); ++b) {
        if (blobs[b].label == labels.at<int>(q)) hit = static_cast<int>(b);
      }
    }
    if (hit >= 0 && std::count(chosen.begin(), chosen.end(), hit) > 0) chosen[k] = hit;
  }
  return chosen;
}

// Each vehicle's row from its blob (`chosen`): the blob's centroid, or, for a
// blob chosen by several, their shares of its pixels (k-means from `seeds`).
void PositionsFromBlobs(const std::vector<Blob>& blobs, const cv::Mat& labels,
                        const std::vector<int>& chosen, const std::vector<cv::Point2d>& seeds,
                        std::vector<Detection>& rows, TrackSummary& summary) {
  std::map<int, std::vector<std::size_t>> by_blob;
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    if (chosen[k] >= 0) by_blob[chosen[k]].push_back(k);
  }
  for (const auto& [b, members] : by_blob) {
    const Blob& blob = blobs[b];
    if (members.size() == 1) {
      Detection& r = rows[members[0]];
      r.u_px = blob.centroid.x;
      r.v_px = blob.centroid.y;
      r.area_px2 = blob.area;
      r.quality = blob.touches_border ? TrackQuality::kBorder : TrackQuality::kOk;
      continue;
    }
    std::vector<cv::Point2d> member_seeds;
    for (std::size_t k : members) member_seeds.push_back(seeds[k]);
    const auto parts = SplitBlob(labels, blob, member_seeds);
    for (std::size_t j = 0; j < members.size(); ++j) {
      Detection& r = rows[members[j]];
      if (parts[j].second <= 0) continue;  // stays a gap
      r.u_px = parts[j].first.x;
      r.v_px = parts[j].first.y;
      r.area_px2 = parts[j].second;
      r.quality = TrackQuality::kMerged;
      ++summary.merged_frames[members[j]];
    }
  }
}

}  // namespace

cv::Mat MedianBackground(const ClipSource& source, int samples, int frames_in_container) {
  std::unique_ptr<Clip> clip = OpenClip(source);
  int stride =
      frames_in_container > 0 ? std::max(1, (frames_in_container + samples - 1) / samples) : 1;
  std::vector<cv::Mat> kept;
  Decoded d;
  for (int i = 0; clip->Read(d); ++i) {
    if (i % stride != 0) continue;
    kept.push_back(d.bgr.clone());
    if (static_cast<int>(kept.size()) > 2 * samples) {  // unknown length: thin out
      std::vector<cv::Mat> thinned;
      for (std::size_t j = 0; j < kept.size(); j += 2) thinned.push_back(kept[j]);
      kept.swap(thinned);
      stride *= 2;
    }
  }
  if (kept.empty()) {
    throw core::InputError(source.Name(), 0, "", "the video has no decodable frame");
  }
  cv::Mat bg(kept[0].size(), CV_8UC3);
  std::vector<uchar> values(kept.size());
  const std::size_t mid = kept.size() / 2;
  for (int y = 0; y < bg.rows; ++y) {
    for (int x = 0; x < bg.cols * 3; ++x) {
      for (std::size_t j = 0; j < kept.size(); ++j) values[j] = kept[j].ptr<uchar>(y)[x];
      std::nth_element(values.begin(), values.begin() + static_cast<long>(mid), values.end());
      bg.ptr<uchar>(y)[x] = values[mid];
    }
  }
  return bg;
}

void DetectMotion(const cv::Mat& bgr, const cv::Mat& background, const TrackerOptions& options,
                  const std::vector<Predictor>& predictors, double t, int frame_index,
                  std::vector<Detection>& rows, TrackSummary& summary) {
  const std::size_t n = rows.size();
  const cv::Mat fg = Foreground(bgr, background, options.foreground_threshold);
  cv::Mat labels;
  const std::vector<Blob> blobs = FindBlobs(fg, options.min_area_px2, labels);
  std::vector<cv::Point2d> predicted(n);
  for (std::size_t k = 0; k < n; ++k) predicted[k] = predictors[k].At(t);
  // A blob is split between vehicles only after their first sighting (then
  // each vehicle has a blob of its own), from their predictions.
  const std::vector<int> chosen =
      predictors[0].seen
          ? AssignByPrediction(blobs, labels, predictors, predicted, options, frame_index)
          : NameAtFirstSight(blobs, n);
  PositionsFromBlobs(blobs, labels, chosen, predicted, rows, summary);
}

}  // namespace crashlab::video
