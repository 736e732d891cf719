#include "profiles/radial_profile.h"

#include <cmath>
#include <limits>

namespace tumble {

RadialProfile::RadialProfile(double bin_m, double max_distance_m, std::size_t populations) : bin_(bin_m) {
  const auto n = static_cast<std::size_t>(std::ceil(max_distance_m / bin_m));
  beads_.assign(n, 0.0);
  temperature_sum_.assign(n, 0.0);
  pop_beads_.assign(populations, std::vector<double>(n, 0.0));
  pop_temperature_sum_.assign(populations, std::vector<double>(n, 0.0));
}

void RadialProfile::clear() {
  frames_ = 0;
  for (auto* v : {&beads_, &temperature_sum_}) std::fill(v->begin(), v->end(), 0.0);
  for (auto* vs : {&pop_beads_, &pop_temperature_sum_})
    for (auto& v : *vs) std::fill(v.begin(), v.end(), 0.0);
}

void RadialProfile::add_frame(const std::vector<float>& xyz, const std::vector<float>& t,
                              const std::vector<std::vector<char>>& member) {
  const std::size_t n = t.size();
  if (n == 0) return;
  double cx = 0, cy = 0;
  for (std::size_t i = 0; i < n; ++i) cx += xyz[3 * i], cy += xyz[3 * i + 1];
  cx /= static_cast<double>(n), cy /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = std::hypot(xyz[3 * i] - cx, xyz[3 * i + 1] - cy);
    const auto bin = static_cast<std::size_t>(r / bin_);
    if (bin >= beads_.size()) continue; // beyond the drum's diameter: cannot happen in a drum
    beads_[bin] += 1, temperature_sum_[bin] += t[i];
    for (std::size_t p = 0; p < member.size(); ++p)
      if (member[p][i]) pop_beads_[p][bin] += 1, pop_temperature_sum_[p][bin] += t[i];
  }
  ++frames_;
}

double RadialProfile::beads_per_frame(std::size_t bin) const {
  return frames_ ? beads_[bin] / static_cast<double>(frames_) : 0.0;
}
double RadialProfile::fraction(std::size_t pop, std::size_t bin) const {
  return beads_[bin] > 0 ? pop_beads_[pop][bin] / beads_[bin] : std::numeric_limits<double>::quiet_NaN();
}
double RadialProfile::mean_temperature_k(std::size_t bin) const {
  return beads_[bin] > 0 ? temperature_sum_[bin] / beads_[bin] : std::numeric_limits<double>::quiet_NaN();
}
double RadialProfile::mean_temperature_k(std::size_t pop, std::size_t bin) const {
  return pop_beads_[pop][bin] > 0 ? pop_temperature_sum_[pop][bin] / pop_beads_[pop][bin]
                                  : std::numeric_limits<double>::quiet_NaN();
}

} // namespace tumble
