#include "video/tracker.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "video/container_time.h"
#include "video/morphology.h"
#include "video/tag_alignment.h"
#include "video/trk.h"

namespace crashlab::video {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kArucoDictionarySize = 50;  // DICT_4X4_50
// --------------------------------------------------------------- colours

struct NamedColor {
  const char* name;
  ColorRange range;
};

// Hue bands in degrees; saturation and value floors low enough for the washed
// out colours of compressed footage, high enough to exclude grey and black.
constexpr double kSatMin = 0.18;
constexpr double kValMin = 0.15;
const NamedColor kNamedColors[] = {
    {"red", {0.0, 300, 60, kSatMin, 1, kValMin, 1}},
    {"orange", {30.0, 330, 90, kSatMin, 1, kValMin, 1}},
    {"yellow", {60.0, 0, 120, kSatMin, 1, kValMin, 1}},
    {"green", {120.0, 60, 180, kSatMin, 1, kValMin, 1}},
    {"cyan", {180.0, 120, 240, kSatMin, 1, kValMin, 1}},
    {"blue", {225.0, 165, 285, kSatMin, 1, kValMin, 1}},
    {"purple", {275.0, 215, 335, kSatMin, 1, kValMin, 1}},
    {"magenta", {310.0, 250, 10, kSatMin, 1, kValMin, 1}},
};

bool ParseRange(const std::string& text, double lo_limit, double hi_limit, double& lo, double& hi) {
  const auto dash = text.find('-', 1);
  if (dash == std::string::npos) return false;
  try {
    std::size_t n1 = 0, n2 = 0;
    const std::string a = text.substr(0, dash), b = text.substr(dash + 1);
    lo = std::stod(a, &n1);
    hi = std::stod(b, &n2);
    if (a.find_first_not_of(" ", n1) != std::string::npos ||
        b.find_first_not_of(" ", n2) != std::string::npos) {
      return false;
    }
  } catch (const std::exception&) {
    return false;
  }
  return lo >= lo_limit && lo <= hi_limit && hi >= lo_limit && hi <= hi_limit;
}

// OpenCV HSV: H 0-180 (degrees / 2), S and V 0-255.
cv::Mat ColorMask(const cv::Mat& hsv, const ColorRange& r) {
  const double s0 = r.saturation_min * 255.0, s1 = r.saturation_max * 255.0;
  const double v0 = r.value_min * 255.0, v1 = r.value_max * 255.0;
  const double h0 = r.hue_min_deg / 2.0, h1 = r.hue_max_deg / 2.0;
  cv::Mat mask;
  if (h0 <= h1) {
    cv::inRange(hsv, cv::Scalar(h0, s0, v0), cv::Scalar(h1, s1, v1), mask);
  } else {
    cv::Mat upper;
    cv::inRange(hsv, cv::Scalar(h0, s0, v0), cv::Scalar(180, s1, v1), mask);
    cv::inRange(hsv, cv::Scalar(0, s0, v0), cv::Scalar(h1, s1, v1), upper);
    mask |= upper;
  }
  return mask;
}

double HueDistance(double a, double b) {
  const double d = std::fmod(std::fabs(a - b), 360.0);
  return std::min(d, 360.0 - d);
}

// Vehicle k's marker pixels in an HSV image, in one pass: `band`, hue within
// max_hue_distance_deg of its named hue, and `core`, within half of it; both
// saturated and bright enough. Each hue goes to the nearest named hue among
// the vehicles (a coloured floor competes like one more and wins a tie).
// An explicit hsv() range: band and core are the range.
void MarkerMasks(const cv::Mat& hsv, const std::vector<VehicleToTrack>& vehicles, std::size_t k,
                 double max_hue_distance_deg, std::optional<double> floor_hue_deg, cv::Mat& band,
                 cv::Mat& core) {
  const ColorRange& c = *vehicles[k].color;
  if (!c.hue_center_deg) {
    band = ColorMask(hsv, c);
    core = band;
    return;
  }
  // Per OpenCV hue (0-179): 1 in the band, 2 also in the core.
  std::array<uchar, 256> lut{};
  for (int h = 0; h < 180; ++h) {
    for (const double limit : {max_hue_distance_deg, max_hue_distance_deg / 2}) {
      double best = limit;
      std::size_t owner = vehicles.size();
      for (std::size_t j = 0; j < vehicles.size(); ++j) {
        const auto& cj = *vehicles[j].color;
        if (!cj.hue_center_deg) continue;
        const double d = HueDistance(2.0 * h, *cj.hue_center_deg);
        if (d <= best) {
          best = d;
          owner = j;
        }
      }
      if (floor_hue_deg && HueDistance(2.0 * h, *floor_hue_deg) <= best) owner = vehicles.size();
      if (owner == k) ++lut[static_cast<std::size_t>(h)];
    }
  }
  const int s0 = cv::saturate_cast<uchar>(c.saturation_min * 255.0);
  const int s1 = cv::saturate_cast<uchar>(c.saturation_max * 255.0);
  const int v0 = cv::saturate_cast<uchar>(c.value_min * 255.0);
  const int v1 = cv::saturate_cast<uchar>(c.value_max * 255.0);
  band.create(hsv.size(), CV_8U);
  core.create(hsv.size(), CV_8U);
  for (int y = 0; y < hsv.rows; ++y) {
    const uchar* p = hsv.ptr<uchar>(y);
    uchar* b = band.ptr<uchar>(y);
    uchar* q = core.ptr<uchar>(y);
    for (int x = 0; x < hsv.cols; ++x, p += 3) {
      const bool sv = p[1] >= s0 && p[1] <= s1 && p[2] >= v0 && p[2] <= v1;
      const uchar l = sv ? lut[p[0]] : 0;
      b[x] = l != 0 ? 255 : 0;
      q[x] = l == 2 ? 255 : 0;
    }
  }
}

// --------------------------------------------------------------- silhouettes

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

// --------------------------------------------------------------- prediction

// Constant velocity in the image, in pixels per second of container time.
struct Predictor {
  bool seen = false;
  cv::Point2d position;
  cv::Point2d velocity_px_per_s{0, 0};
  double t_s = 0.0;
  int frame = -1;
  int updates = 0;
  double area_px2 = 0.0;  // running silhouette area (unmerged detections)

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

// --------------------------------------------------------------- search windows

// A prediction younger than this many frames is trusted: the vehicle is
// looked for near it (gated, and only a window of the frame is processed).
constexpr int kRecentFrames = 5;

bool Recent(const Predictor& p, int frame_index) {
  return p.seen && frame_index - p.frame <= kRecentFrames;
}

// Where vehicle `p` is looked for, in turn, while its prediction is recent:
// a window just big enough for its marker (from its running area), `pad_px`
// around it and how far it may have strayed from the prediction (its motion
// since it was seen, at least kStrayPx); then, if it is not found there whole,
// the square of +-search_radius_px. Otherwise, the whole frame.
constexpr double kStrayPx = 16.0;

std::vector<cv::Rect> SearchWindows(const Predictor& p, double t, int frame_index,
                                    double search_radius_px, double pad_px, cv::Size size) {
  const cv::Rect all(cv::Point(0, 0), size);
  if (search_radius_px <= 0 || !Recent(p, frame_index)) return {all};
  const cv::Point2d c = p.At(t);
  auto square = [&](double radius_px) {
    const int r = static_cast<int>(std::ceil(radius_px));
    return cv::Rect(cvFloor(c.x) - r, cvFloor(c.y) - r, 2 * r + 2, 2 * r + 2) & all;
  };
  const double stray = std::max(kStrayPx, cv::norm(p.velocity_px_per_s) * (t - p.t_s));
  const double small = 0.75 * std::sqrt(p.area_px2) + pad_px + stray;
  std::vector<cv::Rect> windows;
  for (const double radius : {small, search_radius_px}) {
    const cv::Rect w = square(radius);
    if (radius <= search_radius_px && w.area() > 0 && (windows.empty() || w != windows.back()))
      windows.push_back(w);
  }
  if (windows.empty()) windows.push_back(all);
  return windows;
}

// Whether `box` (in the frame), grown by `margin_px`, lies within `window`
// wherever it lies within the frame: then what was found in the window is
// what the whole frame would give.
bool Inside(cv::Rect box, int margin_px, cv::Rect window, cv::Size frame) {
  const cv::Rect grown =
      (box - cv::Point(margin_px, margin_px) + cv::Size(2 * margin_px, 2 * margin_px)) &
      cv::Rect(cv::Point(0, 0), frame);
  return (grown & window) == grown;
}

// --------------------------------------------------------------- colour mode

// What the floor looks like, from every 8th pixel of the frame (the floor
// fills most of a view from above): its median colour, and its hue when it
// is itself coloured (a beige linoleum, not a black air table: its median
// pixel is saturated and bright enough to pass for a marker colour), then the
// most common hue of its saturated pixels.
struct FloorLook {
  cv::Scalar median_bgr;
  std::optional<double> hue_deg;
};

// The floor changes slowly (lighting, a shadow): looked at again every
// kFloorLookFrames frames.
constexpr int kFloorLookFrames = 15;

FloorLook LookAtFloor(const cv::Mat& bgr) {
  // Histograms (B, G, R, S, V and hue of the saturated pixels) of every 8th
  // pixel of every 8th row.
  std::array<std::array<int, 256>, 5> hist{};
  std::array<int, 180> hue_hist{};
  cv::Mat px_hsv;
  int samples = 0;
  for (int y = 4; y < bgr.rows; y += 8) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    cv::Mat sampled(1, (bgr.cols + 3) / 8, CV_8UC3);
    int m = 0;
    for (int x = 4; x < bgr.cols; x += 8) sampled.at<cv::Vec3b>(0, m++) = row[x];
    cv::cvtColor(sampled.colRange(0, m), px_hsv, cv::COLOR_BGR2HSV);
    for (int x = 0; x < m; ++x) {
      const cv::Vec3b& q = sampled.at<cv::Vec3b>(0, x);
      const cv::Vec3b& p = px_hsv.at<cv::Vec3b>(0, x);
      for (int c = 0; c < 3; ++c) ++hist[c][q[c]];
      ++hist[3][p[1]];
      ++hist[4][p[2]];
      if (p[1] >= kSatMin * 255 && p[2] >= kValMin * 255) ++hue_hist[p[0] % 180];
    }
    samples += m;
  }
  int median[5] = {0, 0, 0, 0, 0};
  for (int c = 0; c < 5; ++c) {
    int seen = 0;
    for (int v = 0; v < 256; ++v) {
      seen += hist[c][v];
      if (2 * seen > samples) {
        median[c] = v;
        break;
      }
    }
  }
  FloorLook look;
  look.median_bgr = cv::Scalar(median[0], median[1], median[2]);
  if (median[3] >= kSatMin * 255 && median[4] >= kValMin * 255) {
    const auto mode = std::max_element(hue_hist.begin(), hue_hist.end()) - hue_hist.begin();
    look.hue_deg = 2.0 * static_cast<double>(mode);
  }
  return look;
}

// Colour mode, vehicle k's marker region within `win` (see tracker.h). False
// if there is none; `whole` tells whether the region and everything it
// depends on (pixels within 3 g of it) lie within the window, so that the
// whole frame would give the same region.
struct MarkerRegion {
  cv::Point2d centre_px;
  double area_px2 = 0.0;
  cv::Mat filled;  // the region, holes filled, over `box`
  cv::Rect box;    // in the frame
  bool whole = false;
};

// Groups of core pixels that may end up in one region: a region's pixels lie
// within g of core pixels (band near core) and closing bridges gaps of up to
// 2 g, so core pixels farther apart than 4 g never share a region. Cells of
// 4 g + 2 px: two core pixels in cells that do not touch are farther apart
// than that, so clusters of touching occupied cells hold whole regions.
struct CoreCluster {
  cv::Rect box;  // of its core pixels
  int pixels = 0;
};

struct CoreClusters {
  int cell = 1, cols = 1;
  std::vector<int> owner;  // cluster of each cell (row-major), -1 none
  std::vector<CoreCluster> clusters;

  int OwnerOf(int x, int y) const {
    return owner[static_cast<std::size_t>((y / cell) * cols + x / cell)];
  }
};

CoreClusters ClusterCore(const cv::Mat& core, int g) {
  CoreClusters out;
  if (g <= 0) {  // no growth, no closing: a region is any band component
    out.cell = std::max(core.cols, core.rows) + 1;
    out.owner = {0};
    out.clusters = {{cv::boundingRect(core), cv::countNonZero(core)}};
    return out;
  }
  const int cell = out.cell = 4 * g + 2;
  const int cols = out.cols = (core.cols + cell - 1) / cell;
  const int rows = (core.rows + cell - 1) / cell;
  std::vector<CoreCluster> cells(static_cast<std::size_t>(cols * rows));
  std::vector<int> x0(cells.size(), INT32_MAX), y0(cells.size(), INT32_MAX), x1(cells.size(), -1),
      y1(cells.size(), -1);
  for (int y = 0; y < core.rows; ++y) {
    const uchar* c = core.ptr<uchar>(y);
    const std::size_t row = static_cast<std::size_t>((y / cell) * cols);
    for (int x = 0; x < core.cols; ++x) {
      if (c[x] == 0) continue;
      const std::size_t i = row + static_cast<std::size_t>(x / cell);
      ++cells[i].pixels;
      x0[i] = std::min(x0[i], x);
      x1[i] = std::max(x1[i], x);
      y0[i] = std::min(y0[i], y);
      y1[i] = std::max(y1[i], y);
    }
  }
  out.owner.assign(cells.size(), -1);
  std::vector<bool> done(cells.size(), false);
  std::vector<int> stack;
  for (std::size_t start = 0; start < cells.size(); ++start) {
    if (done[start] || cells[start].pixels == 0) continue;
    CoreCluster cluster;
    int bx0 = INT32_MAX, by0 = INT32_MAX, bx1 = -1, by1 = -1;
    stack.assign(1, static_cast<int>(start));
    done[start] = true;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const std::size_t u = static_cast<std::size_t>(i);
      out.owner[u] = static_cast<int>(out.clusters.size());
      cluster.pixels += cells[u].pixels;
      bx0 = std::min(bx0, x0[u]);
      by0 = std::min(by0, y0[u]);
      bx1 = std::max(bx1, x1[u]);
      by1 = std::max(by1, y1[u]);
      const int cx = i % cols, cy = i / cols;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = cx + dx, ny = cy + dy;
          if (nx < 0 || ny < 0 || nx >= cols || ny >= rows) continue;
          const std::size_t j = static_cast<std::size_t>(ny * cols + nx);
          if (done[j] || cells[j].pixels == 0) continue;
          done[j] = true;
          stack.push_back(static_cast<int>(j));
        }
      }
    }
    cluster.box = cv::Rect(cv::Point(bx0, by0), cv::Point(bx1 + 1, by1 + 1));
    out.clusters.push_back(cluster);
  }
  return out;
}

bool FindMarkerRegion(const cv::Mat& bgr, cv::Rect win, const std::vector<VehicleToTrack>& vehicles,
                      std::size_t k, const TrackerOptions& options,
                      std::optional<double> floor_hue_deg, const DiscMorphology& disc, bool recent,
                      cv::Point2d predicted, MarkerRegion& out) {
  const int g = static_cast<int>(std::ceil(options.marker_grow_px));
  cv::Mat hsv, band_win, core_win;
  cv::cvtColor(bgr(win), hsv, cv::COLOR_BGR2HSV);
  // The core of the hue band (half the distance) decides which region is
  // the vehicle's: bright structures of a neighbouring hue (a yellowish
  // scale bar beside a red marker, a beige floor) must not win on pixel
  // count. The region then takes in the whole band, but only near core
  // pixels, so a floor of a neighbouring hue never joins it.
  MarkerMasks(hsv, vehicles, k, options.max_hue_distance_deg, floor_hue_deg, band_win, core_win);
  // The chosen region: most core pixels (at least min_marker_area_px2),
  // within the gate of a recent prediction.
  double best = options.min_marker_area_px2 - 0.5;
  cv::Mat region;       // the chosen region's pixels, over region_box
  cv::Rect region_box;  // in the window
  // Each cluster of core pixels (see CoreCluster) on its own, over its box
  // grown by 3 g (everything a region depends on): the rest of the window,
  // stray pixels of the colour in particular, is left out, with identical
  // results. A cluster with fewer core pixels than the best so far cannot
  // hold a better region. Only the cluster's own core pixels count (another
  // cluster's may reach into the box, and form regions of their own there).
  const CoreClusters clusters = ClusterCore(core_win, g);
  for (std::size_t a = 0; a < clusters.clusters.size(); ++a) {
    const CoreCluster& cluster = clusters.clusters[a];
    if (cluster.pixels <= best) continue;
    const cv::Rect sub = (cluster.box - cv::Point(3 * g, 3 * g) + cv::Size(6 * g, 6 * g)) &
                         cv::Rect(cv::Point(0, 0), core_win.size());
    const cv::Mat core = core_win(sub), band = band_win(sub);
    const cv::Point origin = win.tl() + sub.tl();  // of `sub` in the frame
    cv::Mat marker;
    if (g > 0) {
      cv::Mat near_core;
      disc.Dilate(core, near_core);
      marker = band & near_core;
      // Bridges an uncoloured pattern (a puck's spokes) inside the marker.
      disc.Close(marker, marker);
    } else {
      marker = band;
    }
    // Labels, and per label its core pixels (count, sum) and bounding box.
    cv::Mat labels;
    const int count = cv::connectedComponents(marker, labels, 8, CV_32S);
    const std::size_t nl = static_cast<std::size_t>(count);
    std::vector<double> core_count(nl, 0.0);
    std::vector<cv::Point2d> core_sum(nl, cv::Point2d(0, 0));
    std::vector<int> lx0(nl, INT32_MAX), ly0(nl, INT32_MAX), lx1(nl, -1), ly1(nl, -1);
    for (int y = 0; y < core.rows; ++y) {
      const uchar* c = core.ptr<uchar>(y);
      const int* l = labels.ptr<int>(y);
      for (int x = 0; x < core.cols; ++x) {
        if (l[x] == 0) continue;
        const std::size_t li = static_cast<std::size_t>(l[x]);
        lx0[li] = std::min(lx0[li], x);
        lx1[li] = std::max(lx1[li], x);
        ly0[li] = std::min(ly0[li], y);
        ly1[li] = std::max(ly1[li], y);
        if (c[x] == 0 || clusters.OwnerOf(x + sub.x, y + sub.y) != static_cast<int>(a)) continue;
        core_count[li] += 1.0;
        core_sum[li] += cv::Point2d(x, y);
      }
    }
    int chosen = 0;
    for (int l = 1; l < count; ++l) {
      const double c = core_count[static_cast<std::size_t>(l)];
      if (c <= best) continue;
      const cv::Point2d centre =
          core_sum[static_cast<std::size_t>(l)] / c + cv::Point2d(origin.x, origin.y);
      if (recent && cv::norm(centre - predicted) > options.gate_px) continue;
      best = c;
      chosen = l;
    }
    if (chosen == 0) continue;
    const std::size_t ci = static_cast<std::size_t>(chosen);
    const cv::Rect box(cv::Point(lx0[ci], ly0[ci]), cv::Point(lx1[ci] + 1, ly1[ci] + 1));
    region = labels(box) == chosen;
    region_box = box + sub.tl();
  }
  if (region.empty()) return false;
  // The chosen region, holes (a pattern, a dot) filled.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(region, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  out.filled = cv::Mat::zeros(region.size(), CV_8U);
  cv::drawContours(out.filled, contours, -1, cv::Scalar(255), cv::FILLED);
  const cv::Moments m = cv::moments(out.filled, true);
  if (m.m00 <= 0) return false;
  out.box = region_box + win.tl();
  out.centre_px = cv::Point2d(out.box.x + m.m10 / m.m00, out.box.y + m.m01 / m.m00);
  out.area_px2 = m.m00;
  out.whole = Inside(out.box, 3 * g, win, bgr.size());
  return true;
}

// Colour mode, one frame: each vehicle's marker region, in the first of its
// search windows that holds it whole.
void DetectColor(const cv::Mat& bgr, const std::vector<VehicleToTrack>& vehicles,
                 const TrackerOptions& options, const std::vector<Predictor>& predictors, double t,
                 int frame_index, const FloorLook& floor, std::vector<TrackPoint>& rows,
                 TrackSummary& summary) {
  const std::size_t n = vehicles.size();
  const int g = static_cast<int>(std::ceil(options.marker_grow_px));
  const DiscMorphology disc(g);
  std::vector<cv::Mat> regions(n);  // filled marker regions, in region_boxes
  std::vector<cv::Rect> region_boxes(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bool recent = Recent(predictors[k], frame_index);
    const cv::Point2d predicted = predictors[k].At(t);
    MarkerRegion found;
    bool any = false;
    for (const cv::Rect& win : SearchWindows(predictors[k], t, frame_index,
                                             options.search_radius_px, 3 * g, bgr.size())) {
      MarkerRegion m;
      if (!FindMarkerRegion(bgr, win, vehicles, k, options, floor.hue_deg, disc, recent, predicted,
                            m)) {
        continue;
      }
      found = std::move(m);
      any = true;
      if (found.whole) break;
    }
    if (!any) continue;
    TrackPoint& r = rows[k];
    r.u_px = found.centre_px.x;
    r.v_px = found.centre_px.y;
    r.area_px2 = found.area_px2;
    regions[k] = found.filled;
    region_boxes[k] = found.box;
    const cv::Rect& in_frame = found.box;
    const bool border = in_frame.x == 0 || in_frame.y == 0 ||
                        in_frame.x + in_frame.width == bgr.cols ||
                        in_frame.y + in_frame.height == bgr.rows;
    r.quality = border ? TrackQuality::kBorder : TrackQuality::kOk;
  }
  // Touching markers (closer than twice the growth, each taken as a disc of
  // its area): flagged "merged", as a merged silhouette is in motion mode.
  std::vector<bool> merged(n, false);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      if (!rows[a].found() || !rows[b].found()) continue;
      const double reach = std::sqrt(rows[a].area_px2 / M_PI) + std::sqrt(rows[b].area_px2 / M_PI) +
                           2.0 * options.marker_grow_px;
      if (std::hypot(rows[a].u_px - rows[b].u_px, rows[a].v_px - rows[b].v_px) < reach) {
        merged[a] = merged[b] = true;
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!rows[k].found()) continue;
    if (merged[k]) {
      rows[k].quality = TrackQuality::kMerged;
      ++summary.merged_frames[k];
      continue;  // growing would take in the neighbour's rim
    }
    if (g == 0) continue;
    // An uncoloured rim (a puck's) belongs to the vehicle: the region grows
    // by marker_grow_px into pixels that differ from the floor. Around a cap
    // on a robot's body the growth is a plain dilation (the body surrounds
    // it), which keeps the centre.
    const cv::Rect grown_box = (region_boxes[k] - cv::Point(g, g) + cv::Size(2 * g, 2 * g)) &
                               cv::Rect(cv::Point(0, 0), bgr.size());
    cv::Mat grown = cv::Mat::zeros(grown_box.size(), CV_8U);
    regions[k].copyTo(
        grown(cv::Rect(region_boxes[k].tl() - grown_box.tl(), region_boxes[k].size())));
    cv::Mat dilated, diff;
    disc.Dilate(grown, dilated);
    cv::absdiff(bgr(grown_box), floor.median_bgr, diff);
    cv::Mat max_diff;
    cv::extractChannel(diff, max_diff, 0);
    for (int c = 1; c < 3; ++c) {
      cv::Mat ch;
      cv::extractChannel(diff, ch, c);
      max_diff = cv::max(max_diff, ch);
    }
    grown |= dilated & (max_diff > options.foreground_threshold);
    const cv::Moments m = cv::moments(grown, true);
    rows[k].u_px = grown_box.x + m.m10 / m.m00;
    rows[k].v_px = grown_box.y + m.m01 / m.m00;
    rows[k].area_px2 = m.m00;
  }
}

// --------------------------------------------------------------- ArUco mode

// Where two segments' lines cross: a tag's diagonals meet at the projective
// image of its centre (a perspective map keeps lines and incidence).
cv::Point2d DiagonalsCross(const cv::Point2d c[4]) {
  const cv::Point2d d1 = c[2] - c[0], d2 = c[3] - c[1], w = c[1] - c[0];
  const double den = d1.x * d2.y - d1.y * d2.x;
  if (std::fabs(den) < 1e-12) return 0.25 * (c[0] + c[1] + c[2] + c[3]);
  const double s = (w.x * d2.y - w.y * d2.x) / den;
  return c[0] + s * d1;
}

class ArucoDetector {
 public:
  ArucoDetector()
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
              int frame_index, std::vector<TrackPoint>& rows) {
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

  static void Store(const Tag& tag, cv::Size size, TrackPoint& r) {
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

// --------------------------------------------------------------- video

struct Decoded {
  cv::Mat bgr;
  double t_s = 0.0;
};

cv::VideoCapture OpenVideo(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw core::InputError(path, 0, "", "no such video file");
  if (!std::filesystem::is_regular_file(path, ec))
    throw core::InputError(path, 0, "", "not a regular file");
  cv::VideoCapture cap;
  try {
    cap.open(path, cv::CAP_FFMPEG);
  } catch (const cv::Exception& e) {
    throw core::InputError(path, 0, "", "cannot decode the video: " + e.msg);
  }
  if (!cap.isOpened()) {
    throw core::InputError(path, 0, "",
                           "cannot decode: not a video, or its header is damaged or missing (a "
                           "truncated file whose index is at the end cannot be read at all)");
  }
  return cap;
}

bool ReadFrame(cv::VideoCapture& cap, Decoded& out) {
  bool ok = false;
  try {
    ok = cap.read(out.bgr);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || out.bgr.empty()) return false;
  if (out.bgr.channels() == 1) cv::cvtColor(out.bgr, out.bgr, cv::COLOR_GRAY2BGR);
  out.t_s = cap.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
  return true;
}

// Decodes ahead on a thread of its own, so that decoding the next frames and
// tracking this one overlap (on two cores, tracking then costs little more
// than decoding). A few frame buffers circulate between the two threads,
// reused, never copied.
class FrameReader {
 public:
  explicit FrameReader(cv::VideoCapture& cap) : cap_(cap), slots_(kSlots) {
    for (int i = 0; i < kSlots; ++i) free_.push_back(i);
    thread_ = std::thread([this] { Run(); });
  }
  ~FrameReader() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }
  FrameReader(const FrameReader&) = delete;
  FrameReader& operator=(const FrameReader&) = delete;

  // The next frame in decoding order, or nullptr after the last one (or the
  // first that fails to decode). The frame returned before is given back.
  const Decoded* Next() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (current_ >= 0) free_.push_back(current_);
    current_ = -1;
    changed_.notify_all();
    changed_.wait(lock, [this] { return !ready_.empty() || ended_; });
    if (ready_.empty()) {
      if (error_) std::rethrow_exception(error_);
      return nullptr;
    }
    current_ = ready_.front();
    ready_.pop_front();
    return &slots_[static_cast<std::size_t>(current_)];
  }

 private:
  static constexpr int kSlots = 6;

  void Run() {
    try {
      for (;;) {
        int slot = -1;
        {
          std::unique_lock<std::mutex> lock(mutex_);
          changed_.wait(lock, [this] { return !free_.empty() || stop_; });
          if (stop_) break;
          slot = free_.front();
          free_.pop_front();
        }
        const bool ok = ReadFrame(cap_, slots_[static_cast<std::size_t>(slot)]);
        std::lock_guard<std::mutex> lock(mutex_);
        if (!ok) break;
        ready_.push_back(slot);
        changed_.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ended_ = true;
    changed_.notify_all();
  }

  cv::VideoCapture& cap_;
  std::vector<Decoded> slots_;
  std::deque<int> free_, ready_;  // slot indices
  int current_ = -1;              // held by the consumer
  bool stop_ = false, ended_ = false;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
};

// Median of sampled frames: the background that unmarked moving objects
// stand out from.
cv::Mat MedianBackground(const std::string& path, int samples, int frames_in_container) {
  cv::VideoCapture cap = OpenVideo(path);
  int stride =
      frames_in_container > 0 ? std::max(1, (frames_in_container + samples - 1) / samples) : 1;
  std::vector<cv::Mat> kept;
  Decoded d;
  for (int i = 0; ReadFrame(cap, d); ++i) {
    if (i % stride != 0) continue;
    kept.push_back(d.bgr.clone());
    if (static_cast<int>(kept.size()) > 2 * samples) {  // unknown length: thin out
      std::vector<cv::Mat> thinned;
      for (std::size_t j = 0; j < kept.size(); j += 2) thinned.push_back(kept[j]);
      kept.swap(thinned);
      stride *= 2;
    }
  }
  if (kept.empty()) throw core::InputError(path, 0, "", "the video has no decodable frame");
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

std::string ColorText(const ColorRange& r) {
  char buf[128];
  if (r.hue_center_deg) {
    std::snprintf(buf, sizeof buf, "(hue %g deg, saturation >= %g, value >= %g)", *r.hue_center_deg,
                  r.saturation_min, r.value_min);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "hsv(%g-%g, %g-%g, %g-%g)", r.hue_min_deg, r.hue_max_deg,
                r.saturation_min, r.saturation_max, r.value_min, r.value_max);
  return buf;
}

// --------------------------------------------------------------- overlay

class Overlay {
 public:
  Overlay(const std::string& path, double fps, cv::Size size) : path_(path) {
    if (path.empty()) return;
    const std::filesystem::path p(path);
    std::error_code ec;
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
    // Same directory, same extension (the writer picks the container from it).
    // (Appended piecewise: GCC 12 warns falsely on "." + string.)
    std::string name = ".";
    name += p.stem().string();
    name += ".partial";
    name += p.extension().string();
    tmp_ = (p.parent_path() / name).string();
    writer_.open(tmp_, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps > 0 ? fps : 30.0, size);
    if (!writer_.isOpened()) throw core::InputError(path, 0, "", "cannot write the overlay video");
  }
  ~Overlay() {
    if (!tmp_.empty()) {
      writer_.release();
      std::error_code ec;
      std::filesystem::remove(tmp_, ec);
    }
  }
  bool enabled() const { return !path_.empty(); }
  void Write(const cv::Mat& frame) { writer_.write(frame); }
  void Commit() {
    if (path_.empty()) return;
    writer_.release();
    std::error_code ec;
    std::filesystem::rename(tmp_, path_, ec);
    if (ec)
      throw core::InputError(path_, 0, "",
                             "cannot move the overlay video into place: " + ec.message());
    tmp_.clear();
  }

 private:
  std::string path_, tmp_;
  cv::VideoWriter writer_;
};

const cv::Scalar kPalette[] = {{255, 128, 0}, {0, 0, 255},   {0, 200, 0},
                               {0, 220, 255}, {255, 0, 255}, {255, 255, 0}};

void Draw(cv::Mat& frame, const std::vector<TrackPoint>& rows,
          const std::vector<VehicleToTrack>& vehicles, const std::vector<Predictor>& predictors,
          double t_s, int frame_index) {
  for (const TrackPoint& p : rows) {
    const cv::Scalar col = kPalette[p.vehicle % 6];
    const std::string& name = vehicles[p.vehicle].name;
    if (p.found()) {
      const cv::Point c(cvRound(p.u_px), cvRound(p.v_px));
      const int r = std::max(4, cvRound(std::sqrt(p.area_px2 / M_PI)));
      if (p.marker_corners_px) {
        std::vector<cv::Point> quad;
        for (const Point2& q : *p.marker_corners_px) quad.emplace_back(cvRound(q.x), cvRound(q.y));
        cv::polylines(frame, quad, true, col, 1, cv::LINE_AA);
        cv::line(frame, quad[0], quad[1], col, 2, cv::LINE_AA);  // the tag's front edge
      } else {
        cv::circle(frame, c, r, col, 1, cv::LINE_AA);
      }
      cv::drawMarker(frame, c, col, cv::MARKER_CROSS, 6, 1);
      std::string label = name;
      if (p.quality != TrackQuality::kOk)
        label += std::string(" (") + TrackQualityName(p.quality) + ")";
      cv::putText(frame, label, c + cv::Point(r + 2, -r), cv::FONT_HERSHEY_SIMPLEX, 0.35, col, 1,
                  cv::LINE_AA);
    } else if (predictors[p.vehicle].seen) {
      const cv::Point2d q = predictors[p.vehicle].At(t_s);
      cv::drawMarker(frame, cv::Point(cvRound(q.x), cvRound(q.y)), col, cv::MARKER_TILTED_CROSS, 8,
                     1);
      cv::putText(frame, name + " (gap)", cv::Point(cvRound(q.x) + 6, cvRound(q.y)),
                  cv::FONT_HERSHEY_SIMPLEX, 0.35, col, 1, cv::LINE_AA);
    }
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame %d  t=%.3f s", frame_index, t_s);
  cv::putText(frame, buf, cv::Point(4, frame.rows - 6), cv::FONT_HERSHEY_SIMPLEX, 0.35,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

}  // namespace

// ------------------------------------------------------------------ public

std::optional<ColorRange> ParseMarkerColor(const std::string& text) {
  for (const auto& c : kNamedColors) {
    if (text == c.name) return c.range;
  }
  if (text.rfind("hsv(", 0) == 0 && text.size() > 5 && text.back() == ')') {
    std::vector<std::string> parts;
    std::stringstream s(text.substr(4, text.size() - 5));
    std::string part;
    while (std::getline(s, part, ',')) {
      const auto first = part.find_first_not_of(' ');
      const auto last = part.find_last_not_of(' ');
      parts.push_back(first == std::string::npos ? "" : part.substr(first, last - first + 1));
    }
    if (parts.size() != 3) return std::nullopt;
    ColorRange r;
    if (!ParseRange(parts[0], 0, 360, r.hue_min_deg, r.hue_max_deg)) return std::nullopt;
    if (!ParseRange(parts[1], 0, 1, r.saturation_min, r.saturation_max) ||
        r.saturation_min > r.saturation_max) {
      return std::nullopt;
    }
    if (!ParseRange(parts[2], 0, 1, r.value_min, r.value_max) || r.value_min > r.value_max)
      return std::nullopt;
    return r;
  }
  return std::nullopt;
}

const char* TrackQualityName(TrackQuality quality) {
  switch (quality) {
    case TrackQuality::kOk:
      return "ok";
    case TrackQuality::kBorder:
      return "border";
    case TrackQuality::kMerged:
      return "merged";
    case TrackQuality::kGap:
      return "gap";
    case TrackQuality::kTruncated:
      return "truncated";
  }
  return "?";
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
  s << " (" << width_px << "x" << height_px << ") in " << seconds << " s";
  if (seconds > 0) s << " (" << static_cast<int>(frames_read / seconds) << " frames/s)";
  s << "; found per vehicle:";
  for (std::size_t i = 0; i < found_frames.size(); ++i) {
    s << " " << found_frames[i];
    if (i < merged_frames.size() && merged_frames[i] > 0)
      s << " (" << merged_frames[i] << " merged)";
  }
  s << "; " << gaps.size() << " gap(s)";
  if (truncated) s << "; TRUNCATED: " << truncation;
  return s.str();
}

VideoInfo ProbeVideo(const std::string& video_path) {
  cv::VideoCapture cap = OpenVideo(video_path);
  VideoInfo info;
  info.width_px = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH));
  info.height_px = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  const double frames = cap.get(cv::CAP_PROP_FRAME_COUNT);
  info.frames = frames > 0 ? static_cast<int>(std::lround(frames)) : -1;
  if (info.width_px <= 0 || info.height_px <= 0) {
    throw core::InputError(video_path, 0, "", "the video names no image size");
  }
  return info;
}

TrackResult TrackVideo(const std::string& video_path, const std::vector<VehicleToTrack>& vehicles,
                       const TrackerOptions& options,
                       const std::function<void(int, int)>& progress) {
  options.Check();
  const auto started = std::chrono::steady_clock::now();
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
  } else if (static_cast<int>(vehicles.size()) != options.count) {
    throw core::InputError("", 0, "count",
                           "motion mode follows --count " + std::to_string(options.count) +
                               " objects but " + std::to_string(vehicles.size()) +
                               " vehicles were given");
  }

  cv::VideoCapture cap = OpenVideo(video_path);
  const double count_prop = cap.get(cv::CAP_PROP_FRAME_COUNT);
  TrackResult result;
  TrackSummary& summary = result.summary;
  summary.frames_in_container = count_prop > 0 ? static_cast<int>(std::lround(count_prop)) : -1;
  const double nominal_fps = cap.get(cv::CAP_PROP_FPS);  // playback rate of the overlay only
  const std::size_t n = vehicles.size();
  summary.found_frames.assign(n, 0);
  summary.merged_frames.assign(n, 0);

  cv::Mat background;
  if (options.mode == TrackMode::kMotion)
    background =
        MedianBackground(video_path, options.background_samples, summary.frames_in_container);

  std::vector<Predictor> predictors(n);
  std::vector<std::optional<TrackGap>> open_gaps(n);
  std::unique_ptr<Overlay> overlay;
  ArucoDetector aruco;
  // Decoding starts now, while the container's timestamps are read (the
  // capture is the reader's from here on).
  FrameReader reader(cap);
  const std::vector<double> container_times = ContainerFrameTimes(video_path);
  FloorLook floor;  // colour mode
  int frame_index = 0;
  double last_t = 0.0;
  for (const Decoded* next; (next = reader.Next()) != nullptr; ++frame_index) {
    const Decoded& d = *next;
    const cv::Mat& bgr = d.bgr;
    if (frame_index == 0) {
      summary.width_px = bgr.cols;
      summary.height_px = bgr.rows;
      overlay = std::make_unique<Overlay>(options.overlay_path, nominal_fps, bgr.size());
    } else if (bgr.cols != summary.width_px || bgr.rows != summary.height_px) {
      summary.truncation = "frame " + std::to_string(frame_index) + " changes the image size";
      break;
    }
    // The container's presentation time; OpenCV's own value where it has one
    // (it is 0 for the frames drained from the decoder at the end).
    const bool decoder_time_valid = frame_index == 0 || d.t_s > last_t;
    double t = d.t_s;
    if (static_cast<std::size_t>(frame_index) < container_times.size()) {
      const double ct = container_times[static_cast<std::size_t>(frame_index)];
      if (!decoder_time_valid || std::fabs(ct - d.t_s) < 1e-3) t = ct;
    } else if (!decoder_time_valid) {
      summary.truncation = "frame " + std::to_string(frame_index) + " has no timestamp";
      break;
    }
    last_t = t;
    std::vector<TrackPoint> rows(n);
    for (std::size_t k = 0; k < n; ++k) {
      rows[k].t_s = t;
      rows[k].frame = frame_index;
      rows[k].vehicle = static_cast<int>(k);
      rows[k].quality = TrackQuality::kGap;
    }
    if (options.mode == TrackMode::kColor) {
      if (frame_index % kFloorLookFrames == 0) floor = LookAtFloor(bgr);
      DetectColor(bgr, vehicles, options, predictors, t, frame_index, floor, rows, summary);
    } else if (options.mode == TrackMode::kAruco) {
      aruco.Detect(bgr, vehicles, options, predictors, t, frame_index, rows);
    } else {
      const cv::Mat& reference = background;
      if (reference.size() != bgr.size()) {
        summary.truncation =
            "frame " + std::to_string(frame_index) + " differs in size from the background";
        break;
      }
      const cv::Mat fg = Foreground(bgr, reference, options.foreground_threshold);
      cv::Mat labels;
      const std::vector<Blob> blobs = FindBlobs(fg, options.min_area_px2, labels);

      // For each vehicle: the blob it is in (-1 none) and the seed for a split.
      std::vector<int> chosen(n, -1);
      std::vector<cv::Point2d> seed(n);
      std::vector<cv::Point2d> predicted(n);
      for (std::size_t k = 0; k < n; ++k) predicted[k] = predictors[k].At(t);

      if (!predictors[0].seen) {
        // Unmarked objects are named in the order found (left to right) at the
        // first frame that shows exactly that many silhouettes: all of them
        // apart and nothing else moving (not a cut or a fade).
        if (blobs.size() == n) {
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
        }
      } else {
        // Assignment by distance to the predictions, among the largest blobs.
        std::vector<int> candidates(blobs.size());
        std::iota(candidates.begin(), candidates.end(), 0);
        std::stable_sort(candidates.begin(), candidates.end(),
                         [&](int a, int b) { return blobs[a].area > blobs[b].area; });
        if (candidates.size() > 2 * n + 2) candidates.resize(2 * n + 2);
        std::vector<std::vector<double>> cost(n, std::vector<double>(candidates.size()));
        for (std::size_t k = 0; k < n; ++k) {
          for (std::size_t c = 0; c < candidates.size(); ++c) {
            const cv::Point2d p = blobs[candidates[c]].centroid;
            const double dist = cv::norm(p - predicted[k]);
            const bool recent = frame_index - predictors[k].frame <= 5;
            // A silhouette far from the vehicle's size is something else (a cut,
            // a title, a hand); twice the size is allowed: a merged pair.
            const double ratio = predictors[k].area_px2 > 0
                                     ? blobs[candidates[c]].area / predictors[k].area_px2
                                     : 1.0;
            if (ratio > options.max_area_ratio || ratio < 1.0 / options.max_area_ratio) {
              cost[k][c] = std::numeric_limits<double>::infinity();
              continue;
            }
            // Lost for a while: any blob is better than none, nearer ones first.
            cost[k][c] =
                recent ? (dist <= options.gate_px ? dist : std::numeric_limits<double>::infinity())
                       : options.gate_px * dist / (dist + options.gate_px);
          }
        }
        const std::vector<int> a = Assign(cost, options.gate_px, candidates.size());
        for (std::size_t k = 0; k < n; ++k) {
          if (a[k] >= 0) chosen[k] = candidates[a[k]];
          seed[k] = predicted[k];
        }
        // A vehicle left without a blob whose prediction lies on another
        // vehicle's blob: the two have merged.
        for (std::size_t k = 0; k < n; ++k) {
          if (chosen[k] >= 0) continue;
          const cv::Point q(cvRound(predicted[k].x), cvRound(predicted[k].y));
          int hit = -1;
          if (q.x >= 0 && q.y >= 0 && q.x < labels.cols && q.y < labels.rows &&
              labels.at<int>(q) > 0) {
            for (std::size_t b = 0; b < blobs.size(); ++b) {
              if (blobs[b].label == labels.at<int>(q)) hit = static_cast<int>(b);
            }
          }
          if (hit >= 0 && std::count(chosen.begin(), chosen.end(), hit) > 0) chosen[k] = hit;
        }
      }

      // Positions: the blob's centroid, or a share of a merged blob.
      std::map<int, std::vector<std::size_t>> by_blob;
      for (std::size_t k = 0; k < n; ++k) {
        if (chosen[k] >= 0) by_blob[chosen[k]].push_back(k);
      }
      for (const auto& [b, members] : by_blob) {
        const Blob& blob = blobs[b];
        if (members.size() == 1) {
          TrackPoint& r = rows[members[0]];
          r.u_px = blob.centroid.x;
          r.v_px = blob.centroid.y;
          r.area_px2 = blob.area;
          r.quality = blob.touches_border ? TrackQuality::kBorder : TrackQuality::kOk;
          continue;
        }
        std::vector<cv::Point2d> seeds;
        for (std::size_t k : members) seeds.push_back(seed[k]);
        const auto parts = SplitBlob(labels, blob, seeds);
        for (std::size_t j = 0; j < members.size(); ++j) {
          TrackPoint& r = rows[members[j]];
          if (parts[j].second <= 0) continue;  // stays a gap
          r.u_px = parts[j].first.x;
          r.v_px = parts[j].first.y;
          r.area_px2 = parts[j].second;
          r.quality = TrackQuality::kMerged;
          ++summary.merged_frames[members[j]];
        }
      }
    }  // motion mode
    for (std::size_t k = 0; k < n; ++k) {
      TrackPoint& r = rows[k];
      if (r.found()) {
        predictors[k].Update({r.u_px, r.v_px}, t, frame_index);
        if (r.quality != TrackQuality::kMerged) {
          double& a = predictors[k].area_px2;
          a = a > 0 ? 0.8 * a + 0.2 * r.area_px2 : r.area_px2;
        }
        ++summary.found_frames[k];
        if (open_gaps[k]) {
          summary.gaps.push_back(*open_gaps[k]);
          open_gaps[k].reset();
        }
      } else {
        r.u_px = r.v_px = kNaN;
        if (!open_gaps[k]) {
          open_gaps[k] = TrackGap{static_cast<int>(k), frame_index, frame_index, t, t};
        } else {
          open_gaps[k]->last_frame = frame_index;
          open_gaps[k]->last_t_s = t;
        }
      }
    }
    if (overlay && overlay->enabled()) {
      cv::Mat drawn = bgr.clone();
      Draw(drawn, rows, vehicles, predictors, t, frame_index);
      overlay->Write(drawn);
    }
    result.points.insert(result.points.end(), rows.begin(), rows.end());
    if (progress) progress(frame_index + 1, summary.frames_in_container);
  }
  summary.frames_read = frame_index;
  for (std::size_t k = 0; k < n; ++k) {
    if (open_gaps[k]) summary.gaps.push_back(*open_gaps[k]);
  }
  std::stable_sort(summary.gaps.begin(), summary.gaps.end(),
                   [](const TrackGap& a, const TrackGap& b) {
                     return a.first_frame < b.first_frame ||
                            (a.first_frame == b.first_frame && a.vehicle < b.vehicle);
                   });
  if (frame_index == 0)
    throw core::InputError(video_path, 0, "", "the video has no decodable frame");
  if (!summary.truncation.empty() ||
      (summary.frames_in_container > 0 && frame_index < summary.frames_in_container)) {
    summary.truncated = true;
    char buf[300];
    std::snprintf(buf, sizeof buf,
                  "decoding stopped after %d of the %d frames the container announces (last good "
                  "t=%.6f s)%s%s; "
                  "the file is cut short or damaged",
                  frame_index, summary.frames_in_container, last_t,
                  summary.truncation.empty() ? "" : ": ", summary.truncation.c_str());
    summary.truncation = buf;
    for (std::size_t k = 0; k < n; ++k) {
      TrackPoint r;
      r.t_s = kNaN;
      r.frame = frame_index;
      r.vehicle = static_cast<int>(k);
      r.quality = TrackQuality::kTruncated;
      r.u_px = r.v_px = kNaN;
      result.points.push_back(r);
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (summary.found_frames[k] == 0) {
      const std::string how =
          color_mode
              ? "no region of its marker colour " + ColorText(*vehicles[k].color) + " in any frame"
          : options.mode == TrackMode::kAruco
              ? "no ArUco tag (DICT_4X4_50) with id " + std::to_string(vehicles[k].aruco_id) +
                    " in any frame"
              : "fewer than " + std::to_string(n) + " moving objects in every frame";
      throw core::InputError(video_path, 0, "vehicles[" + std::to_string(k) + "]",
                             "vehicle '" + vehicles[k].name + "' was never found in " +
                                 std::to_string(frame_index) + " frames: " + how);
    }
  }
  if (overlay) overlay->Commit();
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return result;
}

namespace {

void Headings(double min_speed, TrackResult& result) {
  std::map<int, std::vector<TrackPoint*>> by_vehicle;
  for (TrackPoint& p : result.points) {
    if (p.found() && p.floor_m) by_vehicle[p.vehicle].push_back(&p);
  }
  for (auto& [v, pts] : by_vehicle) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (pts[i]->heading_rad) continue;  // a tag's own axis
      const TrackPoint* a = pts[i];
      const TrackPoint* b = pts[i];
      if (i > 0 && pts[i]->frame - pts[i - 1]->frame <= 2) a = pts[i - 1];
      if (i + 1 < pts.size() && pts[i + 1]->frame - pts[i]->frame <= 2) b = pts[i + 1];
      const double dt = b->t_s - a->t_s;
      if (a == b || !(dt > 0)) continue;
      const double vx = (b->floor_m->x - a->floor_m->x) / dt;
      const double vy = (b->floor_m->y - a->floor_m->y) / dt;
      if (std::hypot(vx, vy) >= min_speed && std::hypot(vx, vy) > 0)
        pts[i]->heading_rad = std::atan2(vy, vx);
    }
  }
}

// Positions through `plane_from_image` (pixel, vehicle) -> plane point; a
// tag's centre and axis from its corners mapped to its plane (the crossing of
// the mapped diagonals is the tag's centre exactly; the axis points from the
// rear edge's midpoint to the front edge's).
void MapPoints(
    const std::function<std::optional<Point2>(const TrackPoint&, Point2)>& plane_from_image,
    double min_speed, TrackResult& result) {
  for (TrackPoint& p : result.points) {
    p.floor_m.reset();
    p.heading_rad.reset();
    if (!p.found()) continue;
    if (!p.marker_corners_px) {
      p.floor_m = plane_from_image(p, {p.u_px, p.v_px});
      continue;
    }
    cv::Point2d c[4];
    bool ok = true;
    for (int i = 0; i < 4; ++i) {
      const auto q = plane_from_image(p, (*p.marker_corners_px)[static_cast<std::size_t>(i)]);
      ok = ok && q.has_value();
      if (q) c[i] = {q->x, q->y};
    }
    if (!ok) continue;
    const cv::Point2d centre = DiagonalsCross(c);
    const cv::Point2d forward = c[0] + c[1] - c[2] - c[3];
    p.floor_m = Point2{centre.x, centre.y};
    p.heading_rad = std::atan2(forward.y, forward.x);
  }
  Headings(min_speed, result);
}

}  // namespace

void MapTracksToFloor(const Camera& camera, double min_speed_for_heading_mps, TrackResult& result,
                      const std::vector<double>& plane_heights_m) {
  for (const TrackPoint& p : result.points) {
    CRASHLAB_CHECK(plane_heights_m.empty() ||
                       (p.vehicle >= 0 && p.vehicle < static_cast<int>(plane_heights_m.size())),
                   "one plane height per vehicle");
  }
  MapPoints(
      [&](const TrackPoint& p, Point2 px) {
        const double z = plane_heights_m.empty() ? 0.0 : plane_heights_m[p.vehicle];
        return PlaneFromImage(camera, px, z);
      },
      min_speed_for_heading_mps, result);
}

void MapTracksToFloor(const TrkProject& project, double min_speed_for_heading_mps,
                      TrackResult& result) {
  const Point2 scale = project.ScaleToVideo(result.summary.width_px, result.summary.height_px);
  MapPoints(
      [&](const TrackPoint& p, Point2 px) -> std::optional<Point2> {
        return project.FloorFromImage(p.frame, {(px.x + kTrackerPixelOffsetPx) / scale.x,
                                                (px.y + kTrackerPixelOffsetPx) / scale.y});
      },
      min_speed_for_heading_mps, result);
}

std::string TracksCsv(const std::vector<std::string>& vehicle_names, const TrackResult& result) {
  std::string out = "t_s,frame,vehicle,x_m,y_m,heading_deg,u_px,v_px,quality\n";
  char buf[256];
  for (const TrackPoint& p : result.points) {
    CRASHLAB_CHECK(p.vehicle >= 0 && p.vehicle < static_cast<int>(vehicle_names.size()),
                   "vehicle index");
    std::string t =
        std::isfinite(p.t_s) ? (std::snprintf(buf, sizeof buf, "%.6f", p.t_s), buf) : "";
    out += t;
    std::snprintf(buf, sizeof buf, ",%d,", p.frame);
    out += buf;
    out += vehicle_names[p.vehicle];
    if (p.floor_m) {
      std::snprintf(buf, sizeof buf, ",%.6f,%.6f", p.floor_m->x, p.floor_m->y);
      out += buf;
    } else {
      out += ",,";
    }
    if (p.heading_rad) {
      std::snprintf(buf, sizeof buf, ",%.3f", *p.heading_rad * 180.0 / M_PI);
      out += buf;
    } else {
      out += ",";
    }
    if (p.found()) {
      std::snprintf(buf, sizeof buf, ",%.3f,%.3f", p.u_px, p.v_px);
      out += buf;
    } else {
      out += ",,";
    }
    out += ",";
    out += TrackQualityName(p.quality);
    out += "\n";
  }
  return out;
}

}  // namespace crashlab::video
