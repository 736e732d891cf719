#pragma once
// Recursive coordinate bisection (Berger & Bokhari 1987; LAMMPS's `balance rcb`, Zoltan's RCB):
// the bed's bounding region is cut across its longest extent at the bead count that gives each
// side its share of the parts, and each side again, until there is one part per rank. Every
// rank computes the same cuts from the same sample of bead positions, so the cuts are never sent.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/vec3.h"

namespace tumble {

// An axis-aligned box; the outer sides of the outer parts reach out to +-1e30 m.
struct Box {
  Vec3 lo, hi;
  // The squared distance from a point to the box (0 inside).
  double distance2(const Vec3& p) const {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = p[a] < lo[a] ? lo[a] - p[a] : (p[a] > hi[a] ? p[a] - hi[a] : 0.0);
      d2 += d * d;
    }
    return d2;
  }
  // Whether two boxes come within `reach` of each other.
  bool within(const Box& o, double reach) const {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = std::max({0.0, lo[a] - o.hi[a], o.lo[a] - hi[a]});
      d2 += d * d;
    }
    return d2 < reach * reach;
  }
};

class Bisection {
public:
  Bisection() = default;
  // Cuts for `parts` parts from these points (the order does not matter, only the set).
  static Bisection of(std::vector<Vec3> points, int parts);
  int parts() const { return parts_; }
  bool empty() const { return nodes_.empty(); }
  int owner(const Vec3& x) const; // the part whose box holds x
  Box box(int part) const;
  // Flat form for checkpoints: parts, then per node axis, at, left, right, part.
  std::vector<double> flat() const;
  static Bisection from_flat(const std::vector<double>& v, std::size_t& at);

private:
  struct Node {
    int axis = 0;
    double at = 0;          // x[axis] < at: left
    int left = -1, right = -1;
    int part = -1;          // a leaf's part, else -1
  };
  int build(std::vector<Vec3>& points, std::size_t begin, std::size_t end, int first_part, int parts);
  std::vector<Node> nodes_;
  int parts_ = 0;
};

} // namespace tumble
