#include "indices/segregation_indices.h"

#include <cmath>
#include <limits>

namespace tumble {

MixingIndex mixing_index(const std::vector<std::size_t>& pop, const std::vector<std::size_t>& beads,
                         double bed_fraction, std::size_t min_beads) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double sum2 = 0, inv = 0, total = 0;
  std::size_t used = 0, least = std::numeric_limits<std::size_t>::max();
  for (std::size_t c = 0; c < beads.size(); ++c) {
    if (beads[c] == 0 || beads[c] < min_beads) continue;
    const double n = static_cast<double>(beads[c]);
    const double d = static_cast<double>(pop[c]) / n - bed_fraction;
    sum2 += d * d;
    inv += 1 / n;
    total += n;
    ++used;
    least = std::min(least, beads[c]);
  }
  if (used < 2) return {nan, nan, used, used ? total : nan, used ? least : 0};
  const double u = static_cast<double>(used);
  return {std::sqrt(sum2 / (u - 1)), std::sqrt(bed_fraction * (1 - bed_fraction) * inv / u), used, total / u, least};
}

Spread spread(const std::vector<double>& v) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if (v.empty()) return {nan, nan};
  double s = 0;
  for (double x : v) s += x;
  const double mean = s / static_cast<double>(v.size());
  if (v.size() < 2) return {mean, nan};
  double s2 = 0;
  for (double x : v) s2 += (x - mean) * (x - mean);
  return {mean, std::sqrt(s2 / static_cast<double>(v.size() - 1))};
}

double tsi_population(const std::vector<double>& v, double reference) {
  if (v.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double s2 = 0;
  for (double x : v) s2 += (x - reference) * (x - reference);
  return std::sqrt(s2 / static_cast<double>(v.size() - 1));
}

VarianceSplit variance_split(const std::vector<std::vector<double>>& pops) {
  double n = 0, sum = 0;
  for (const auto& p : pops)
    for (double x : p) sum += x, n += 1;
  if (n == 0) return {0, 0, 0};
  const double mean = sum / n;
  double total = 0, within = 0, between = 0;
  for (const auto& p : pops) {
    if (p.empty()) continue;
    double s = 0;
    for (double x : p) s += x;
    const double m = s / static_cast<double>(p.size());
    double v = 0;
    for (double x : p) v += (x - m) * (x - m), total += (x - mean) * (x - mean);
    const double w = static_cast<double>(p.size()) / n;
    within += w * v / static_cast<double>(p.size());
    between += w * (m - mean) * (m - mean);
  }
  return {total / n, within, between};
}

} // namespace tumble
