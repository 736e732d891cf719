// tumble-render's scene on synthetic frames with DISPLAY unset: bead colors at known pixels (each
// species' color, both ends of the temperature map), the background between beads, a baffle at
// the logged angle, and the slice view leaving out beads outside its slab.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include <vtkImageData.h>

#include "scene/drum_scene.h"
#include "support/synthetic_log.h"

using namespace tumble;
using namespace tumble::test;

namespace {
std::array<int, 3> pixel(vtkImageData* img, const std::array<double, 2>& at) {
  const int x = static_cast<int>(std::lround(at[0])), y = static_cast<int>(std::lround(at[1]));
  const auto* p = static_cast<unsigned char*>(img->GetScalarPointer(x, y, 0));
  return {p[0], p[1], p[2]};
}
bool near(const std::array<int, 3>& got, const std::array<unsigned char, 3>& want, int tol) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(got[k] - want[k]) > tol) return false;
  return true;
}

struct Scene4 {
  LogHeader header;
  std::vector<float> position, temperature;
  std::vector<int> category;
};
// Four 3 mm beads on the x axis at known places; species 0, 1, 0, 1; temperatures at both ends.
Scene4 four_beads() {
  Scene4 s;
  s.header = synthetic_header(4);
  for (auto& r : s.header.radius_m) r = 0.0015;
  const float xs[4] = {-0.06f, -0.02f, 0.02f, 0.06f};
  for (int i = 0; i < 4; ++i) {
    s.position.insert(s.position.end(), {xs[i], 0.0f, 0.021f});
    s.temperature.push_back(i < 2 ? 298.15f : 323.15f);
    s.category.push_back(s.header.species_of[i]);
  }
  return s;
}
} // namespace

TEST_CASE("species colors at the beads' pixels, background between them", "[render]") {
  unsetenv("DISPLAY");
  Scene4 s = four_beads();
  SceneOptions o;
  o.width = 1600, o.height = 1200;
  o.coloring = Coloring::species;
  o.category_names = {"A", "B"};
  o.t_min_k = 298.15, o.t_max_k = 323.15;
  DrumScene scene(s.header, o);
  vtkImageData* img = scene.render({1.0, 0.0, s.position.data(), s.temperature.data(), s.category.data()});
  int dims[3];
  img->GetDimensions(dims);
  REQUIRE(dims[0] == 1600);
  REQUIRE(dims[1] == 1200);
  for (int i = 0; i < 4; ++i) {
    const auto at = scene.world_to_pixel(s.position[3 * i], s.position[3 * i + 1]);
    const auto got = pixel(img, at);
    INFO("bead " << i << " at pixel " << at[0] << ", " << at[1] << ": " << got[0] << " " << got[1] << " " << got[2]);
    CHECK(near(got, DrumScene::category_color(i % 2), 10));
  }
  // Between beads 1 and 2 (x = 0): the background.
  CHECK(near(pixel(img, scene.world_to_pixel(0.0, 0.0)), {247, 247, 247}, 3));
}

TEST_CASE("temperature colors: both ends of the color map, inferno by default and rainbow on request", "[render]") {
  unsetenv("DISPLAY");
  Scene4 s = four_beads();
  for (Colormap map : {Colormap::inferno, Colormap::rainbow}) {
    SceneOptions o;
    o.width = 1280, o.height = 960;
    o.t_min_k = 298.15, o.t_max_k = 323.15;
    o.colormap = map;
    DrumScene scene(s.header, o);
    vtkImageData* img = scene.render({2.5, 0.0, s.position.data(), s.temperature.data(), s.category.data()});
    const auto cold = pixel(img, scene.world_to_pixel(-0.06, 0)), hot = pixel(img, scene.world_to_pixel(0.06, 0));
    if (map == Colormap::inferno) {
      CHECK(near(cold, {0, 0, 4}, 8));       // 25 C: inferno's black end
      CHECK(near(hot, {252, 254, 164}, 8));  // 50 C: its pale yellow end
    } else {
      CHECK(near(cold, {0, 0, 255}, 8));  // 25 C: blue
      CHECK(near(hot, {255, 0, 0}, 8));   // 50 C: red
    }
    CHECK(near(cold, scene.temperature_color(298.15), 8));
  }
}

TEST_CASE("a baffle is drawn at the logged angle", "[render]") {
  unsetenv("DISPLAY");
  Scene4 s = four_beads();
  SceneOptions o;
  o.width = 800, o.height = 800;
  o.coloring = Coloring::species;
  o.category_names = {"A", "B"};
  o.t_min_k = 298.15, o.t_max_k = 323.15;
  DrumScene scene(s.header, o);
  const double angle = 0.3; // baffle 0 at 0.3 rad, the others a quarter turn apart
  vtkImageData* img = scene.render({0, angle, s.position.data(), s.temperature.data(), s.category.data()});
  const double r = s.header.drum.inner_radius_m - s.header.drum.baffle_height_m / 2;
  const std::array<unsigned char, 3> baffle{89, 89, 102};
  for (int k = 0; k < 4; ++k) {
    const double phi = angle + M_PI / 2 * k;
    INFO("baffle " << k);
    CHECK(near(pixel(img, scene.world_to_pixel(r * std::cos(phi), r * std::sin(phi))), baffle, 6));
  }
  // Where a baffle would be at angle 0: background.
  CHECK(near(pixel(img, scene.world_to_pixel(r, 0)), {247, 247, 247}, 3));
}

TEST_CASE("the slice view shows only beads in its slab", "[render]") {
  unsetenv("DISPLAY");
  Scene4 s = four_beads();
  s.position[2] = 0.005f; // bead 0 near the rear plate
  SceneOptions o;
  o.width = 1280, o.height = 960;
  o.coloring = Coloring::species;
  o.category_names = {"A", "B"};
  o.view = View::slice;
  o.slab_z0 = 0.018, o.slab_z1 = 0.024;
  o.t_min_k = 298.15, o.t_max_k = 323.15;
  DrumScene scene(s.header, o);
  vtkImageData* img = scene.render({0, 0, s.position.data(), s.temperature.data(), s.category.data()});
  CHECK(near(pixel(img, scene.world_to_pixel(-0.06, 0)), {247, 247, 247}, 3));
  CHECK(near(pixel(img, scene.world_to_pixel(-0.02, 0)), DrumScene::category_color(1), 10));
}
