#include "parallel/bisection.h"

#include <algorithm>
#include <stdexcept>

namespace tumble {

Bisection Bisection::of(std::vector<Vec3> points, int parts) {
  Bisection b;
  b.parts_ = std::max(1, parts);
  b.build(points, 0, points.size(), 0, b.parts_);
  return b;
}

// Splits points [begin, end) among parts [first_part, first_part + parts): the longest extent
// is cut at the count that gives the lower side floor(parts/2) parts' share of the beads.
int Bisection::build(std::vector<Vec3>& points, std::size_t begin, std::size_t end, int first_part, int parts) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  if (parts == 1) {
    nodes_[index].part = first_part;
    return index;
  }
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (std::size_t i = begin; i < end; ++i) lo = lo.cwiseMin(points[i]), hi = hi.cwiseMax(points[i]);
  int axis = 0;
  if (end > begin)
    for (int a = 1; a < 3; ++a)
      if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
  const int left_parts = parts / 2;
  const std::size_t mid = begin + (end - begin) * static_cast<std::size_t>(left_parts) / static_cast<std::size_t>(parts);
  double at = 0;
  if (end > begin) {
    auto less = [axis](const Vec3& a, const Vec3& b) { return a[axis] < b[axis]; };
    std::nth_element(points.begin() + static_cast<std::ptrdiff_t>(begin), points.begin() + static_cast<std::ptrdiff_t>(mid),
                     points.begin() + static_cast<std::ptrdiff_t>(end), less);
    at = mid < end ? points[mid][axis] : hi[axis];
  }
  const int left = build(points, begin, mid, first_part, left_parts);
  const int right = build(points, mid, end, first_part + left_parts, parts - left_parts);
  nodes_[index].axis = axis, nodes_[index].at = at, nodes_[index].left = left, nodes_[index].right = right;
  return index;
}

int Bisection::owner(const Vec3& x) const {
  int k = 0;
  while (nodes_[k].part < 0) k = x[nodes_[k].axis] < nodes_[k].at ? nodes_[k].left : nodes_[k].right;
  return nodes_[k].part;
}

Box Bisection::box(int part) const {
  Box b{Vec3::Constant(-1e30), Vec3::Constant(1e30)};
  int k = 0;
  while (nodes_[k].part < 0) {
    const Node& n = nodes_[k];
    // The part is on the left when it is below the right subtree's first part.
    int first_right = n.right;
    while (nodes_[first_right].part < 0) first_right = nodes_[first_right].left;
    if (part < nodes_[first_right].part) b.hi[n.axis] = std::min(b.hi[n.axis], n.at), k = n.left;
    else b.lo[n.axis] = std::max(b.lo[n.axis], n.at), k = n.right;
  }
  return b;
}

std::vector<double> Bisection::flat() const {
  std::vector<double> v{static_cast<double>(parts_), static_cast<double>(nodes_.size())};
  for (const Node& n : nodes_) v.insert(v.end(), {double(n.axis), n.at, double(n.left), double(n.right), double(n.part)});
  return v;
}

Bisection Bisection::from_flat(const std::vector<double>& v, std::size_t& at) {
  auto next = [&] {
    if (at >= v.size()) throw std::runtime_error("the decomposition's saved cuts are cut short");
    return v[at++];
  };
  Bisection b;
  b.parts_ = static_cast<int>(next());
  const auto count = static_cast<std::size_t>(next());
  b.nodes_.resize(count);
  for (Node& n : b.nodes_) {
    n.axis = static_cast<int>(next()), n.at = next(), n.left = static_cast<int>(next());
    n.right = static_cast<int>(next()), n.part = static_cast<int>(next());
  }
  return b;
}

} // namespace tumble
