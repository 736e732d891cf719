#include "graphics/figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include "common/error.h"
#include "graphics/offscreen_context.h"

namespace tumble {

double axis_offset(double lo, double hi) {
  const double span = hi - lo, magnitude = std::max(std::abs(lo), std::abs(hi));
  if (!(span >= 0) || !std::isfinite(span) || span >= 0.01 * magnitude)
    return 0.0;
  const double step = span > 0 ? std::pow(10.0, std::ceil(std::log10(span)))
                               : std::pow(10.0, std::floor(std::log10(magnitude)));
  return std::round(lo / step) * step;
}

namespace {
// A panel's smallest and largest finite y value (lo > hi when it has none).
std::pair<double, double> y_range(const Panel& panel) {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const Series& s : panel.series)
    for (double y : s.y)
      if (std::isfinite(y))
        lo = std::min(lo, y), hi = std::max(hi, y);
  return {lo, hi};
}
std::string offset_text(double offset) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.10g", offset);
  return buf;
}
} // namespace

void write_figure(const std::string& path, const std::vector<Panel>& panels, int width, int height_per_panel) {
  static const unsigned char palette[][3] = {{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {148, 103, 189},
                                             {255, 127, 14}, {140, 86, 75}, {227, 119, 194}, {23, 190, 207}};
  const int height = height_per_panel * static_cast<int>(panels.size());
  OffscreenContext ctx(width, height);
  auto view = vtkSmartPointer<vtkContextView>::New();
  view->SetRenderWindow(ctx.window());
  view->GetRenderer()->SetBackground(1, 1, 1);
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const Panel& panel = panels[p];
    auto chart = vtkSmartPointer<vtkChartXY>::New();
    chart->SetAutoSize(false);
    const float y0 = static_cast<float>(height - (p + 1) * height_per_panel);
    chart->SetSize(vtkRectf(0, y0, static_cast<float>(width), static_cast<float>(height_per_panel)));
    chart->SetTitle(panel.title);
    chart->GetTitleProperties()->SetFontSize(18);
    chart->GetAxis(vtkAxis::BOTTOM)->SetTitle(panel.x_label);
    const auto [lo, hi] = y_range(panel);
    const double offset = lo <= hi ? axis_offset(lo, hi) : 0.0;
    chart->GetAxis(vtkAxis::LEFT)
        ->SetTitle(offset == 0 ? panel.y_label : panel.y_label + " - " + offset_text(offset));
    for (int a : {vtkAxis::BOTTOM, vtkAxis::LEFT}) {
      chart->GetAxis(a)->GetTitleProperties()->SetFontSize(15);
      chart->GetAxis(a)->GetLabelProperties()->SetFontSize(13);
    }
    chart->SetShowLegend(true);
    chart->GetLegend()->SetLabelSize(13);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::TOP);
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const Series& ser = panel.series[s];
      auto table = vtkSmartPointer<vtkTable>::New();
      auto xs = vtkSmartPointer<vtkDoubleArray>::New();
      auto ys = vtkSmartPointer<vtkDoubleArray>::New();
      xs->SetName(panel.x_label.c_str());
      ys->SetName(ser.name.c_str());
      for (std::size_t i = 0; i < ser.x.size(); ++i) {
        if (!std::isfinite(ser.y[i])) continue; // e.g. MSI where too few cells count
        xs->InsertNextValue(ser.x[i]);
        ys->InsertNextValue(ser.y[i] - offset);
      }
      if (xs->GetNumberOfTuples() == 0) continue;
      table->AddColumn(xs);
      table->AddColumn(ys);
      vtkPlot* line = chart->AddPlot(vtkChart::LINE);
      line->SetInputData(table, 0, 1);
      const auto* c = palette[static_cast<std::size_t>(ser.color >= 0 ? ser.color : static_cast<int>(s)) % 8];
      line->SetColor(c[0], c[1], c[2], 255);
      line->SetWidth(2.5);
      if (ser.dashed) line->GetPen()->SetLineType(vtkPen::DASH_LINE);
      if (ser.dotted) line->GetPen()->SetLineType(vtkPen::DOT_LINE);
      line->SetLabel(ser.name);
    }
    view->GetScene()->AddItem(chart);
  }
  write_png(ctx.capture(), path);
}

} // namespace tumble
