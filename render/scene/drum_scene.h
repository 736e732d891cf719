#pragma once
// The picture of one frame: the drum seen along its axis through the glass (orthographic, x to
// the right, y up), beads as shaded spheres at their true radius colored by temperature, species
// or population, the drum's circle and baffles at the frame's angle, a time stamp, and a color
// bar (temperature) or a legend (species, population). The actors are built once and updated
// frame by frame.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "common/colormaps.h"
#include "log/log_types.h"

class vtkImageData;

namespace tumble {

enum class Coloring { temperature, species, population };
enum class View { front, slice };

struct SceneOptions {
  int width = 1280, height = 1024;
  Coloring coloring = Coloring::temperature;
  View view = View::front;
  double slab_z0 = 0, slab_z1 = 0;   // slice view: bead centres in [z0, z1]
  double t_min_k = 0, t_max_k = 0;   // color range
  Colormap colormap = Colormap::inferno;
  std::vector<std::string> category_names; // species or populations, in index order
};

struct FrameData {
  double time_s = 0, drum_angle_rad = 0;
  const float* position = nullptr;    // 3N
  const float* temperature = nullptr; // N
  const int* category = nullptr;      // N: species or population index; -1 for none (grey)
};

class DrumScene {
public:
  DrumScene(const LogHeader& header, const SceneOptions& options);
  ~DrumScene();
  vtkImageData* render(const FrameData& frame); // owned by the scene until the next call

  // Where a world point (x, y) lands in the image (pixel column, row from the bottom).
  std::array<double, 2> world_to_pixel(double x, double y) const;
  static std::array<unsigned char, 3> category_color(int index);
  std::array<unsigned char, 3> temperature_color(double kelvin) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace tumble
