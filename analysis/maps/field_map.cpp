#include "maps/field_map.h"

#include <limits>

namespace tumble {

FieldMap::FieldMap(std::size_t cells, std::size_t populations, std::size_t min_beads)
    : min_beads_(min_beads), beads_(cells, 0.0), temperature_sum_(cells, 0.0),
      pop_beads_(populations, std::vector<double>(cells, 0.0)) {}

void FieldMap::add_frame(const std::vector<int>& cell, const std::vector<float>& t,
                         const std::vector<std::vector<char>>& member) {
  for (std::size_t i = 0; i < cell.size(); ++i) {
    if (cell[i] < 0) continue;
    const auto k = static_cast<std::size_t>(cell[i]);
    beads_[k] += 1, temperature_sum_[k] += t[i];
    for (std::size_t p = 0; p < member.size(); ++p)
      if (member[p][i]) pop_beads_[p][k] += 1;
  }
  ++frames_;
}

double FieldMap::beads_per_frame(std::size_t cell) const {
  return frames_ ? beads_[cell] / static_cast<double>(frames_) : 0.0;
}
bool FieldMap::has_value(std::size_t cell) const {
  return frames_ > 0 && beads_[cell] >= static_cast<double>(min_beads_) * static_cast<double>(frames_);
}
double FieldMap::fraction(std::size_t pop, std::size_t cell) const {
  return has_value(cell) ? pop_beads_[pop][cell] / beads_[cell] : std::numeric_limits<double>::quiet_NaN();
}
double FieldMap::mean_temperature_k(std::size_t cell) const {
  return has_value(cell) ? temperature_sum_[cell] / beads_[cell] : std::numeric_limits<double>::quiet_NaN();
}

} // namespace tumble
