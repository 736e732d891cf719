#include "graphics/drum_outline.h"

#include <cmath>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

namespace tumble {

vtkSmartPointer<vtkActor> drum_circle_actor(double radius, double z, double line_width) {
  auto pts = vtkSmartPointer<vtkPoints>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  const int sides = 360;
  lines->InsertNextCell(sides + 1);
  for (int k = 0; k <= sides; ++k) {
    const double a = 2 * M_PI * k / sides;
    if (k < sides) pts->InsertNextPoint(radius * std::cos(a), radius * std::sin(a), z);
    lines->InsertCellPoint(k % sides);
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
