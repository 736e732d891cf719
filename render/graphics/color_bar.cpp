#include "graphics/color_bar.h"

#include <vtkLookupTable.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>

namespace tumble {

vtkSmartPointer<vtkLookupTable> colormap_lookup_table(Colormap map, double lo, double hi) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetTableRange(lo, hi);
  lut->SetNumberOfTableValues(256);
  for (int i = 0; i < 256; ++i) {
    const auto c = colormap_rgb(map, i / 255.0);
    lut->SetTableValue(i, c[0], c[1], c[2], 1.0);
  }
  return lut;
}

vtkSmartPointer<vtkScalarBarActor> color_bar(vtkLookupTable* table, const std::string& title, const ColorBarLayout& l) {
  auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
  bar->SetLookupTable(table);
  bar->SetTitle(title.c_str());
  bar->SetNumberOfLabels(6);
  bar->SetLabelFormat(l.label_format);
  bar->SetPosition(l.x, l.y);
  bar->SetWidth(l.width);
  bar->SetHeight(l.height);
  bar->UnconstrainedFontSizeOn();
  bar->GetTitleTextProperty()->SetFontSize(l.title_font);
  bar->GetLabelTextProperty()->SetFontSize(l.label_font);
  bar->GetTitleTextProperty()->SetColor(0.05, 0.05, 0.05);
  bar->GetLabelTextProperty()->SetColor(0.05, 0.05, 0.05);
  return bar;
}

} // namespace tumble
