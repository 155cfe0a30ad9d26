// Colour mode: each vehicle is its marker's own pixels (video/tracker.h):
// the pixels of its hue, grouped into regions near its core hue, the region
// with most core pixels within the gate, holes filled, grown into an
// uncoloured rim.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "video/morphology.h"
#include "video/tracker_internal.h"

namespace crashlab::video {
namespace {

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

// The vehicle whose hue (per vehicle, `centres_deg`) lies nearest to `hue_deg`
// within `limit`, among those of a named colour; vehicles.size() for none,
// or where a coloured floor's hue is as near.
std::size_t HueOwner(double hue_deg, const std::vector<VehicleToTrack>& vehicles,
                     const std::vector<double>& centres_deg, double limit,
                     std::optional<double> floor_hue_deg) {
  double best = limit;
  std::size_t owner = vehicles.size();
  for (std::size_t j = 0; j < vehicles.size(); ++j) {
    if (!vehicles[j].color->hue_center_deg) continue;
    const double d = HueDistance(hue_deg, centres_deg[j]);
    if (d <= best) {
      best = d;
      owner = j;
    }
  }
  if (floor_hue_deg && HueDistance(hue_deg, *floor_hue_deg) <= best) owner = vehicles.size();
  return owner;
}

// Vehicle k's marker pixels in an HSV image, in one pass: `band`, hue within
// max_hue_distance_deg of its named hue, and `core`, within half of it of
// its core's hue (per vehicle, `core_hues_deg`: the marker's own, measured,
// or its named hue) and in the band; both saturated and bright enough. Each
// hue goes to the nearest hue among the vehicles' (a coloured floor competes
// like one more and wins a tie). An explicit hsv() range: band and core are
// the range.
void MarkerMasks(const cv::Mat& hsv, const std::vector<VehicleToTrack>& vehicles, std::size_t k,
                 const std::vector<double>& core_hues_deg, double max_hue_distance_deg,
                 const FloorLook& floor, cv::Mat& band, cv::Mat& core) {
  const std::optional<double> floor_hue_deg = floor.hue_deg;
  const ColorRange& c = *vehicles[k].color;
  if (!c.hue_center_deg) {
    band = ColorMask(hsv, c);
    core = band;
    return;
  }
  std::vector<double> named_deg(vehicles.size(), 0.0);
  for (std::size_t j = 0; j < vehicles.size(); ++j) {
    named_deg[j] = vehicles[j].color->hue_center_deg.value_or(0.0);
  }
  // Per OpenCV hue (0-179): 1 in the band, 2 also in the core.
  std::array<uchar, 256> lut{};
  for (int h = 0; h < 180; ++h) {
    if (HueOwner(2.0 * h, vehicles, named_deg, max_hue_distance_deg, floor_hue_deg) != k) continue;
    const bool in_core =
        HueOwner(2.0 * h, vehicles, core_hues_deg, max_hue_distance_deg / 2, floor_hue_deg) == k;
    lut[static_cast<std::size_t>(h)] = in_core ? 2 : 1;
  }
  int s0 = cv::saturate_cast<uchar>(c.saturation_min * 255.0);
  // A coloured floor of a hue near the marker's (an orange cap on beige
  // linoleum): the floor's own pixels are told apart by their saturation,
  // the marker's must be clearly more saturated than nine in ten of the
  // floor's.
  if (floor_hue_deg && HueDistance(*c.hue_center_deg, *floor_hue_deg) < max_hue_distance_deg) {
    s0 = std::max(s0, std::min(230, floor.saturation_p90 + kFloorSaturationMargin));
  }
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
  // A region refused as far larger than the vehicle (see DetectColor) that
  // held more core pixels than the one chosen, so would have been taken: its
  // area [px^2]; 0 none.
  double oversized_px2 = 0.0;
  // A named colour: the median hue of the region's band pixels [deg].
  std::optional<double> hue_deg;
};

// The median hue [deg] of the pixels of `mask` in `hsv` (OpenCV's), taken
// about `about_deg` so that hues either side of 0 deg are near each other.
double MedianHue(const cv::Mat& hsv, const cv::Mat& mask, double about_deg) {
  std::vector<double> offsets;
  for (int y = 0; y < mask.rows; ++y) {
    const uchar* m = mask.ptr<uchar>(y);
    const uchar* p = hsv.ptr<uchar>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if (m[x] != 0) offsets.push_back(std::remainder(2.0 * p[3 * x] - about_deg, 360.0));
    }
  }
  const auto mid = offsets.begin() + static_cast<std::ptrdiff_t>(offsets.size() / 2);
  std::nth_element(offsets.begin(), mid, offsets.end());
  return about_deg + *mid;
}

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
                      std::size_t k, const std::vector<double>& core_hues_deg,
                      const TrackerOptions& options, const FloorLook& floor,
                      const DiscMorphology& disc, bool recent, cv::Point2d predicted,
                      double max_area_px2, MarkerRegion& out) {
  const int g = static_cast<int>(std::ceil(options.marker_grow_px));
  cv::Mat hsv, band_win, core_win;
  cv::cvtColor(bgr(win), hsv, cv::COLOR_BGR2HSV);
  // The core of the hue band (half the distance) decides which region is
  // the vehicle's: bright structures of a neighbouring hue (a yellowish
  // scale bar beside a red marker, a beige floor) must not win on pixel
  // count. The region then takes in the whole band, but only near core
  // pixels, so a floor of a neighbouring hue never joins it.
  MarkerMasks(hsv, vehicles, k, core_hues_deg, options.max_hue_distance_deg, floor, band_win,
              core_win);
  // The chosen region: most core pixels (at least min_marker_area_px2),
  // within the gate of a recent prediction.
  double best = options.min_marker_area_px2 - 0.5;
  double refused_core = 0.0;  // of the best region refused for its size
  cv::Mat region;             // the chosen region's pixels, over region_box
  cv::Rect region_box;        // in the window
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
    std::vector<int> lx0(nl, INT32_MAX), ly0(nl, INT32_MAX), lx1(nl, -1), ly1(nl, -1),
        pixels(nl, 0);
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
        ++pixels[li];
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
      const double area = pixels[static_cast<std::size_t>(l)];
      if (area > max_area_px2) {
        if (c > refused_core) {
          refused_core = c;
          out.oversized_px2 = area;
        }
        continue;
      }
      best = c;
      chosen = l;
    }
    if (chosen == 0) continue;
    const std::size_t ci = static_cast<std::size_t>(chosen);
    const cv::Rect box(cv::Point(lx0[ci], ly0[ci]), cv::Point(lx1[ci] + 1, ly1[ci] + 1));
    region = labels(box) == chosen;
    region_box = box + sub.tl();
  }
  if (refused_core <= best) out.oversized_px2 = 0.0;
  if (region.empty()) return false;
  if (const auto named = vehicles[k].color->hue_center_deg) {
    out.hue_deg = MedianHue(hsv(region_box), region & band_win(region_box), *named);
  }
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

}  // namespace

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
  for (int v = 0, seen = 0; v < 256; ++v) {
    seen += hist[3][v];
    if (10 * seen >= 9 * samples) {
      look.saturation_p90 = v;
      break;
    }
  }
  if (median[3] >= kSatMin * 255 && median[4] >= kValMin * 255) {
    const auto mode = std::max_element(hue_hist.begin(), hue_hist.end()) - hue_hist.begin();
    look.hue_deg = 2.0 * static_cast<double>(mode);
  }
  return look;
}

void DetectColor(const cv::Mat& bgr, const std::vector<VehicleToTrack>& vehicles,
                 const TrackerOptions& options, const std::vector<Predictor>& predictors, double t,
                 int frame_index, const FloorLook& floor, std::vector<Detection>& rows,
                 std::vector<double>& oversized_px2, std::vector<std::optional<double>>& hues_deg,
                 TrackSummary& summary) {
  const std::size_t n = vehicles.size();
  oversized_px2.assign(n, 0.0);
  hues_deg.assign(n, std::nullopt);
  // Each named colour's core about its marker's own hue where it has been
  // found (lighting and compression move a marker's hue along the picture),
  // kept within its named band: the core no farther from the named hue than
  // half the band, the band itself the named one.
  std::vector<double> core_hues_deg(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const std::optional<double> named = vehicles[k].color->hue_center_deg;
    if (!named) continue;
    const double half = options.max_hue_distance_deg / 2;
    const double drift =
        predictors[k].hue_deg ? std::remainder(*predictors[k].hue_deg - *named, 360.0) : 0.0;
    core_hues_deg[k] = *named + std::clamp(drift, -half, half);
  }
  const int g = static_cast<int>(std::ceil(options.marker_grow_px));
  const DiscMorphology disc(g);
  std::vector<cv::Mat> regions(n);  // filled marker regions, in region_boxes
  std::vector<cv::Rect> region_boxes(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bool recent = Recent(predictors[k], frame_index);
    const cv::Point2d predicted = predictors[k].At(t);
    // Far larger than the vehicle's own marker, a region of its hue is
    // something else that joined or covered it (a hand: skin's hue is near
    // red's), not the vehicle; a marker cut by the edge is only smaller.
    const double whole = predictors[k].whole_area_px2;
    const double max_area_px2 =
        whole > 0 ? options.max_area_ratio * whole : std::numeric_limits<double>::infinity();
    MarkerRegion found;
    bool any = false;
    for (const cv::Rect& win : SearchWindows(predictors[k], t, frame_index,
                                             options.search_radius_px, 3 * g, bgr.size())) {
      MarkerRegion m;
      const bool ok = FindMarkerRegion(bgr, win, vehicles, k, core_hues_deg, options, floor, disc,
                                       recent, predicted, max_area_px2, m);
      oversized_px2[k] = m.oversized_px2;
      // A smaller window's region, cut by its edge, is part of one this
      // window refused (too far from the prediction, or too large): none.
      any = ok;
      if (!ok) continue;
      found = std::move(m);
      if (found.whole) break;
    }
    if (!any) continue;
    Detection& r = rows[k];
    r.u_px = found.centre_px.x;
    r.v_px = found.centre_px.y;
    r.area_px2 = found.area_px2;
    hues_deg[k] = found.hue_deg;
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

}  // namespace crashlab::video
