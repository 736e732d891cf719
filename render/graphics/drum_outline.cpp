#include "graphics/drum_outline.h"

#include <cmath>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

namespace tumble {

vtkSmartPointer<vtkActor> drum_circle_actor(double radius, double z, double line_width, int baffle_count,
                                            double baffle_height) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  const int sides = 360;
  lines->InsertNextCell(sides + 1);
  for (int k = 0; k <= sides; ++k) {
    const double a = 2 * M_PI * k / sides;
    if (k < sides) pts->InsertNextPoint(radius * std::cos(a), radius * std::sin(a), z);
    lines->InsertCellPoint(k % sides);
  }
  for (int k = 0; k < baffle_count; ++k) {
    const double t = 2 * M_PI * k / baffle_count, inner = radius - baffle_height;
    const vtkIdType segment[2] = {pts->InsertNextPoint(radius * std::cos(t), radius * std::sin(t), z),
                                  pts->InsertNextPoint(inner * std::cos(t), inner * std::sin(t), z)};
    lines->InsertNextCell(2, segment);
  }
  auto circle = vtkSmartPointer<vtkPolyData>::New();
  circle->SetPoints(pts);
  circle->SetLines(lines);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(circle);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(0.1, 0.1, 0.1);
  actor->GetProperty()->SetLineWidth(static_cast<float>(line_width));
  actor->GetProperty()->LightingOff();
  return actor;
}

} // namespace tumble
