#pragma once
// Line charts as PNG, headless: VTK's charts (vtkChartXY in a vtkContextView) rendered into the
// same OSMesa context as the renderer's images. Axes labelled with units, a legend per panel.
#include <string>
#include <vector>

namespace tumble {

struct Series {
  std::string name;
  std::vector<double> x, y;
  bool dashed = false;
  int color = -1;     // palette index; -1: the series' place in its panel
  bool dotted = false; // (instead of dashed)
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
};

// The value a panel's y values are drawn relative to: 0, or for values whose span is under 1 % of
// their magnitude (a bed warmed by 0.01 K from 25 C) the round number nearest the smallest,
// named in the axis title ("temperature (C) - 25"). VTK 9.1's charts draw no line at all through
// such values (measured: none at a span of 0.2 % of the magnitude, every line at 1 % and above).
double axis_offset(double lo, double hi);

// Panels stacked top to bottom in one image.
void write_figure(const std::string& path, const std::vector<Panel>& panels, int width = 1200, int height_per_panel = 450);

} // namespace tumble
