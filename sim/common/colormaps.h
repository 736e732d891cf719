#pragma once
// Color maps of the renderer and the analysis figures (one table, style.md). The perceptually
// uniform maps are matplotlib's (van der Walt & Smith 2015; cividis: Nuñez et al. 2018), sampled at
// nine evenly spaced points and interpolated linearly between them; "rainbow" is the blue-to-red
// hue ramp tumble used before. Species and populations take Okabe & Ito's color-blind-safe palette.
#include <algorithm>
#include <array>
#include <cmath>

#include "common/named_table.h"

namespace tumble {

enum class Colormap { inferno, viridis, magma, cividis, rainbow };
inline constexpr std::array<NamedValue<Colormap>, 5> colormaps{{
    {Colormap::inferno, "inferno", "black - purple - orange - pale yellow, perceptually uniform (default)"},
    {Colormap::viridis, "viridis", "purple - teal - yellow, perceptually uniform"},
    {Colormap::magma, "magma", "black - purple - pink - pale yellow, perceptually uniform"},
    {Colormap::cividis, "cividis", "blue - grey - yellow, uniform and readable with colour-vision deficiency"},
    {Colormap::rainbow, "rainbow", "blue - green - red hue ramp (not uniform: bands appear where there are none)"},
}};

namespace colormap_detail {
using Anchors = std::array<std::array<double, 3>, 9>;
inline constexpr Anchors inferno{{{0.001, 0.000, 0.014}, {0.106, 0.047, 0.254}, {0.316, 0.071, 0.485}, {0.513, 0.148, 0.508},
                                  {0.716, 0.215, 0.475}, {0.896, 0.331, 0.327}, {0.984, 0.531, 0.130}, {0.976, 0.785, 0.202},
                                  {0.988, 0.998, 0.645}}};
inline constexpr Anchors viridis{{{0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530}, {0.207, 0.372, 0.553},
                                  {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551}, {0.135, 0.659, 0.518}, {0.478, 0.821, 0.318},
                                  {0.993, 0.906, 0.144}}};
inline constexpr Anchors magma{{{0.001, 0.000, 0.014}, {0.099, 0.067, 0.264}, {0.297, 0.071, 0.503}, {0.491, 0.132, 0.507},
                                {0.716, 0.215, 0.475}, {0.904, 0.306, 0.396}, {0.986, 0.538, 0.381}, {0.996, 0.778, 0.542},
                                {0.987, 0.991, 0.750}}};
inline constexpr Anchors cividis{{{0.000, 0.135, 0.305}, {0.097, 0.207, 0.424}, {0.255, 0.288, 0.424}, {0.376, 0.375, 0.434},
                                  {0.486, 0.469, 0.471}, {0.602, 0.567, 0.473}, {0.731, 0.671, 0.438}, {0.863, 0.782, 0.369},
                                  {0.996, 0.910, 0.220}}};
// HSV hue from 0.667 (blue) to 0 (red) at full saturation and value.
inline std::array<double, 3> hue_ramp(double u) {
  const double h = (1 - u) * 4.0; // 0.667 of the hue circle = 4 sixths
  const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
  if (h < 1) return {1, x, 0};
  if (h < 2) return {x, 1, 0};
  if (h < 3) return {0, 1, x};
  return {0, x, 1};
}
} // namespace colormap_detail

// The color (RGB in [0, 1]) of u in [0, 1] (clamped).
inline std::array<double, 3> colormap_rgb(Colormap map, double u) {
  using namespace colormap_detail;
  u = std::clamp(std::isfinite(u) ? u : 0.0, 0.0, 1.0);
  if (map == Colormap::rainbow) return hue_ramp(u);
  const Anchors& a = map == Colormap::inferno ? inferno : map == Colormap::viridis ? viridis : map == Colormap::magma ? magma : cividis;
  const double x = u * 8;
  const int k = std::min(7, static_cast<int>(x));
  const double f = x - k;
  return {a[k][0] + f * (a[k + 1][0] - a[k][0]), a[k][1] + f * (a[k + 1][1] - a[k][1]), a[k][2] + f * (a[k + 1][2] - a[k][2])};
}

// Okabe & Ito (2008), "Color Universal Design": eight colors told apart with any common form of
// color-vision deficiency (black last; beads of a ninth kind repeat the list).
inline constexpr unsigned char category_palette[8][3] = {{0, 114, 178},  {230, 159, 0},  {0, 158, 115}, {213, 94, 0},
                                                         {86, 180, 233}, {204, 121, 167}, {240, 228, 66}, {0, 0, 0}};

} // namespace tumble
