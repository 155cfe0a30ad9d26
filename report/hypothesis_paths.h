// The floor plan of the question "which program is the robot running?": the
// lamps, the robot's start, the track observed (where there is one) and each
// hypothesis' predicted path, in its own colour and dash pattern, with a
// marker at its end labelled with its name. A path that barely leaves the
// start still shows: its end marker sits on the start, and its legend entry
// says how far it moves ("fear (moves 0.02 m)"). Drawn by crashlab
// experiment (experiment.svg) and on the page of an identify folder, so that
// both read alike.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "report/svg.h"

namespace crashlab::report {

struct HypothesisPath {
  std::string label;          // "love", "none:0", a student's name
  std::vector<Point> points;  // floor metres (x east, y north), in time order
  std::string tooltip;        // where the path comes from (empty: none)
};

struct HypothesisFigure {
  std::string title;
  std::vector<Point> lamps;      // floor metres
  std::optional<Point> start;    // the robot's start
  std::vector<Point> observed;   // the track observed, in time order; empty: none
  std::string observed_tooltip;  // where the track comes from
  std::vector<HypothesisPath> paths;
  // A file of its own (experiment.svg) rather than a figure on a page.
  bool standalone = false;
};

// The distance along `points` [m].
double PathLength(const std::vector<Point>& points);

// A length a person reads, to two significant figures: in mm below 0.1 m
// ("0.04 mm", "3.2 mm", "55 mm"), else in m ("0.41 m", "1.3 m", "12 m").
std::string FormatLength(double metres);

// The figure as an <svg> element (SvgPlot: x [m] and y [m] axes at equal
// scale). The same figure gives the same bytes.
std::string HypothesisPathsSvg(const HypothesisFigure& figure);

}  // namespace crashlab::report
