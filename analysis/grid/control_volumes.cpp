#include "grid/control_volumes.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/safe_files.h"
#include "selection/common_parse.h"

namespace tumble {
namespace {
constexpr double two_pi = 6.28318530717958647692;

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, sep);) out.push_back(trim(part));
  return out;
}

[[noreturn]] void bad(const std::string& spec, const std::string& why) {
  throw InputError("--grid " + spec + ": " + why);
}
} // namespace

ControlVolumes ControlVolumes::parse(const std::string& spec, const std::string& frame, const std::string& box,
                                     const DrumGeometry& drum) {
  ControlVolumes g;
  g.drum_radius_ = drum.inner_radius_m;
  if (frame == "drum") g.drum_frame_ = true;
  else if (frame != "lab") throw InputError("--grid-frame " + frame + ": expected lab or drum");
  const auto colon = spec.find(':');
  if (colon == std::string::npos) bad(spec, "expected KIND:PARAMETERS (cartesian:20x20, cylindrical:6x12, cells:FILE)");
  const std::string kind = spec.substr(0, colon), params = spec.substr(colon + 1);
  const double r = drum.inner_radius_m;
  g.lo_[0] = g.lo_[1] = -r, g.hi_[0] = g.hi_[1] = r, g.lo_[2] = 0, g.hi_[2] = drum.depth_m;
  if (kind == "cells") {
    g.kind_ = Kind::cells;
    g.read_cell_file(spec, params, drum);
  } else if (kind == "cartesian" || kind == "cylindrical") {
    g.kind_ = kind == "cartesian" ? Kind::cartesian : Kind::cylindrical;
    const auto parts = split(params, 'x');
    if (parts.size() < 1 || parts.size() > 3) bad(spec, "expected 1 to 3 values separated by 'x'");
    if (params.empty() || params.front() == 'x' || params.back() == 'x' || params.find("xx") != std::string::npos)
      bad(spec, "a value between the 'x's is missing");
    if (!box.empty()) g.set_box(box, drum);
    if (g.kind_ == Kind::cylindrical) g.lo_[0] = 0, g.hi_[0] = r, g.lo_[1] = 0, g.hi_[1] = two_pi;
    g.three_d_ = parts.size() == 3; // one size: square cells; one count: n x n
    g.set_axis_cells(spec, parts);
    const double total = static_cast<double>(g.n_[0]) * g.n_[1] * (g.three_d_ ? g.n_[2] : 1);
    if (total > 1e7) bad(spec, "makes " + std::to_string(static_cast<long long>(total)) + " cells; at most 10 million");
    g.describe_regular_grid(kind);
  } else {
    bad(spec, "unknown grid kind '" + kind + "' (cartesian, cylindrical, cells)");
  }
  g.description_ += std::string(", ") + (g.drum_frame_ ? "turning with the drum" : "lab frame");
  g.mark_counted_cells(spec, drum);
  return g;
}

// A cell file: one cell a line, 'box X0 X1 Y0 Y1 [Z0 Z1]' or 'sector R0 R1 THETA0 THETA1 [Z0 Z1]'
// (degrees), '#' starting a comment.
void ControlVolumes::read_cell_file(const std::string& spec, const std::string& file, const DrumGeometry& drum) {
  std::string text;
  try {
    text = read_regular_file(file, "cell file", 16u << 20); // never a FIFO, at most 16 MiB
  } catch (const InputError& e) {
    bad(spec, e.what());
  }
  std::istringstream in(text);
  std::string line;
  for (int ln = 1; std::getline(in, line); ++ln) {
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::string what;
    ls >> what;
    std::vector<double> v;
    for (double x; ls >> x;) v.push_back(x);
    const std::string where = file + ":" + std::to_string(ln) + ": ";
    if (!ls.eof()) bad(spec, where + "not a number");
    if ((what != "box" && what != "sector") || (v.size() != 4 && v.size() != 6))
      bad(spec, where + "expected 'box X0 X1 Y0 Y1 [Z0 Z1]' or 'sector R0 R1 THETA0 THETA1 [Z0 Z1]'");
    CellShape c{what == "sector", v[0], v[1], v[2], v[3], v.size() == 6 ? v[4] : 0.0, v.size() == 6 ? v[5] : drum.depth_m};
    if (c.sector) c.b0 *= M_PI / 180, c.b1 *= M_PI / 180;
    if (!(c.a1 > c.a0) || !(c.b1 > c.b0) || !(c.z1 > c.z0)) bad(spec, where + "each range must have its upper bound above its lower bound");
    cells_.push_back(c);
  }
  if (cells_.empty()) bad(spec, "the cell file lists no cell");
  description_ = "cells from " + file + " (" + std::to_string(cells_.size()) + " cells)";
}

// --grid-box X0:X1,Y0:Y1[,Z0:Z1]: a cartesian grid's extent, within reach of the drum.
void ControlVolumes::set_box(const std::string& box, const DrumGeometry& drum) {
  if (kind_ != Kind::cartesian) throw InputError("--grid-box: only for cartesian grids (use cells:FILE for sectors)");
  const double r = drum.inner_radius_m;
  const auto ranges = split(box, ',');
  if (ranges.size() != 2 && ranges.size() != 3) throw InputError("--grid-box " + box + ": expected X0:X1,Y0:Y1[,Z0:Z1]");
  for (std::size_t a = 0; a < ranges.size(); ++a) {
    const auto ab = split(ranges[a], ':');
    std::optional<double> lo, hi;
    if (ab.size() == 2) lo = parse_quantity(ab[0], "length"), hi = parse_quantity(ab[1], "length");
    if (!lo || !hi || !(*hi > *lo)) throw InputError("--grid-box " + box + ": '" + ranges[a] + "' is not LOW:HIGH with HIGH > LOW");
    // Cells whose centre lies outside the drum never count: a box far beyond it is a mistake.
    const double reach = a < 2 ? 2 * r : 2 * drum.depth_m, mid = a < 2 ? 0.0 : drum.depth_m / 2;
    if (*lo < mid - reach || *hi > mid + reach)
      throw InputError("--grid-box " + box + ": '" + ranges[a] + "' reaches far beyond the drum (radius " + std::to_string(r) +
                       " m, depth " + std::to_string(drum.depth_m) + " m)");
    lo_[a] = *lo, hi_[a] = *hi;
  }
}

// Each axis: a whole cell count, or a cell size with its unit (a bare number is a count, and must
// be whole: 5.5 is no count); one value serves every axis.
void ControlVolumes::set_axis_cells(const std::string& spec, const std::vector<std::string>& parts) {
  for (std::size_t a = 0; a < (three_d_ ? 3u : 2u); ++a) {
    const std::string& p = parts[std::min(a, parts.size() - 1)];
    if (auto n = parse_integer(p)) {
      if (*n < 1 || *n > 100000) bad(spec, "cell count '" + p + "' must be in 1..100000");
      n_[a] = static_cast<int>(*n);
      continue;
    }
    const bool angular = kind_ == Kind::cylindrical && a == 1;
    const bool has_unit = std::any_of(p.begin(), p.end(), [](char ch) { return std::isalpha(static_cast<unsigned char>(ch)) && ch != 'e' && ch != 'E'; });
    const auto size = has_unit ? parse_quantity(p, angular ? "angle" : "length") : std::nullopt;
    if (!size || !(*size > 0) || !std::isfinite(*size))
      bad(spec, "'" + p + "' is neither a whole cell count nor a cell size with its unit" + (angular ? " (e.g. 30deg)" : " (e.g. 10mm)"));
    const double count = (hi_[a] - lo_[a]) / *size;
    if (!(count <= 100000)) bad(spec, "cell size '" + p + "' makes more than 100000 cells along an axis");
    if (!(count >= 0.5)) bad(spec, "cell size '" + p + "' is larger than the grid's extent along that axis");
    n_[a] = std::max(1, static_cast<int>(std::lround(count)));
  }
}

void ControlVolumes::describe_regular_grid(const std::string& kind) {
  std::ostringstream d;
  d << kind << " " << n_[0] << " x " << n_[1];
  if (three_d_) d << " x " << n_[2];
  if (kind_ == Kind::cartesian) d << " cells over x [" << lo_[0] << ", " << hi_[0] << "] m, y [" << lo_[1] << ", " << hi_[1] << "] m";
  else d << " cells over r [0, " << drum_radius_ << "] m, theta [0, 360) deg";
  d << (three_d_ ? ", z [" : ", spanning z [") << lo_[2] << ", " << hi_[2] << "] m";
  description_ = d.str();
}

// A cell counts when its centre lies inside the drum.
void ControlVolumes::mark_counted_cells(const std::string& spec, const DrumGeometry& drum) {
  const double r = drum.inner_radius_m;
  const std::size_t cells = kind_ == Kind::cells ? cells_.size() : static_cast<std::size_t>(n_[0]) * n_[1] * (three_d_ ? n_[2] : 1);
  if (cells > 50'000'000) bad(spec, "too many cells");
  counted_.assign(cells, 1);
  for (std::size_t c = 0; c < cells; ++c) {
    const CellShape s = shape(c);
    double cx, cy;
    if (s.sector) {
      const double rm = 0.5 * (s.a0 + s.a1), tm = 0.5 * (s.b0 + s.b1);
      cx = rm * std::cos(tm), cy = rm * std::sin(tm);
    } else {
      cx = 0.5 * (s.a0 + s.a1), cy = 0.5 * (s.b0 + s.b1);
    }
    const double cz = 0.5 * (s.z0 + s.z1);
    if (cx * cx + cy * cy > r * r || cz < 0 || cz > drum.depth_m) counted_[c] = 0; // outside the drum
  }
}

bool ControlVolumes::cross_section() const {
  if (kind_ != Kind::cells) return !three_d_;
  for (const auto& c : cells_)
    if (c.z0 > lo_[2] || c.z1 < hi_[2]) return false;
  return true;
}

CellShape ControlVolumes::shape(std::size_t cell) const {
  if (kind_ == Kind::cells) return cells_[cell];
  const int nxy = n_[0] * n_[1];
  const int iz = static_cast<int>(cell) / nxy, iy = (static_cast<int>(cell) % nxy) / n_[0], ix = static_cast<int>(cell) % n_[0];
  const double w0 = (hi_[0] - lo_[0]) / n_[0], w1 = (hi_[1] - lo_[1]) / n_[1], w2 = (hi_[2] - lo_[2]) / (three_d_ ? n_[2] : 1);
  return {kind_ == Kind::cylindrical, lo_[0] + ix * w0, lo_[0] + (ix + 1) * w0, lo_[1] + iy * w1, lo_[1] + (iy + 1) * w1,
          lo_[2] + iz * w2, lo_[2] + (iz + 1) * w2};
}

namespace {
// Index of v in n half-open bins over [lo, hi], the last bin closed; -1 outside.
inline int bin(double v, double lo, double hi, int n) {
  if (!(v >= lo && v <= hi)) return -1;
  const int i = static_cast<int>((v - lo) / (hi - lo) * n);
  return i >= n ? n - 1 : i;
}
} // namespace

int ControlVolumes::cell_of(double x, double y, double z, double cos_theta, double sin_theta) const {
  if (drum_frame_) { // coordinates turning with the drum: rotate by -theta
    const double xr = x * cos_theta + y * sin_theta, yr = -x * sin_theta + y * cos_theta;
    x = xr, y = yr;
  }
  int cell = -1;
  if (kind_ == Kind::cells) {
    const double rr = std::sqrt(x * x + y * y);
    double th = std::atan2(y, x);
    if (th < 0) th += two_pi;
    for (std::size_t c = 0; c < cells_.size(); ++c) {
      const CellShape& s = cells_[c];
      if (z < s.z0 || z >= s.z1) continue;
      const bool in = s.sector ? (rr >= s.a0 && rr < s.a1 && th >= s.b0 && th < s.b1)
                               : (x >= s.a0 && x < s.a1 && y >= s.b0 && y < s.b1);
      if (in) {
        cell = static_cast<int>(c);
        break;
      }
    }
  } else {
    double a = x, b = y;
    if (kind_ == Kind::cylindrical) {
      a = std::sqrt(x * x + y * y);
      b = std::atan2(y, x);
      if (b < 0) b += two_pi;
      if (b >= two_pi) b = 0;
    }
    const int i0 = bin(a, lo_[0], hi_[0], n_[0]);
    const int i1 = bin(b, lo_[1], hi_[1], n_[1]);
    const int i2 = three_d_ ? bin(z, lo_[2], hi_[2], n_[2]) : (z >= lo_[2] && z <= hi_[2] ? 0 : -1);
    if (i0 < 0 || i1 < 0 || i2 < 0) return -1;
    cell = (i2 * n_[1] + i1) * n_[0] + i0;
  }
  if (cell >= 0 && !counted_[static_cast<std::size_t>(cell)]) return -1;
  return cell;
}

} // namespace tumble
