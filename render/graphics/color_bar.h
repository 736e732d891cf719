#pragma once
// The color scale both pictures share (the drum scene's temperature, the field maps): a color
// map of common/colormaps.h as a 256-entry VTK lookup table, and its bar with a title and six
// labels in dark text.
#include <string>

#include <vtkSmartPointer.h>

#include "common/colormaps.h"

class vtkLookupTable;
class vtkScalarBarActor;

namespace tumble {

vtkSmartPointer<vtkLookupTable> colormap_lookup_table(Colormap map, double lo, double hi);

// Where the bar sits in its renderer's viewport (normalised), its fonts and its label format.
struct ColorBarLayout {
  double x, y, width, height;
  int title_font, label_font;
  const char* label_format;
};
vtkSmartPointer<vtkScalarBarActor> color_bar(vtkLookupTable* table, const std::string& title, const ColorBarLayout& layout);

} // namespace tumble
