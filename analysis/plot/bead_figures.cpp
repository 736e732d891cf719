#include "plot/bead_figures.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <vtkActor.h>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkChartHistogram2D.h>
#include <vtkColorTransferFunction.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkPlot.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include "common/colormaps.h"
#include "graphics/color_bar.h"
#include "graphics/drum_outline.h"
#include "graphics/offscreen_context.h"
#include "graphics/figure.h"
#include "common/units.h"

namespace tumble {
namespace {

std::string number(double v, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

// The histogram's shared ranges: contact time 0..t_max, rise rise_lo..rise_hi, in nx x ny bins.
struct HistogramRange {
  double t_max = 0, rise_lo = HUGE_VAL, rise_hi = -HUGE_VAL;
  static constexpr int nx = 60, ny = 40;
  double dx() const { return t_max / nx; }
  double dy() const { return (rise_hi - rise_lo) / ny; }
};

// One population's beads binned by contact time and rise, as log10(1 + beads): the many beads that
// never touched a wall would wash out the rest. `most` gets the largest value.
vtkSmartPointer<vtkImageData> histogram_image(const BeadExposure& beads, const std::vector<char>& member, const HistogramRange& h,
                                              double& most) {
  const int nx = HistogramRange::nx, ny = HistogramRange::ny;
  const double dx = h.dx(), dy = h.dy();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(nx, ny, 1);
  image->SetOrigin(0.5 * dx, h.rise_lo + 0.5 * dy, 0);
  image->SetSpacing(dx, dy, 1);
  image->AllocateScalars(VTK_DOUBLE, 1);
  auto* counts = static_cast<double*>(image->GetScalarPointer());
  std::fill(counts, counts + nx * ny, 0.0);
  for (std::size_t i = 0; i < beads.contact_time.size(); ++i) {
    if (!member[i]) continue;
    const int ix = std::min(nx - 1, static_cast<int>(beads.contact_time[i] / dx));
    const int iy = std::min(ny - 1, static_cast<int>((beads.temperature_rise[i] - h.rise_lo) / dy));
    counts[iy * nx + ix] += 1;
  }
  most = 1;
  for (int k = 0; k < nx * ny; ++k) most = std::max(most, counts[k] = std::log10(1 + counts[k]));
  return image;
}

// The least-squares line over the panel's range.
void add_fit_line(vtkChartHistogram2D* chart, const ExposureRow& r, const HistogramRange& h) {
  auto table = vtkSmartPointer<vtkTable>::New();
  auto xs = vtkSmartPointer<vtkDoubleArray>::New(), ys = vtkSmartPointer<vtkDoubleArray>::New();
  xs->SetName("t_w");
  ys->SetName("least-squares line");
  for (double x : {0.0, h.t_max}) {
    xs->InsertNextValue(x);
    ys->InsertNextValue(std::clamp(r.intercept_k + r.slope_k_per_s * x, h.rise_lo, h.rise_hi));
  }
  table->AddColumn(xs);
  table->AddColumn(ys);
  vtkPlot* line = chart->AddPlot(vtkChart::LINE);
  line->SetInputData(table, 0, 1);
  line->SetColor(214, 39, 40, 255);
  line->SetWidth(2.5);
}

// White (none) to dark blue (most), and the panel's title and axes.
void style_histogram(vtkChartHistogram2D* chart, double most, const std::string& title) {
  auto colors = vtkSmartPointer<vtkColorTransferFunction>::New();
  colors->AddRGBPoint(0, 1, 1, 1);
  colors->AddRGBPoint(0.05 * most, 0.8, 0.87, 1.0);
  colors->AddRGBPoint(0.5 * most, 0.3, 0.5, 0.9);
  colors->AddRGBPoint(most, 0.05, 0.1, 0.4);
  chart->SetTransferFunction(colors);
  chart->SetTitle(title);
  chart->GetTitleProperties()->SetFontSize(15);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("contact time with the heated walls since t = 0, summed over the parts (s)");
  chart->GetAxis(vtkAxis::LEFT)->SetTitle("T - T0 (K)");
  for (int ax : {vtkAxis::BOTTOM, vtkAxis::LEFT}) {
    chart->GetAxis(ax)->GetTitleProperties()->SetFontSize(14);
    chart->GetAxis(ax)->GetLabelProperties()->SetFontSize(12);
  }
}

} // namespace

void write_exposure_histogram(const std::string& path, const BeadAnalyses& a) {
  const BeadStatsResult& b = *a.bead_stats;
  const BeadExposure& beads = b.last;
  const BeadStatsResult::Frame& last = b.frames.back();
  const std::size_t pops = a.population_names.size();
  const int width = 1100, panel_height = 520, height = panel_height * static_cast<int>(pops);
  // One axis range for every panel, so that populations compare at a glance.
  HistogramRange range;
  for (std::size_t i = 0; i < beads.contact_time.size(); ++i) {
    range.t_max = std::max(range.t_max, beads.contact_time[i]);
    range.rise_lo = std::min(range.rise_lo, beads.temperature_rise[i]), range.rise_hi = std::max(range.rise_hi, beads.temperature_rise[i]);
  }
  if (!(range.t_max > 0)) range.t_max = 1;
  if (!(range.rise_hi > range.rise_lo)) range.rise_hi = range.rise_lo + 1;
  OffscreenContext ctx(width, height);
  auto view = vtkSmartPointer<vtkContextView>::New();
  view->SetRenderWindow(ctx.window());
  view->GetRenderer()->SetBackground(1, 1, 1);
  for (std::size_t p = 0; p < pops; ++p) {
    double most = 1;
    auto image = histogram_image(beads, a.members[p], range, most);
    auto chart = vtkSmartPointer<vtkChartHistogram2D>::New();
    chart->SetAutoSize(false);
    chart->SetSize(vtkRectf(0, static_cast<float>(height - (p + 1) * panel_height), width, panel_height));
    chart->SetInputData(image);
    const ExposureRow& r = last.populations[p];
    style_histogram(chart, most,
                    a.population_names[p] + " at t = " + number(last.time_s) + " s: " + std::to_string(r.count) + " beads, Pearson r " +
                        number(r.pearson_r) + ", Spearman rho " + number(r.spearman_rho) + ", slope " + number(r.slope_k_per_s) +
                        " K/s (colour: log10(1 + beads))");
    if (std::isfinite(r.slope_k_per_s)) add_fit_line(chart, r, range);
    view->GetScene()->AddItem(chart);
  }
  write_png(ctx.capture(), path);
}

// From the radial profile's table (radial_profile_table: one row per bin of each window, the
// empty bins beyond the bed left out): pooled over a window, that profile; per frame, the first
// and the last frame's (dashed).
void write_radial_figure(const std::string& path, const BeadAnalyses& a) {
  const ResultTable table = radial_profile_table(a);
  const auto &first = column(table, "first_frame").numbers,
             &last = column(table, "last_frame").numbers;
  std::vector<std::size_t> starts; // each window's first row
  for (std::size_t k = 0; k < table.rows(); ++k)
    if (k == 0 || first[k] != first[k - 1] || last[k] != last[k - 1])
      starts.push_back(k);
  starts.push_back(table.rows());
  std::vector<std::size_t> shown; // the windows drawn: the last, and the first before it
  if (starts.size() > 1)
    shown.push_back(starts.size() - 2);
  if (starts.size() > 2)
    shown.insert(shown.begin(), 0);
  Panel fractions{"number fraction against distance from the bed's centroid", "r (mm)", "number fraction", {}};
  Panel temperatures{"mean temperature against distance from the bed's centroid", "r (mm)", "mean temperature (C)", {}};
  for (std::size_t w : shown) {
    const std::size_t from = starts[w], to = starts[w + 1];
    auto rows = [&](const std::string& name) {
      const auto& v = column(table, name).numbers;
      return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(from),
                                 v.begin() + static_cast<std::ptrdiff_t>(to));
    };
    const double from_s = column(table, "from_s").numbers[from],
                 to_s = column(table, "to_s").numbers[from];
    const std::string when = from_s == to_s
                                 ? "t = " + number(from_s) + " s"
                                 : "t = " + number(from_s) + " .. " + number(to_s) + " s";
    const bool dashed = shown.size() > 1 && w == shown.front();
    std::vector<double> r_mm = rows("r_from_m");
    const std::vector<double> r_to = rows("r_to_m");
    for (std::size_t k = 0; k < r_mm.size(); ++k)
      r_mm[k] = 0.5 * (r_mm[k] + r_to[k]) * 1e3;
    for (const std::string& p : a.population_names) {
      fractions.series.push_back({p + ", " + when, r_mm, rows("fraction_" + p), dashed});
      temperatures.series.push_back({p + ", " + when, r_mm, rows("t_mean_" + p + "_c"), dashed});
    }
    temperatures.series.push_back({"bed, " + when, r_mm, rows("t_mean_c"), dashed});
  }
  write_figure(path, {fractions, temperatures});
}

std::vector<std::string> field_map_paths(const std::string& prefix, const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const auto& n : names) out.push_back(prefix + "-fraction-" + n + ".png");
  out.push_back(prefix + "-temperature.png");
  return out;
}

namespace {

// Every counted cell as a polygon (a sector's arcs in steps of 2 degrees) with its value.
vtkSmartPointer<vtkPolyData> cell_polygons(const FieldMapResult& m, const std::vector<double>& value) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  auto scalars = vtkSmartPointer<vtkDoubleArray>::New();
  for (std::size_t k = 0; k < m.map.cells(); ++k) {
    if (!m.grid.counted(k)) continue;
    const CellShape s = m.grid.shape(k);
    std::vector<std::array<double, 2>> corners;
    if (s.sector) {
      const int arc = std::max(2, static_cast<int>(std::ceil((s.b1 - s.b0) / (M_PI / 90))));
      for (int j = 0; j <= arc; ++j) {
        const double t = s.b0 + (s.b1 - s.b0) * j / arc;
        corners.push_back({s.a1 * std::cos(t), s.a1 * std::sin(t)});
      }
      for (int j = arc; j >= 0; --j) {
        const double t = s.b0 + (s.b1 - s.b0) * j / arc;
        corners.push_back({s.a0 * std::cos(t), s.a0 * std::sin(t)});
      }
    } else {
      corners = {{s.a0, s.b0}, {s.a1, s.b0}, {s.a1, s.b1}, {s.a0, s.b1}};
    }
    polys->InsertNextCell(static_cast<vtkIdType>(corners.size()));
    for (const auto& c : corners) polys->InsertCellPoint(points->InsertNextPoint(c[0], c[1], 0));
    scalars->InsertNextValue(value[k]);
  }
  auto cells = vtkSmartPointer<vtkPolyData>::New();
  cells->SetPoints(points);
  cells->SetPolys(polys);
  cells->GetCellData()->SetScalars(scalars);
  return cells;
}

// The drum's cross-section filling the image, with room for the bar on the right.
void frame_the_drum(vtkRenderer* renderer, double radius) {
  vtkCamera* cam = renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetPosition(0.08 * radius, 0, 1.0);
  cam->SetFocalPoint(0.08 * radius, 0, 0);
  cam->SetViewUp(0, 1, 0);
  cam->SetParallelScale(radius * 1.12);
  cam->SetClippingRange(0.5, 2.0);
}

// One map: every counted cell as a polygon colored by `value` (NaN: light grey), the drum's
// circle (and its baffles when the cells turn with the drum), a title and a color bar.
void write_one_map(const std::string& path, const FieldMapResult& m, const std::vector<double>& value, const std::string& title,
                   const std::string& bar_title, double lo, double hi, bool viridis) {
  const int width = 1000, height = 820;
  OffscreenContext ctx(width, height);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(1, 1, 1);
  ctx.window()->AddRenderer(renderer);
  const double radius = m.drum.inner_radius_m;
  auto lut = colormap_lookup_table(viridis ? Colormap::viridis : Colormap::inferno, lo, hi);
  lut->SetNanColor(0.85, 0.85, 0.85, 1.0);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(cell_polygons(m, value));
  mapper->SetLookupTable(lut);
  mapper->SetScalarRange(lo, hi);
  mapper->SetScalarModeToUseCellData();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->LightingOff();
  renderer->AddActor(actor);
  // The drum's outline; its baffles too when the cells turn with it (fixed in that frame).
  const bool baffles = m.grid.drum_frame();
  renderer->AddActor(drum_circle_actor(radius, 0.001, 3, baffles ? m.drum.baffle_count : 0, m.drum.baffle_height_m));
  renderer->AddActor2D(color_bar(lut, bar_title, {0.84, 0.1, 0.14, 0.78, 16, 14, "%.2f"}));
  auto text = vtkSmartPointer<vtkTextActor>::New();
  text->SetInput(title.c_str());
  text->GetTextProperty()->SetFontSize(17);
  text->GetTextProperty()->SetColor(0.05, 0.05, 0.05);
  text->SetDisplayPosition(14, height - 34);
  renderer->AddActor2D(text);
  frame_the_drum(renderer, radius);
  write_png(ctx.capture(), path);
}

} // namespace

// The cells' values from the field map's table (field_map_table), their shapes and the drum from
// the map's grid.
void write_field_maps(const std::string& prefix, const BeadAnalyses& a) {
  const FieldMapResult& m = *a.field_map;
  const ResultTable table = field_map_table(a);
  const auto paths = field_map_paths(prefix, a.population_names);
  const std::string window = "t = " + number(m.from_s) + " .. " + number(m.to_s) + " s (" +
                             std::to_string(m.frames) + " frames), " +
                             (m.grid.drum_frame() ? "cells turning with the drum" : "lab frame");
  for (std::size_t p = 0; p < a.population_names.size(); ++p) {
    const std::vector<double>& v = column(table, "fraction_" + a.population_names[p]).numbers;
    write_one_map(paths[p], m, v, "number fraction C' of " + a.population_names[p] + ", " + window, "C' " + a.population_names[p], 0.0,
                  1.0, true);
  }
  const std::vector<double>& v = column(table, "t_mean_c").numbers;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (double t : v)
    if (std::isfinite(t))
      lo = std::min(lo, t), hi = std::max(hi, t);
  if (!(hi > lo)) lo = std::isfinite(lo) ? lo - 0.5 : 0, hi = lo + 1;
  write_one_map(paths.back(), m, v, "mean temperature, " + window, "T (C)", lo, hi, false);
}

} // namespace tumble
