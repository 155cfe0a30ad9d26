// What the real-footage benches share (bench/real_footage, on Tracker's
// clips; bench/stress_footage, on clips derived from them): hand marks in a
// clip's pixels, their own scatter, one track scored against them, the
// vehicles file written for a run, and the run's scratch folder.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.h"
#include "video/tracker.h"
#include "video/trk.h"

namespace crashlab::bench {

// Print every compared mark beside crashlab's row (--verbose).
inline bool g_print_marks = false;

struct Mark {
  int frame;
  double u, v;  // OpenCV pixels of the tracked video
};

// printf of one number.
std::string Format(const char* format, double value);

// This run's own scratch folder (two runs side by side, a suite's and a
// person's, must not share one).
const std::filesystem::path& Scratch();

// RMS 2-D residual of a polynomial fit of degree `degree` in the frame.
std::optional<double> FitScatter(const std::vector<Mark>& marks, int degree);

// The marks' own scatter: fitted per phase (up to and after `impact`, a
// frame) by a polynomial of `degree` in the frame, the phases' RMS
// (`before_only`: the phase before the impact alone); 0 without enough marks.
double MarksScatter(const std::vector<Mark>& marks, int impact, int degree, bool before_only);

// The frame where two tracks' marks come closest (an impact's).
int ClosestFrame(const std::vector<Mark>& a, const std::vector<Mark>& b);

// A Tracker track's marks in OpenCV pixels of a `w` x `h` video of its clip.
std::vector<Mark> MarksOf(const video::TrkTrack& track, const video::TrkProject& project, int w,
                          int h);

using Rows = std::map<std::pair<int, int>, const video::Detection*>;

struct Score {
  int vehicle = -1;  // the vehicle nearest the track's marks
  double rmse_px = 0.0;
  int compared = 0, merged = 0, swaps = 0, missing = 0;
  int cut = 0;   // marks of the object cut by the picture's edge (not compared)
  int lost = 0;  // marks of a whole object with no row found
  // With a free offset (an object that is not round): the mean of ours -
  // mark over the compared marks, taken out of rmse_px.
  double offset_px = 0.0;
};

// Whether a mark's object, `diameter` px across, is cut by the edge of a
// `w` x `h` picture, or within `margin_px` of it.
bool Cut(const Mark& m, double diameter, int w, int h, double margin_px);

// One hand-marked track against the rows of `vehicles` vehicles: RMSE over
// the marked frames, swaps (another vehicle nearer the mark), marks not
// tracked (a "merged" or "border" row farther than 3 px counts as not
// tracked). The track is crashlab's vehicle nearest its marks (median over
// the marked frames where that vehicle is found: names need not match).
Score ScoreTrack(const std::vector<Mark>& marks, const Rows& rows, int vehicles,
                 const std::vector<double>& diameters = {}, int w = 0, int h = 0,
                 double cut_margin_px = 0.0, bool free_offset = false);

// `file`'s vehicles written to `path` as a vehicles-only file, the k-th named
// names[k] with marker colour colours[k] ("": none), every stated size times
// `size_factor`.
void WriteVehicles(const core::VehiclesFile& file, const std::vector<std::string>& names,
                   const std::vector<std::string>& colours, double size_factor,
                   const std::filesystem::path& path);

}  // namespace crashlab::bench
