#pragma once
// The pieces a map picture is drawn from, each in its own file.
#include <cairo.h>

#include "output/map_layout.hpp"
#include "output/plot.hpp"

namespace dfcov::sim::plot_detail {

// Colour of a cell value; NaN ("no data") is drawn neutral grey, outside the colour map.
Rgb heatmap_colour(double value, const AxisRange& colour_range);

// heatmap.cpp: the grid, cell by cell, stretched over layout.area.
void draw_heatmap(cairo_t* cr, const MapPicture& picture, const MapLayout& layout);

// colour_bar.cpp: the colour bar with its ticks and label.
void draw_colour_bar(cairo_t* cr, const std::string& label, const MapLayout& layout);

// map_areas.cpp: obstacles over the field.
void draw_areas(cairo_t* cr, const MapPicture& picture, const MapLayout& layout);

// map_overlays.cpp: paths, then markers with their heading ticks and labels.
void draw_paths(cairo_t* cr, const MapPicture& picture, const MapLayout& layout);
void draw_markers(cairo_t* cr, const MapPicture& picture, const MapLayout& layout);

}  // namespace dfcov::sim::plot_detail
