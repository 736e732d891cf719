#pragma once
// The drum's inner circle as both pictures draw it (the drum scene, the field maps): a closed
// polyline of 360 sides at height z, dark and unlit; with baffles, each as a radial line of its
// height at angle 2 pi k / count (the drum at angle 0: the field maps turning with the drum).
#include <vtkSmartPointer.h>

class vtkActor;

namespace tumble {

vtkSmartPointer<vtkActor> drum_circle_actor(double radius, double z, double line_width = 3, int baffle_count = 0,
                                            double baffle_height = 0);

} // namespace tumble
