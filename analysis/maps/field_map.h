#pragma once
// Field maps: per control-volume cell (the same grids as the indices), the number fraction
// C'_i of each population and the mean temperature, pooled over the frames added (a time window;
// the drum turns steadily, so the window's mean is the field the MSI summarises):
//   C'_i(cell) = sum_frames n_i(cell) / sum_frames n(cell),   T(cell) = sum T / sum n.
// A cell holding fewer than `min_beads` beads per frame on average has no value (NaN).
#include <cstddef>
#include <vector>

namespace tumble {

class FieldMap {
public:
  FieldMap(std::size_t cells, std::size_t populations, std::size_t min_beads);
  // One frame: each bead's cell (-1: none), temperatures (K), membership per population.
  void add_frame(const std::vector<int>& cell_of_bead, const std::vector<float>& temperature_k,
                 const std::vector<std::vector<char>>& member);

  std::size_t cells() const { return beads_.size(); }
  std::size_t frames() const { return frames_; }
  double beads_per_frame(std::size_t cell) const;
  bool has_value(std::size_t cell) const;
  double fraction(std::size_t pop, std::size_t cell) const;
  double mean_temperature_k(std::size_t cell) const;

private:
  std::size_t min_beads_, frames_ = 0;
  std::vector<double> beads_, temperature_sum_;
  std::vector<std::vector<double>> pop_beads_;
};

} // namespace tumble
