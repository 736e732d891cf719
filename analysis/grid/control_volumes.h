#pragma once
// Control volumes for the mixing index (MercuryDPM's split: which cells x which beads x what).
// A bead belongs to the cell holding its centre (half-open cells, the grid's far edge closed);
// cells whose centre lies outside the drum never count.
//
//   cartesian:NXxNY            cross-section cells spanning the depth
//   cartesian:NXxNYxNZ         3-D cells
//   cartesian:10mm             square cross-section cells of that size (10mmx5mm, 10mmx10mmx14mm)
//   cylindrical:NRxNT[xNZ]     annular sectors about the axis (r in [0, R], theta in [0, 360 deg))
//   cylindrical:10mmx30deg     the same by sizes
//   cells:FILE                 explicit cells: lines "box X0 X1 Y0 Y1 [Z0 Z1]" (m) and
//                              "sector R0 R1 THETA0 THETA1 [Z0 Z1]" (m, degrees); '#' comments
// Over the drum's bounding box unless a box is given; in the lab frame or turning with the drum.
#include <string>
#include <vector>

#include "log/log_types.h"

namespace tumble {

struct CellShape {
  bool sector = false; // box: [a0,a1] x [b0,b1] = x, y; sector: r, theta (radians)
  double a0, a1, b0, b1, z0, z1;
};

class ControlVolumes {
public:
  // Throws InputError naming the option on a bad spec.
  static ControlVolumes parse(const std::string& spec, const std::string& frame, const std::string& box,
                              const DrumGeometry& drum);

  std::size_t cell_count() const { return counted_.size(); }
  // The cell of a bead centre (lab coordinates) at drum angle theta, or -1.
  int cell_of(double x, double y, double z, double cos_theta, double sin_theta) const;
  bool drum_frame() const { return drum_frame_; }
  const std::string& description() const { return description_; }
  CellShape shape(std::size_t cell) const;
  // Whether the cell's centre lies in the drum (only those cells count).
  bool counted(std::size_t cell) const { return counted_[cell] != 0; }
  // Whether every cell spans the drum's whole depth (a map of the cross-section can show them).
  bool cross_section() const;

private:
  enum class Kind { cartesian, cylindrical, cells };
  Kind kind_ = Kind::cartesian;
  int n_[3] = {1, 1, 1};
  double lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0};
  bool three_d_ = false, drum_frame_ = false;
  std::vector<CellShape> cells_;  // explicit cells
  std::vector<char> counted_;     // per cell: inside the drum
  std::string description_;
  double drum_radius_ = 0;

  // The pieces of parse(): cells:FILE; a regular grid's --grid-box, its counts or sizes per axis,
  // its description; which cells count (their centre inside the drum).
  void read_cell_file(const std::string& spec, const std::string& file, const DrumGeometry& drum);
  void set_box(const std::string& box, const DrumGeometry& drum);
  void set_axis_cells(const std::string& spec, const std::vector<std::string>& parts);
  void describe_regular_grid(const std::string& kind);
  void mark_counted_cells(const std::string& spec, const DrumGeometry& drum);
};

} // namespace tumble
