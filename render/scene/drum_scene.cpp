#include "scene/drum_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkLookupTable.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include "common/colormaps.h"
#include "graphics/color_bar.h"
#include "graphics/drum_outline.h"
#include "graphics/offscreen_context.h"
#include "common/units.h"

namespace tumble {

namespace {
constexpr double view_margin = 1.06;   // the drum's circle with a small border
constexpr double drum_viewport = 0.84; // the drum's share of the width; the bar or legend beside it
constexpr unsigned char no_category[3] = {160, 160, 160};
} // namespace

struct DrumScene::Impl {
  LogHeader header;
  SceneOptions options;
  std::unique_ptr<OffscreenContext> context;
  vtkSmartPointer<vtkRenderer> renderer;
  vtkSmartPointer<vtkPolyData> beads;
  vtkSmartPointer<vtkPolyData> baffles;
  vtkSmartPointer<vtkTextActor> stamp;
  vtkSmartPointer<vtkLookupTable> lut;
  vtkSmartPointer<vtkImageData> image;
  double scale = 1; // orthographic parallel scale (world half-height)
};

std::array<unsigned char, 3> DrumScene::category_color(int index) {
  const unsigned char* c = index < 0 ? no_category : category_palette[index % 8];
  return {c[0], c[1], c[2]};
}

std::array<unsigned char, 3> DrumScene::temperature_color(double kelvin) const {
  double rgb[3];
  impl_->lut->GetColor(kelvin, rgb);
  return {static_cast<unsigned char>(std::lround(rgb[0] * 255)), static_cast<unsigned char>(std::lround(rgb[1] * 255)),
          static_cast<unsigned char>(std::lround(rgb[2] * 255))};
}

std::array<double, 2> DrumScene::world_to_pixel(double x, double y) const {
  const double per_metre = 0.5 * impl_->options.height / impl_->scale;
  return {0.5 * impl_->options.width * drum_viewport + x * per_metre, 0.5 * impl_->options.height + y * per_metre};
}

namespace {

// Beads: sphere imposters at their true radius (point splats whose fragment shader draws a
// sphere lit by the headlight: n = (x, y, sqrt(1 - x^2 - y^2)), diffuse ~ n_z).
vtkSmartPointer<vtkActor> bead_actor(vtkPolyData* beads) {
  auto mapper = vtkSmartPointer<vtkPointGaussianMapper>::New();
  mapper->SetInputData(beads);
  mapper->SetScaleArray("radius");
  mapper->SetScaleFactor(1.0);
  mapper->SetTriangleScale(1.0);
  mapper->EmissiveOff();
  mapper->SetScalarModeToUsePointData();
  mapper->SetColorModeToDirectScalars();
  mapper->SetSplatShaderCode("//VTK::Color::Impl\n"
                             "float dist2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
                             "if (dist2 > 1.0) { discard; }\n"
                             "float nz = sqrt(1.0 - dist2);\n"
                             "ambientColor *= nz; diffuseColor *= nz;\n");
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetAmbient(0.15);
  actor->GetProperty()->SetDiffuse(0.85);
  return actor;
}

// Baffles: filled quads (their polygons are set every frame, with the drum's angle).
vtkSmartPointer<vtkActor> baffle_actor(vtkPolyData* baffles) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(baffles);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(0.35, 0.35, 0.4);
  actor->GetProperty()->LightingOff();
  return actor;
}

// Camera: orthographic, looking along -z from the front (glass) plate, the drum's circle filling
// the viewport with a small margin. Returns the parallel scale (world half-height).
double look_through_the_front_plate(vtkRenderer* renderer, double radius, double depth, double aspect) {
  vtkCamera* cam = renderer->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetPosition(0, 0, depth + 1.0);
  cam->SetFocalPoint(0, 0, depth / 2);
  cam->SetViewUp(0, 1, 0);
  const double scale = radius * view_margin * std::max(1.0, 1.0 / aspect);
  cam->SetParallelScale(scale);
  cam->SetClippingRange(0.5, 2.0);
  return scale;
}

// The time stamp, top left.
vtkSmartPointer<vtkTextActor> time_stamp(int width, int height) {
  auto stamp = vtkSmartPointer<vtkTextActor>::New();
  stamp->GetTextProperty()->SetFontSize(std::max(12, height / 40));
  stamp->GetTextProperty()->SetColor(0.05, 0.05, 0.05);
  stamp->SetDisplayPosition(width / 60, height - height / 40 - height / 60 - 4);
  return stamp;
}

// The temperature bar in the side viewport, labelled in C (the same colors as the beads' kelvin).
void add_temperature_bar(vtkRenderer* side, vtkLookupTable* kelvin, const SceneOptions& o) {
  auto celsius = vtkSmartPointer<vtkLookupTable>::New();
  celsius->DeepCopy(kelvin);
  celsius->SetTableRange(o.t_min_k - kelvin_offset, o.t_max_k - kelvin_offset);
  side->AddActor2D(color_bar(celsius, "temperature (C)",
                              {0.1, 0.1, 0.8, 0.8, std::max(10, o.height / 50), std::max(10, o.height / 55), "%.1f"}));
}

// The legend in the side viewport: a color swatch and the name of each category, in window pixels.
void add_category_legend(vtkRenderer* side, const SceneOptions& o) {
  const int x0 = static_cast<int>(drum_viewport * o.width) + o.width / 100, font = std::max(12, o.height / 45);
  for (std::size_t k = 0; k < o.category_names.size(); ++k) {
    const int y = o.height - o.height / 8 - static_cast<int>(k) * (font * 3 / 2);
    auto sp = vtkSmartPointer<vtkPoints>::New();
    for (auto [dx, dy] : {std::pair{0, 0}, std::pair{font, 0}, std::pair{font, font}, std::pair{0, font}})
      sp->InsertNextPoint(x0 - drum_viewport * o.width + dx, y + dy, 0); // the side viewport's pixels
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    const vtkIdType q[4] = {0, 1, 2, 3};
    cells->InsertNextCell(4, q);
    auto swatch = vtkSmartPointer<vtkPolyData>::New();
    swatch->SetPoints(sp);
    swatch->SetPolys(cells);
    auto sm = vtkSmartPointer<vtkPolyDataMapper2D>::New();
    sm->SetInputData(swatch);
    auto sa = vtkSmartPointer<vtkActor2D>::New();
    sa->SetMapper(sm);
    const auto c = DrumScene::category_color(static_cast<int>(k));
    sa->GetProperty()->SetColor(c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
    side->AddActor2D(sa);
    auto label = vtkSmartPointer<vtkTextActor>::New();
    label->SetInput(o.category_names[k].c_str());
    label->GetTextProperty()->SetFontSize(font);
    label->GetTextProperty()->SetColor(0.05, 0.05, 0.05);
    label->SetDisplayPosition(x0 + font * 3 / 2, y);
    side->AddActor2D(label);
  }
}

vtkSmartPointer<vtkRenderer> viewport(vtkRenderWindow* window, double x0, double x1) {
  auto r = vtkSmartPointer<vtkRenderer>::New();
  r->SetBackground(0.97, 0.97, 0.97);
  r->SetViewport(x0, 0, x1, 1);
  window->AddRenderer(r);
  return r;
}

} // namespace

// The drum's viewport (beads, circle, baffles, time stamp) and the side one (bar or legend).
DrumScene::DrumScene(const LogHeader& header, const SceneOptions& o) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.header = header;
  m.options = o;
  m.context = std::make_unique<OffscreenContext>(o.width, o.height);
  m.renderer = viewport(m.context->window(), 0, drum_viewport);
  auto side = viewport(m.context->window(), drum_viewport, 1);
  const double radius = header.drum.inner_radius_m, depth = header.drum.depth_m;
  m.beads = vtkSmartPointer<vtkPolyData>::New();
  m.renderer->AddActor(bead_actor(m.beads));
  m.renderer->AddActor(drum_circle_actor(radius, depth + 0.01)); // in front of the beads
  m.baffles = vtkSmartPointer<vtkPolyData>::New();
  m.renderer->AddActor(baffle_actor(m.baffles));
  m.scale = look_through_the_front_plate(m.renderer, radius, depth, drum_viewport * o.width / o.height);
  m.stamp = time_stamp(o.width, o.height);
  m.renderer->AddActor2D(m.stamp);
  m.lut = colormap_lookup_table(o.colormap, o.t_min_k, o.t_max_k);
  if (o.coloring == Coloring::temperature)
    add_temperature_bar(side, m.lut, o);
  else
    add_category_legend(side, o);
}

DrumScene::~DrumScene() = default;

vtkImageData* DrumScene::render(const FrameData& f) {
  Impl& m = *impl_;
  const std::size_t n = m.header.radius_m.size();
  auto pts = vtkSmartPointer<vtkPoints>::New();
  pts->SetDataTypeToFloat();
  auto radius = vtkSmartPointer<vtkFloatArray>::New();
  radius->SetName("radius");
  auto color = vtkSmartPointer<vtkUnsignedCharArray>::New();
  color->SetName("color");
  color->SetNumberOfComponents(3);
  pts->Allocate(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const float z = f.position[3 * i + 2];
    if (m.options.view == View::slice && (z < m.options.slab_z0 || z > m.options.slab_z1)) continue;
    pts->InsertNextPoint(f.position[3 * i], f.position[3 * i + 1], z);
    radius->InsertNextValue(static_cast<float>(m.header.radius_m[i]));
    const auto c = m.options.coloring == Coloring::temperature ? temperature_color(f.temperature[i])
                                                                 : category_color(f.category[i]);
    color->InsertNextTypedTuple(c.data());
  }
  m.beads->Initialize();
  m.beads->SetPoints(pts);
  m.beads->GetPointData()->AddArray(radius);
  m.beads->GetPointData()->SetScalars(color);
  m.beads->Modified();

  // Baffles at this frame's angle: quads from r = R - h to R, half thickness t/2.
  {
    const DrumGeometry& d = m.header.drum;
    auto bp = vtkSmartPointer<vtkPoints>::New();
    auto polys = vtkSmartPointer<vtkCellArray>::New();
    const double zf = d.depth_m + 0.005;
    for (int k = 0; k < d.baffle_count; ++k) {
      const double phi = f.drum_angle_rad + 2 * M_PI * k / d.baffle_count;
      const double c = std::cos(phi), s = std::sin(phi), half = d.baffle_thickness_m / 2;
      const double a0 = d.inner_radius_m - d.baffle_height_m, a1 = d.inner_radius_m;
      const vtkIdType base = bp->GetNumberOfPoints();
      for (auto [a, b] : {std::pair{a0, -half}, std::pair{a1, -half}, std::pair{a1, half}, std::pair{a0, half}})
        bp->InsertNextPoint(a * c - b * s, a * s + b * c, zf);
      const vtkIdType quad[4] = {base, base + 1, base + 2, base + 3};
      polys->InsertNextCell(4, quad);
    }
    m.baffles->Initialize();
    m.baffles->SetPoints(bp);
    m.baffles->SetPolys(polys);
    m.baffles->Modified();
  }
  char text[64];
  std::snprintf(text, sizeof text, "t = %.2f s", f.time_s);
  m.stamp->SetInput(text);
  m.image = m.context->capture();
  return m.image;
}

} // namespace tumble
