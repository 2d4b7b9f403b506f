#pragma once
// PNG pictures of a run, drawn with cairo. Host-side only.
#include <string>
#include <vector>

#include "dfcov/common/geometry.hpp"

namespace dfcov::sim {

struct PlotSeries {
  std::string label;        // shown in the legend; empty: not in the legend
  std::vector<double> x;
  std::vector<double> y;    // same length as x
};

struct HorizontalLine {
  double y = 0.0;
  std::string label;        // e.g. "r = 0.5 m"
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<PlotSeries> series;
  std::vector<HorizontalLine> reference_lines;  // drawn dashed
  bool log_y = false;
  bool y_from_zero = false;  // force the y axis to start at 0 (ignored with log_y)
};

struct MapMarker {
  Pose pose{};              // drawn as a dot with a short heading tick
  std::string label;
};

struct MapPath {
  std::string label;
  std::vector<Vec2> points;
};

// An obstacle's outline (a closed polygon in world coordinates), drawn over the field: solid
// grey for a static one, a lighter, dashed one for a moving obstacle at the picture's time.
struct MapArea {
  std::vector<Vec2> outline;
  bool moving = false;
};

// A scalar field over a grid with optional overlays (agents, trajectories).
struct MapPicture {
  std::string title;
  std::string colour_label;          // label of the colour bar
  int cols = 0;
  int rows = 0;
  std::vector<double> values;        // cols × rows, row-major, row 0 at the bottom (min y)
  Box extent{};                      // world rectangle the grid covers
  double colour_min = 0.0;           // values at or below map to the first colour
  double colour_max = 1.0;           // values at or above map to the last colour
  std::vector<MapMarker> markers;
  std::vector<MapPath> paths;
  std::vector<MapArea> areas;  // drawn over the field, under paths and markers
};

// Each returns an empty string on success, otherwise a message that names the file.
std::string write_line_plot_png(const std::string& path, const LinePlot& plot);
std::string write_map_png(const std::string& path, const MapPicture& picture);

}  // namespace dfcov::sim
