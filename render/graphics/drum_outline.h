#pragma once
// The drum's inner circle as both pictures draw it (the drum scene, the field maps): a closed
// polyline of 360 sides at height z, dark and unlit.
#include <vtkSmartPointer.h>

class vtkActor;

namespace tumble {

vtkSmartPointer<vtkActor> drum_circle_actor(double radius, double z, double line_width = 3);

} // namespace tumble
