// Obstacles on the map pictures (report/obstacle_overlay.hpp, output/map_areas.cpp): a static
// obstacle is drawn opaque grey over the field; a moving one, three quarters grey over the
// field, where it is at the picture's time and not where it started.
#include <cairo.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "output/colour.hpp"
#include "output/map_layout.hpp"
#include "output/map_parts.hpp"
#include "output/plot_canvas.hpp"
#include "report/obstacle_overlay.hpp"
#include "dfcov_test.hpp"  // last: cmocka.h's macros must not reach other headers

namespace {

namespace pd = dfcov::sim::plot_detail;
using dfcov::Vec2;

struct Rgb8 {
  int r, g, b;
};

// The picture's pixel at world point q (cairo ARGB32 words, as written).
Rgb8 pixel_at(const std::string& path, const pd::MapLayout& layout, const Vec2& q) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  const int x = static_cast<int>(layout.x.to_px(q.x()));
  const int y = static_cast<int>(layout.y.to_px(q.y()));
  const unsigned char* row = cairo_image_surface_get_data(s) + y * cairo_image_surface_get_stride(s);
  std::uint32_t v = 0;
  std::memcpy(&v, row + 4 * x, sizeof v);
  cairo_surface_destroy(s);
  return Rgb8{static_cast<int>((v >> 16U) & 0xFFU), static_cast<int>((v >> 8U) & 0xFFU),
              static_cast<int>(v & 0xFFU)};
}

void assert_colour(const Rgb8& p, double r, double g, double b) {
  const auto byte = [](double v) { return static_cast<int>(v * 255.0 + 0.5); };
  if (std::abs(p.r - byte(r)) <= 2 && std::abs(p.g - byte(g)) <= 2 && std::abs(p.b - byte(b)) <= 2) return;
  print_error("pixel (%d, %d, %d), expected (%d, %d, %d)\n", p.r, p.g, p.b, byte(r), byte(g), byte(b));
  fail();
}

void static_and_moving_obstacles_are_drawn(void** /*state*/) {
  const std::string text = R"(name = "pictures"
[world]
origin_m = [0.0, 0.0]
size_m = [20.0, 20.0]
cell_m = 0.5
[time]
duration_s = 4.0
period_s = 0.05
[task]
kind = "uniform"
[[obstacles]]
kind = "rectangle"
min_m = [8.0, 8.0]
max_m = [12.0, 12.0]
[[obstacles]]
kind = "circle"
center_m = [3.0, 16.0]
radius_m = 1.5
velocity_mps = [2.0, 0.0]
[[agents]]
id = 1
start = [2.0, 2.0, 0.0]
adf = { kind = "gaussian", amplitude = 3.0, sigma_m = 2.0 }
)";
  const dfcov::sim::ScenarioLoad load = dfcov::sim::load_scenario_text(text, "inline.toml");
  assert_true(load.scenario.has_value());
  const dfcov::sim::Scenario& s = *load.scenario;

  dfcov::sim::MapPicture picture;
  picture.title = "obstacles";
  picture.colour_label = "v";
  picture.cols = s.grid.cols;
  picture.rows = s.grid.rows;
  picture.values.assign(s.grid.cell_count(), 0.5);
  picture.extent = s.grid.bounds();
  dfcov::sim::add_obstacle_areas(s, 2.0, picture);  // the circle is at (7, 16) then
  assert_int_equal(picture.areas.size(), 2);
  assert_false(picture.areas[0].moving);
  assert_true(picture.areas[1].moving);

  char pattern[] = "/tmp/dfcov-obstacle-pictures-XXXXXX";
  const char* dir = mkdtemp(pattern);
  assert_non_null(dir);
  const std::string path = std::string(dir) + "/map.png";
  assert_true(dfcov::sim::write_map_png(path, picture).empty());
  pd::MapLayout layout;
  {
    const pd::MeasuringContext measure;
    layout = pd::map_layout(measure.cr(), picture);
  }
  const pd::Rgb field = pd::heatmap_colour(0.5, layout.colour.range);
  assert_colour(pixel_at(path, layout, Vec2(10.0, 10.0)), 0.35, 0.35, 0.35);
  assert_colour(pixel_at(path, layout, Vec2(7.0, 16.0)), 0.75 * 0.62 + 0.25 * field.r, 0.75 * 0.62 + 0.25 * field.g,
                0.75 * 0.62 + 0.25 * field.b);
  assert_colour(pixel_at(path, layout, Vec2(3.0, 16.0)), field.r, field.g, field.b);  // where it started
  assert_colour(pixel_at(path, layout, Vec2(15.0, 5.0)), field.r, field.g, field.b);
  std::filesystem::remove_all(dir);
  cairo_debug_reset_static_data();
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(static_and_moving_obstacles_are_drawn),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
