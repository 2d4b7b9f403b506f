// The PNG plots of the host simulator. The helpers (nice ticks, colour tables) are checked
// against known values; the pictures are written into a fresh temporary directory, read back
// with cairo and checked pixel by pixel where the layout says the data must be.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "output/colour.hpp"
#include "output/line_plot_layout.hpp"
#include "output/map_layout.hpp"
#include "output/plot.hpp"
#include "output/plot_canvas.hpp"
#include "output/plot_ticks.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

using dfcov::Box;
using dfcov::kPi;
using dfcov::Pose;
using dfcov::Vec2;
using dfcov::sim::HorizontalLine;
using dfcov::sim::LinePlot;
using dfcov::sim::MapMarker;
using dfcov::sim::MapPath;
using dfcov::sim::MapPicture;
using dfcov::sim::PlotSeries;
using dfcov::sim::write_line_plot_png;
using dfcov::sim::write_map_png;
namespace pd = dfcov::sim::plot_detail;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Temporary directory and reading pictures back

std::string g_dir;

int make_temp_dir(void** /*state*/) {
  std::string pattern = (std::filesystem::temp_directory_path() / "dfcov_plot_XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) return -1;
  g_dir = pattern;
  return 0;
}

int remove_temp_dir(void** /*state*/) {
  std::error_code ignored;
  std::filesystem::remove_all(g_dir, ignored);
  // Frees cairo's font caches so that a LeakSanitizer build reports only real leaks.
  cairo_debug_reset_static_data();
  return 0;
}

std::string out_path(const std::string& name) { return g_dir + "/" + name; }

struct Pixel {
  int r = 0;
  int g = 0;
  int b = 0;
};

Pixel to_pixel(const pd::Rgb& c) {
  return Pixel{static_cast<int>(std::lround(c.r * 255.0)),
               static_cast<int>(std::lround(c.g * 255.0)),
               static_cast<int>(std::lround(c.b * 255.0))};
}

bool near(const Pixel& a, const Pixel& b, int tolerance) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
         std::abs(a.b - b.b) <= tolerance;
}

bool is_white(const Pixel& p) { return p.r == 255 && p.g == 255 && p.b == 255; }

struct Image {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint32_t> xrgb;  // cairo's native 0xAARRGGBB words, row-major

  Pixel at(int x, int y) const {
    const std::uint32_t v = xrgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px) +
                                 static_cast<std::size_t>(x)];
    return Pixel{static_cast<int>((v >> 16U) & 0xFFU), static_cast<int>((v >> 8U) & 0xFFU),
                 static_cast<int>(v & 0xFFU)};
  }
};

// The pictures are opaque, so premultiplied ARGB32 and RGB24 read the same.
bool load_png(const std::string& path, Image* image) {
  cairo_surface_t* surface = cairo_image_surface_create_from_png(path.c_str());
  const bool ok = cairo_surface_status(surface) == CAIRO_STATUS_SUCCESS;
  if (ok) {
    image->width_px = cairo_image_surface_get_width(surface);
    image->height_px = cairo_image_surface_get_height(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    image->xrgb.resize(static_cast<std::size_t>(image->width_px) *
                       static_cast<std::size_t>(image->height_px));
    for (int y = 0; y < image->height_px; ++y) {
      std::memcpy(
          &image->xrgb[static_cast<std::size_t>(y) * static_cast<std::size_t>(image->width_px)],
          data + static_cast<std::ptrdiff_t>(y) * stride,
          static_cast<std::size_t>(image->width_px) * sizeof(std::uint32_t));
    }
  } else {
    print_error("cannot read back %s: %s\n", path.c_str(),
                cairo_status_to_string(cairo_surface_status(surface)));
  }
  cairo_surface_destroy(surface);
  return ok;
}

std::size_t distinct_colours(const Image& image) {
  std::set<std::uint32_t> colours;
  for (const std::uint32_t v : image.xrgb) colours.insert(v & 0xFFFFFFU);
  return colours.size();
}

// Pixels satisfying `pred` whose centre lies strictly inside `rect`.
template <typename Pred>
int count_pixels(const Image& image, const pd::PixelRect& rect, Pred pred) {
  int count = 0;
  const int x0 = std::max(0, static_cast<int>(std::ceil(rect.left_px)));
  const int x1 = std::min(image.width_px, static_cast<int>(std::floor(rect.right_px())));
  const int y0 = std::max(0, static_cast<int>(std::ceil(rect.top_px)));
  const int y1 = std::min(image.height_px, static_cast<int>(std::floor(rect.bottom_px())));
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) count += pred(image.at(x, y)) ? 1 : 0;
  }
  return count;
}

int count_near(const Image& image, const Pixel& colour, int tolerance, const pd::PixelRect& rect) {
  return count_pixels(image, rect, [&](const Pixel& p) { return near(p, colour, tolerance); });
}

int count_not_white(const Image& image, const pd::PixelRect& rect) {
  return count_pixels(image, rect, [](const Pixel& p) { return !is_white(p); });
}

pd::PixelRect whole(const Image& image) {
  return pd::PixelRect{0.0, 0.0, static_cast<double>(image.width_px),
                       static_cast<double>(image.height_px)};
}

// Strictly inside the frame, which is drawn on the area's border pixels.
pd::PixelRect inside_frame(const pd::PixelRect& area) {
  return pd::PixelRect{area.left_px + 1.0, area.top_px + 1.0, area.width_px - 2.0,
                       area.height_px - 2.0};
}

bool file_exists(const std::string& path) { return std::filesystem::exists(path); }

bool mentions(const std::string& message, const std::string& path) {
  return message.find(path) != std::string::npos;
}

pd::LinePlotLayout layout_of(const LinePlot& plot) {
  const pd::MeasuringContext measure;
  return pd::line_plot_layout(measure.cr(), plot);
}

pd::MapLayout layout_of(const MapPicture& picture) {
  const pd::MeasuringContext measure;
  return pd::map_layout(measure.cr(), picture);
}

PlotSeries sine_series(const std::string& label, double phase, int points) {
  PlotSeries s;
  s.label = label;
  for (int i = 0; i < points; ++i) {
    const double t = 0.1 * i;
    s.x.push_back(t);
    s.y.push_back(std::sin(t + phase));
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Ticks and colours

void test_nice_step_is_1_2_or_5_times_a_power_of_ten(void** /*state*/) {
  assert_close(pd::nice_step(1.0), 1.0, 1e-12, 0.0);
  assert_close(pd::nice_step(1.1), 2.0, 1e-12, 0.0);
  assert_close(pd::nice_step(2.5), 5.0, 1e-12, 0.0);
  assert_close(pd::nice_step(7.0), 10.0, 1e-12, 0.0);
  assert_close(pd::nice_step(0.3), 0.5, 1e-12, 0.0);
  assert_close(pd::nice_step(0.013), 0.02, 1e-15, 0.0);
  assert_close(pd::nice_step(1.5e5), 2e5, 1e-6, 0.0);
  // Garbage in must not produce a zero or NaN step (an endless tick loop).
  assert_close(pd::nice_step(0.0), 1.0, 0.0, 0.0);
  assert_close(pd::nice_step(kNaN), 1.0, 0.0, 0.0);
}

void test_linear_ticks_cover_the_range_with_readable_labels(void** /*state*/) {
  const std::vector<pd::Tick> ticks = pd::linear_ticks(pd::AxisRange{0.0, 1.0}, 5);
  const char* expected[] = {"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"};
  assert_int_equal(ticks.size(), 6);
  for (std::size_t i = 0; i < ticks.size(); ++i) {
    assert_close(ticks[i].value, 0.2 * static_cast<double>(i), 1e-12, 0.0);
    assert_string_equal(ticks[i].label.c_str(), expected[i]);
  }
  // A tick computed as (−3 + 3)·0.1 must read "0.0", not "-0.0".
  const std::vector<pd::Tick> around_zero = pd::linear_ticks(pd::AxisRange{-0.3, 0.35}, 6);
  bool saw_zero = false;
  for (const pd::Tick& t : around_zero) {
    assert_true(t.value >= -0.3 - 1e-12 && t.value <= 0.35 + 1e-12);
    if (std::fabs(t.value) < 1e-12) {
      saw_zero = true;
      assert_string_equal(t.label.c_str(), "0.0");
    }
  }
  assert_true(saw_zero);
  assert_string_equal(pd::format_linear_tick(250.0, 50.0).c_str(), "250");
}

void test_log_ticks_sit_on_decades(void** /*state*/) {
  const std::vector<pd::Tick> ticks = pd::log_ticks(pd::AxisRange{1e-3, 10.0});
  std::vector<std::string> major_labels;
  int minor_count = 0;
  for (const pd::Tick& t : ticks) {
    if (t.major) {
      const double exponent = std::log10(t.value);
      assert_close(exponent, std::round(exponent), 1e-9, 0.0);
      major_labels.push_back(t.label);
    } else {
      ++minor_count;
      assert_true(t.label.empty());
    }
  }
  const std::vector<std::string> expected = {"0.001", "0.01", "0.1", "1", "10"};
  assert_true(major_labels == expected);
  assert_int_equal(minor_count, 4 * 8);  // 2…9 in each of the four decades
  assert_string_equal(pd::format_decade(-6).c_str(), "1e-6");

  const pd::AxisRange r = pd::decade_range(pd::AxisRange{0.003, 42.0});
  assert_close(r.lo, 1e-3, 1e-15, 0.0);
  assert_close(r.hi, 100.0, 1e-12, 0.0);
}

void test_viridis_matches_its_table_and_clamps(void** /*state*/) {
  assert_true(near(to_pixel(pd::viridis(0.0)), Pixel{68, 1, 84}, 0));
  assert_true(near(to_pixel(pd::viridis(0.5)), Pixel{33, 145, 140}, 0));
  assert_true(near(to_pixel(pd::viridis(1.0)), Pixel{253, 231, 37}, 0));
  assert_true(near(to_pixel(pd::viridis(-3.0)), Pixel{68, 1, 84}, 0));
  assert_true(near(to_pixel(pd::viridis(7.0)), Pixel{253, 231, 37}, 0));
  assert_true(near(to_pixel(pd::viridis(kNaN)), Pixel{68, 1, 84}, 0));
  // Between table entries the map interpolates: halfway between 0.5 and 0.6.
  assert_true(near(to_pixel(pd::viridis(0.55)), Pixel{34, 157, 136}, 1));
  // Perceptual order: green rises monotonically from the dark end to the bright end.
  double previous_g = -1.0;
  for (int i = 0; i <= 100; ++i) {
    const double g = pd::viridis(i / 100.0).g;
    assert_true(g > previous_g);
    previous_g = g;
  }
}

void test_palette_has_ten_distinct_colours_and_cycles(void** /*state*/) {
  for (std::size_t i = 0; i < pd::kPaletteSize; ++i) {
    for (std::size_t j = i + 1; j < pd::kPaletteSize; ++j) {
      assert_false(near(to_pixel(pd::palette_colour(i)), to_pixel(pd::palette_colour(j)), 20));
    }
  }
  assert_true(
      near(to_pixel(pd::palette_colour(pd::kPaletteSize + 3)), to_pixel(pd::palette_colour(3)), 0));
}

// ---------------------------------------------------------------------------------------------
// Line plots

void test_line_plot_is_a_full_size_non_blank_picture(void** /*state*/) {
  LinePlot plot;
  plot.title = "Coverage cost";
  plot.x_label = "time [s]";
  plot.y_label = "cost";
  plot.series.push_back(sine_series("a", 0.0, 200));
  plot.series.push_back(sine_series("b", 1.0, 200));
  const std::string path = out_path("line_basic.png");
  assert_string_equal(write_line_plot_png(path, plot).c_str(), "");

  Image image;
  assert_true(load_png(path, &image));
  assert_int_equal(image.width_px, pd::kLinePlotWidth_px);
  assert_int_equal(image.height_px, pd::kLinePlotHeight_px);
  assert_true(is_white(image.at(0, 0)));
  assert_true(is_white(image.at(image.width_px - 1, image.height_px - 1)));
  // Anti-aliased curves and text produce many intermediate shades.
  assert_true(distinct_colours(image) > 100);
}

void test_line_plot_draws_each_series_in_its_palette_colour(void** /*state*/) {
  LinePlot plot;
  plot.series.push_back(sine_series("first", 0.0, 300));
  plot.series.push_back(sine_series("second", 2.0, 300));
  plot.series.push_back(sine_series("third", 4.0, 300));
  const std::string path = out_path("line_colours.png");
  assert_string_equal(write_line_plot_png(path, plot).c_str(), "");
  Image image;
  assert_true(load_png(path, &image));
  const pd::PixelRect area = inside_frame(layout_of(plot).area);
  for (std::size_t i = 0; i < 3; ++i) {
    assert_true(count_near(image, to_pixel(pd::palette_colour(i)), 2, area) > 300);
  }
  // Control: a palette colour that no series uses is absent, so the counts above do not
  // come from some unrelated part of the picture.
  assert_true(count_near(image, to_pixel(pd::palette_colour(5)), 2, whole(image)) < 5);
}

void test_line_plot_legend_only_for_few_series(void** /*state*/) {
  LinePlot few;
  for (int k = 0; k < 3; ++k) few.series.push_back(sine_series("s" + std::to_string(k), k, 100));
  LinePlot many;
  for (int k = 0; k < 28; ++k) {
    many.series.push_back(sine_series("pair " + std::to_string(k), 0.2 * k, 100));
  }
  const pd::LinePlotLayout few_layout = layout_of(few);
  const pd::LinePlotLayout many_layout = layout_of(many);
  assert_true(few_layout.legend.has_value());
  assert_false(few_layout.thin_lines);
  assert_false(many_layout.legend.has_value());
  assert_true(many_layout.thin_lines);

  const std::string few_path = out_path("legend_few.png");
  const std::string many_path = out_path("legend_many.png");
  assert_string_equal(write_line_plot_png(few_path, few).c_str(), "");
  assert_string_equal(write_line_plot_png(many_path, many).c_str(), "");
  Image few_image;
  Image many_image;
  assert_true(load_png(few_path, &few_image));
  assert_true(load_png(many_path, &many_image));

  // Right of the data area: the legend's colour samples, or nothing at all.
  const auto right_of = [](const pd::PixelRect& area, const Image& image) {
    return pd::PixelRect{area.right_px() + 3.0, area.top_px, image.width_px - area.right_px() - 3.0,
                         area.height_px};
  };
  const pd::PixelRect few_side = right_of(few_layout.area, few_image);
  for (std::size_t i = 0; i < 3; ++i) {
    assert_true(count_near(few_image, to_pixel(pd::palette_colour(i)), 2, few_side) > 20);
  }
  const pd::PixelRect many_side = right_of(many_layout.area, many_image);
  assert_true(many_side.width_px > 20.0);
  assert_int_equal(count_not_white(many_image, many_side), 0);
}

void test_line_plot_breaks_lines_at_non_finite_points(void** /*state*/) {
  LinePlot plot;
  PlotSeries s;
  s.label = "diagonal";
  for (int i = 0; i <= 10; ++i) {
    s.x.push_back(i);
    s.y.push_back(i);
  }
  s.y[5] = kNaN;
  s.y[8] = kInf;
  s.x[9] = -kInf;
  plot.series.push_back(s);
  const std::string path = out_path("line_nan.png");
  assert_string_equal(write_line_plot_png(path, plot).c_str(), "");

  const pd::LinePlotLayout layout = layout_of(plot);
  // ±inf must not stretch the axes.
  assert_true(layout.y.range.lo > -1.0 && layout.y.range.hi < 11.0);
  assert_true(layout.x.range.lo > -1.0 && layout.x.range.hi < 11.0);

  Image image;
  assert_true(load_png(path, &image));
  const Pixel colour = to_pixel(pd::palette_colour(0));
  const auto around = [&](double x, double y) {
    const double px = layout.x.to_px(x);
    const double py = layout.y.to_px(y);
    return pd::PixelRect{px - 3.0, py - 3.0, 6.0, 6.0};
  };
  assert_true(count_near(image, colour, 2, around(2.5, 2.5)) > 0);      // 2 → 3 drawn
  assert_int_equal(count_near(image, colour, 2, around(5.0, 5.0)), 0);  // 4 ✗ 6: broken
  assert_int_equal(count_near(image, colour, 2, around(8.5, 8.5)), 0);  // 7 ✗ 10: broken
  assert_true(count_near(image, colour, 2, around(6.5, 6.5)) > 0);      // 6 → 7 drawn
}

void test_line_plot_log_axis_skips_non_positive_values(void** /*state*/) {
  LinePlot plot;
  plot.log_y = true;
  PlotSeries s;
  s.label = "error";
  for (int i = 0; i < 50; ++i) {
    s.x.push_back(i);
    s.y.push_back(std::pow(10.0, -0.1 * i));  // 1 … 1.3e-5
  }
  s.y[10] = 0.0;
  s.y[20] = -1.0;
  plot.series.push_back(s);
  plot.reference_lines.push_back(HorizontalLine{1e-3, "tolerance"});
  plot.reference_lines.push_back(HorizontalLine{-5.0, "cannot be shown"});
  const std::string path = out_path("line_log.png");
  assert_string_equal(write_line_plot_png(path, plot).c_str(), "");
  const pd::LinePlotLayout layout = layout_of(plot);
  assert_close(layout.y.range.lo, 1e-5, 1e-18, 0.0);
  assert_close(layout.y.range.hi, 1.0, 1e-12, 0.0);
  int majors = 0;
  for (const pd::Tick& t : layout.y_ticks) {
    if (!t.major) continue;
    ++majors;
    assert_close(std::log10(t.value), std::round(std::log10(t.value)), 1e-9, 0.0);
  }
  assert_int_equal(majors, 6);
  Image image;
  assert_true(load_png(path, &image));
  assert_true(count_near(image, to_pixel(pd::palette_colour(0)), 2, inside_frame(layout.area)) >
              300);
}

void test_line_plot_reference_line_is_dashed(void** /*state*/) {
  LinePlot plot;
  PlotSeries s;
  s.x = {0.0, 10.0};
  s.y = {0.0, 0.1};  // far below the reference line
  plot.series.push_back(s);
  plot.reference_lines.push_back(HorizontalLine{1.0, ""});  // unlabelled: only the dashes
  plot.y_from_zero = true;
  const std::string path = out_path("line_reference.png");
  assert_string_equal(write_line_plot_png(path, plot).c_str(), "");
  const pd::LinePlotLayout layout = layout_of(plot);
  assert_close(layout.y.range.lo, 0.0, 0.0, 0.0);
  Image image;
  assert_true(load_png(path, &image));
  const int row = static_cast<int>(layout.y.to_px(1.0));
  int dark_columns = 0;
  int clear_columns = 0;
  for (int x = static_cast<int>(layout.area.left_px) + 2;
       x < static_cast<int>(layout.area.right_px()) - 2; ++x) {
    int darkest = 255;
    for (int y = row - 1; y <= row + 1; ++y) darkest = std::min(darkest, image.at(x, y).g);
    if (darkest < 170) ++dark_columns;
    if (darkest > 200) ++clear_columns;
  }
  const int columns = static_cast<int>(layout.area.width_px) - 4;
  assert_true(dark_columns > columns / 4);   // the line is there …
  assert_true(clear_columns > columns / 5);  // … with gaps in it
}

void test_line_plot_y_from_zero_starts_the_axis_at_zero(void** /*state*/) {
  LinePlot plot;
  plot.series.push_back(PlotSeries{"far from zero", {0.0, 1.0, 2.0}, {20.0, 25.0, 30.0}});
  const pd::LinePlotLayout free_axis = layout_of(plot);
  assert_true(free_axis.y.range.lo > 15.0);
  plot.y_from_zero = true;
  const pd::LinePlotLayout from_zero = layout_of(plot);
  assert_close(from_zero.y.range.lo, 0.0, 0.0, 0.0);
  assert_true(from_zero.y.range.hi >= 30.0);
  assert_close(from_zero.y_ticks.front().value, 0.0, 0.0, 0.0);
  assert_string_equal(from_zero.y_ticks.front().label.c_str(), "0");
  // Ignored on a log axis, which cannot reach zero.
  plot.log_y = true;
  assert_true(layout_of(plot).y.range.lo > 0.0);
}

void test_line_plot_survives_degenerate_input(void** /*state*/) {
  std::vector<LinePlot> plots(5);
  plots[0].title = "no series at all";
  plots[1].series.push_back(PlotSeries{"empty", {}, {}});
  plots[2].series.push_back(PlotSeries{"flat", {0.0, 1.0, 2.0}, {3.0, 3.0, 3.0}});
  plots[3].series.push_back(PlotSeries{"one point", {4.0}, {-2.0}});
  plots[4].series.push_back(PlotSeries{"all nan", {kNaN, 1.0}, {1.0, kNaN}});
  plots[4].log_y = true;
  for (std::size_t i = 0; i < plots.size(); ++i) {
    const std::string path = out_path("degenerate_" + std::to_string(i) + ".png");
    assert_string_equal(write_line_plot_png(path, plots[i]).c_str(), "");
    Image image;
    assert_true(load_png(path, &image));
    assert_int_equal(image.width_px, pd::kLinePlotWidth_px);
    assert_int_equal(image.height_px, pd::kLinePlotHeight_px);
  }
  // The flat series still gets an axis with a scale, and its line across the plot.
  const pd::LinePlotLayout flat = layout_of(plots[2]);
  assert_true(flat.y.range.lo < 3.0 && flat.y.range.hi > 3.0);
  Image image;
  assert_true(load_png(out_path("degenerate_2.png"), &image));
  assert_true(count_near(image, to_pixel(pd::palette_colour(0)), 2, inside_frame(flat.area)) >
              static_cast<int>(flat.area.width_px) / 2);
  // A lone point is drawn as a dot rather than vanishing.
  assert_true(load_png(out_path("degenerate_3.png"), &image));
  assert_true(count_near(image, to_pixel(pd::palette_colour(0)), 2,
                         inside_frame(layout_of(plots[3]).area)) > 3);
}

void test_line_plot_rejects_mismatched_sizes(void** /*state*/) {
  LinePlot plot;
  plot.series.push_back(sine_series("fine", 0.0, 10));
  plot.series.push_back(PlotSeries{"broken", {0.0, 1.0, 2.0}, {0.0, 1.0}});
  const std::string path = out_path("mismatch.png");
  const std::string error = write_line_plot_png(path, plot);
  assert_false(error.empty());
  assert_true(mentions(error, path));
  assert_true(mentions(error, "broken"));
  assert_false(file_exists(path));
}

// ---------------------------------------------------------------------------------------------
// Maps

MapPicture gradient_map(int cols, int rows, bool along_x) {
  MapPicture m;
  m.title = "gradient";
  m.colour_label = "value";
  m.cols = cols;
  m.rows = rows;
  m.extent = Box{-2.0, 1.0, 8.0, 6.0};  // 10 m × 5 m
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) m.values.push_back(along_x ? c : r);
  }
  m.colour_min = 0.0;
  m.colour_max = along_x ? cols - 1 : rows - 1;
  return m;
}

void test_map_runs_from_low_to_high_colour_left_to_right(void** /*state*/) {
  const MapPicture m = gradient_map(40, 20, true);
  const std::string path = out_path("map_gradient_x.png");
  assert_string_equal(write_map_png(path, m).c_str(), "");
  Image image;
  assert_true(load_png(path, &image));
  const pd::MapLayout layout = layout_of(m);
  assert_int_equal(image.width_px, layout.width_px);
  assert_int_equal(image.height_px, layout.height_px);

  const int row = static_cast<int>(layout.area.top_px + layout.area.height_px / 2.0);
  const int first = static_cast<int>(layout.area.left_px) + 1;
  const int last = static_cast<int>(layout.area.right_px()) - 1;
  assert_true(near(image.at(first, row), to_pixel(pd::viridis(0.0)), 2));
  assert_true(near(image.at(last, row), to_pixel(pd::viridis(1.0)), 2));
  // Every pixel shows the colour of the cell under it.
  const double cell_px = layout.area.width_px / m.cols;
  int checked = 0;
  int previous_g = -1;
  for (int x = first; x < last; ++x) {
    const double cell = (x + 0.5 - layout.area.left_px) / cell_px;
    const double from_edge = std::fabs(cell - std::round(cell)) * cell_px;
    if (from_edge < 1.0) continue;  // pixel straddles two cells
    const int col = static_cast<int>(cell);
    const Pixel p = image.at(x, row);
    assert_true(near(p, to_pixel(pd::viridis(col / (m.cols - 1.0))), 2));
    assert_true(p.g >= previous_g);
    previous_g = p.g;
    ++checked;
  }
  assert_true(checked > static_cast<int>(layout.area.width_px) / 2);
}

void test_map_row_zero_is_at_the_bottom(void** /*state*/) {
  const MapPicture m = gradient_map(20, 10, false);
  const std::string path = out_path("map_gradient_y.png");
  assert_string_equal(write_map_png(path, m).c_str(), "");
  Image image;
  assert_true(load_png(path, &image));
  const pd::MapLayout layout = layout_of(m);
  const int col = static_cast<int>(layout.area.left_px + layout.area.width_px / 2.0);
  const int bottom = static_cast<int>(layout.area.bottom_px()) - 2;
  const int top = static_cast<int>(layout.area.top_px) + 2;
  assert_true(near(image.at(col, bottom), to_pixel(pd::viridis(0.0)), 2));
  assert_true(near(image.at(col, top), to_pixel(pd::viridis(1.0)), 2));
}

void test_map_keeps_metres_square(void** /*state*/) {
  const MapPicture wide = gradient_map(40, 20, true);  // 10 m × 5 m
  const pd::MapLayout layout = layout_of(wide);
  assert_close(layout.area.width_px / layout.area.height_px, 2.0, 0.01, 0.0);
  MapPicture tall = wide;
  tall.extent = Box{0.0, 0.0, 3.0, 9.0};
  const pd::MapLayout tall_layout = layout_of(tall);
  assert_close(tall_layout.area.height_px / tall_layout.area.width_px, 3.0, 0.02, 0.0);
  assert_string_equal(write_map_png(out_path("map_tall.png"), tall).c_str(), "");
}

void test_map_draws_missing_cells_grey(void** /*state*/) {
  MapPicture m = gradient_map(4, 2, true);
  m.values[0] = kNaN;  // bottom-left cell
  const std::string path = out_path("map_nan.png");
  assert_string_equal(write_map_png(path, m).c_str(), "");
  Image image;
  assert_true(load_png(path, &image));
  const pd::MapLayout layout = layout_of(m);
  const Pixel nan_cell = image.at(static_cast<int>(layout.area.left_px) + 5,
                                  static_cast<int>(layout.area.bottom_px()) - 5);
  assert_true(nan_cell.r == nan_cell.g && nan_cell.g == nan_cell.b);
  assert_true(nan_cell.r > 150 && nan_cell.r < 230);
  const Pixel above =
      image.at(static_cast<int>(layout.area.left_px) + 5, static_cast<int>(layout.area.top_px) + 5);
  assert_true(near(above, to_pixel(pd::viridis(0.0)), 2));
}

void test_map_draws_paths_and_markers(void** /*state*/) {
  MapPicture m;
  m.cols = 10;
  m.rows = 10;
  m.values.assign(100, 0.0);
  m.extent = Box{0.0, 0.0, 10.0, 10.0};
  const std::string bare_path = out_path("map_bare.png");
  assert_string_equal(write_map_png(bare_path, m).c_str(), "");

  MapPath path;
  path.label = "agent 0";
  path.points = {Vec2(1.0, 2.0), Vec2(9.0, 2.0), Vec2(kNaN, 3.0), Vec2(9.0, 8.0), Vec2(1.0, 8.0)};
  m.paths.push_back(path);
  m.paths.push_back(MapPath{"", {}});  // index 1 has no trail, its marker still gets colour 1
  m.markers.push_back(MapMarker{Pose{kNaN, 1.0, 0.0}, "lost"});
  m.markers.push_back(MapMarker{Pose{5.0, 5.0, kPi / 2.0}, "a1"});
  m.markers.push_back(MapMarker{Pose{50.0, 5.0, 0.0}, "far outside"});
  const std::string overlay_path = out_path("map_overlays.png");
  assert_string_equal(write_map_png(overlay_path, m).c_str(), "");

  Image bare;
  Image overlay;
  assert_true(load_png(bare_path, &bare));
  assert_true(load_png(overlay_path, &overlay));
  const pd::MapLayout layout = layout_of(m);
  const pd::PixelRect area = inside_frame(layout.area);
  const Pixel path_colour = to_pixel(pd::palette_colour(0));
  const Pixel marker_colour = to_pixel(pd::palette_colour(1));
  assert_int_equal(count_near(bare, path_colour, 2, whole(bare)), 0);
  assert_true(count_near(overlay, path_colour, 2, area) > 2 * static_cast<int>(area.width_px));
  // The NaN point splits the path: nothing joins (9, 2) to (9, 8).
  const auto around = [&](double x_m, double y_m) {
    return pd::PixelRect{layout.x.to_px(x_m) - 4.0, layout.y.to_px(y_m) - 4.0, 8.0, 8.0};
  };
  assert_true(count_near(overlay, path_colour, 2, around(5.0, 8.0)) > 0);
  assert_int_equal(count_near(overlay, path_colour, 2, around(9.0, 5.0)), 0);
  const int dot_px = count_near(overlay, marker_colour, 2, area);
  assert_true(dot_px > 30 && dot_px < 120);  // one dot of radius 5 px

  // Heading θ = π/2: the dark tick points up from the dot, nothing dark below it.
  const int cx = static_cast<int>(layout.x.to_px(5.0));
  const int cy = static_cast<int>(layout.y.to_px(5.0));
  const auto dark_pixels = [&](int y0, int y1) {
    // Near-black in every channel: the tick, not the dark purple (68, 1, 84) under it.
    const Pixel tick_colour{26, 26, 26};
    return count_near(overlay, tick_colour, 25,
                      pd::PixelRect{cx - 1.5, y0 - 0.5, 3.0, static_cast<double>(y1 - y0 + 1)});
  };
  assert_true(dark_pixels(cy - 14, cy - 8) > 4);
  assert_int_equal(dark_pixels(cy + 8, cy + 14), 0);
  // The path legend sits outside the map.
  assert_true(layout.legend.has_value());
  assert_true(layout.legend_left_px > layout.colour_bar.right_px());
}

void test_map_rejects_bad_input(void** /*state*/) {
  const MapPicture good = gradient_map(4, 3, true);
  std::vector<MapPicture> bad(7, good);
  bad[0].values.pop_back();  // 11 values for 4 × 3
  bad[1].cols = 0;
  bad[1].values.clear();
  bad[2].rows = -3;
  bad[3].extent.max_x_m = kNaN;
  bad[4].extent.max_y_m = bad[4].extent.min_y_m;  // no area
  bad[5].extent.min_x_m = kInf;
  bad[6].colour_max = -1.0;  // below colour_min
  for (std::size_t i = 0; i < bad.size(); ++i) {
    const std::string path = out_path("bad_map_" + std::to_string(i) + ".png");
    const std::string error = write_map_png(path, bad[i]);
    if (error.empty()) print_error("bad map %zu was accepted\n", i);
    assert_false(error.empty());
    assert_true(mentions(error, path));
    assert_false(file_exists(path));
  }
  assert_string_equal(write_map_png(out_path("good_map.png"), good).c_str(), "");
}

void test_unwritable_path_is_reported(void** /*state*/) {
  const std::string path = "/nonexistent-dir/x.png";
  LinePlot plot;
  plot.series.push_back(sine_series("s", 0.0, 10));
  const std::string line_error = write_line_plot_png(path, plot);
  assert_false(line_error.empty());
  assert_true(mentions(line_error, path));
  const std::string map_error = write_map_png(path, gradient_map(4, 3, true));
  assert_false(map_error.empty());
  assert_true(mentions(map_error, path));
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_nice_step_is_1_2_or_5_times_a_power_of_ten),
      cmocka_unit_test(test_linear_ticks_cover_the_range_with_readable_labels),
      cmocka_unit_test(test_log_ticks_sit_on_decades),
      cmocka_unit_test(test_viridis_matches_its_table_and_clamps),
      cmocka_unit_test(test_palette_has_ten_distinct_colours_and_cycles),
      cmocka_unit_test(test_line_plot_is_a_full_size_non_blank_picture),
      cmocka_unit_test(test_line_plot_draws_each_series_in_its_palette_colour),
      cmocka_unit_test(test_line_plot_legend_only_for_few_series),
      cmocka_unit_test(test_line_plot_breaks_lines_at_non_finite_points),
      cmocka_unit_test(test_line_plot_log_axis_skips_non_positive_values),
      cmocka_unit_test(test_line_plot_reference_line_is_dashed),
      cmocka_unit_test(test_line_plot_y_from_zero_starts_the_axis_at_zero),
      cmocka_unit_test(test_line_plot_survives_degenerate_input),
      cmocka_unit_test(test_line_plot_rejects_mismatched_sizes),
      cmocka_unit_test(test_map_runs_from_low_to_high_colour_left_to_right),
      cmocka_unit_test(test_map_row_zero_is_at_the_bottom),
      cmocka_unit_test(test_map_keeps_metres_square),
      cmocka_unit_test(test_map_draws_missing_cells_grey),
      cmocka_unit_test(test_map_draws_paths_and_markers),
      cmocka_unit_test(test_map_rejects_bad_input),
      cmocka_unit_test(test_unwritable_path_is_reported),
  };
  return cmocka_run_group_tests(tests, make_temp_dir, remove_temp_dir);
}
