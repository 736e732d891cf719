// The line charts (render/graphics/figure.*): the offset a panel's y values are drawn relative to,
// and a line drawn through values that barely move (a bed warmed by 0.01 K from 25 C), which VTK
// 9.1's charts drew nowhere before the offset.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include "graphics/figure.h"
#include "support/temp_dir.h"

using namespace tumble;

namespace {
// Pixels of the palette's first color (31, 119, 180), give or take antialiasing.
std::size_t first_color_pixels(const std::string& png) {
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png.c_str());
  reader->Update();
  vtkImageData* img = reader->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  const int channels = img->GetNumberOfScalarComponents();
  const auto* p = static_cast<const unsigned char*>(img->GetScalarPointer());
  std::size_t n = 0;
  for (long i = 0; i < static_cast<long>(dims[0]) * dims[1]; ++i) {
    const unsigned char* c = p + i * channels;
    if (std::abs(c[0] - 31) < 12 && std::abs(c[1] - 119) < 12 && std::abs(c[2] - 180) < 12)
      ++n;
  }
  return n;
}

std::size_t line_pixels(double offset, double span) {
  test::TempDir dir;
  Series s{"s", {}, {}, false, 0};
  for (int i = 0; i < 10; ++i)
    s.x.push_back(i), s.y.push_back(offset + span * i / 9.0);
  const std::string png = dir.file("f.png");
  write_figure(png, {Panel{"t", "x", "y", {s}}}, 600, 300);
  return first_color_pixels(png);
}
} // namespace

TEST_CASE("figure: a panel's y values are drawn relative to a round offset when they span under 1 "
          "% of their magnitude") {
  CHECK(axis_offset(0.0, 0.01) == 0.0);
  CHECK(axis_offset(25.0, 25.5) == 0.0); // 2 %: drawn as they are
  CHECK(axis_offset(25.0, 25.013) == Approx(25.0));
  CHECK(axis_offset(25.004, 25.013) == Approx(25.0));
  CHECK(axis_offset(2500.3, 2501.2) == Approx(2500.0));
  CHECK(axis_offset(24.9999939, 25.16) == Approx(25.0)); // the nearest round number, not 24
  CHECK(axis_offset(-25.013, -25.0) == Approx(-25.0));
  CHECK(axis_offset(7.0, 7.0) == Approx(7.0)); // a flat line
  CHECK(std::abs(axis_offset(298.15 + 1e-9, 298.15 + 2e-9) - 298.15) < 2e-9);
}

TEST_CASE("figure: a line through values 0.04 % apart is drawn, as one 100 % apart is") {
  const std::size_t wide = line_pixels(0.0, 1.0);
  REQUIRE(wide > 200); // the legend's sample alone is ~60 pixels
  CHECK(line_pixels(25.0, 0.01) > wide / 2);
  CHECK(line_pixels(2500.0, 1.0) > wide / 2);
}
