#pragma once
// Radial segregation profile (the paper's "small beads in the core" picture): in the drum's
// cross-section, each bead's distance from the bed's centroid,
//   r_i = |(x_i, y_i) - (x_c, y_c)|,   (x_c, y_c) = the mean of the beads' (x, y) in that frame,
// binned by `bin_m`; per bin the number fraction of each population and the mean temperature,
// pooled over the frames added (a time window) or for one frame.
#include <cstddef>
#include <vector>

namespace tumble {

class RadialProfile {
public:
  RadialProfile(double bin_m, double max_distance_m, std::size_t populations);
  // One frame: positions xyz (3N, m), temperatures (N, K), membership per population and bead.
  void add_frame(const std::vector<float>& xyz, const std::vector<float>& temperature_k,
                 const std::vector<std::vector<char>>& member);
  void clear();

  std::size_t bins() const { return beads_.size(); }
  double bin_m() const { return bin_; }
  std::size_t frames() const { return frames_; }
  double beads_per_frame(std::size_t bin) const;       // mean count in the bin
  double fraction(std::size_t pop, std::size_t bin) const; // pooled n_pop / n; NaN for an empty bin
  double mean_temperature_k(std::size_t bin) const;
  double mean_temperature_k(std::size_t pop, std::size_t bin) const;

private:
  double bin_;
  std::size_t frames_ = 0;
  std::vector<double> beads_, temperature_sum_;
  std::vector<std::vector<double>> pop_beads_, pop_temperature_sum_;
};

} // namespace tumble
