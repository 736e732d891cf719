#pragma once
// The paper's indices (section 2.3) as pure functions of plain arrays.
#include <cstddef>
#include <vector>

namespace tumble {

// MSI' (paper eq. 6): over the N cells holding at least min_beads beads,
//   MSI' = sqrt( 1/(N-1) sum_i (C'_i - <C>)^2 ),  C'_i = n_pop,i / n_i,
// with <C> the population's number fraction in the whole bed. Reported beside it: the
// random-mixture floor sqrt(<C>(1-<C>) mean(1/n_i)) over the same cells (design.md), and the
// cells' occupancy. NaN when fewer than two cells count.
struct MixingIndex {
  double msi;
  double random_floor;
  std::size_t cells_used;
  double mean_beads;
  std::size_t min_beads;
};
MixingIndex mixing_index(const std::vector<std::size_t>& population_in_cell, const std::vector<std::size_t>& beads_in_cell,
                         double bed_fraction, std::size_t min_beads);

// Mean and sample standard deviation (N-1) of values; TSI (paper eq. 7) of all bead temperatures.
struct Spread {
  double mean;
  double std_dev;
};
Spread spread(const std::vector<double>& values);

// TSI' (paper eq. 8): sqrt( 1/(M-1) sum_j (T_j - reference)^2 ) over one population's M beads;
// the paper's <T> read literally is the bed's mean (design.md); the population's own mean is the
// other choice.
double tsi_population(const std::vector<double>& values, double reference);

// design.md: the bed's temperature variance (population variances, dividing by N) splits exactly
// into the spread within populations and the part due to their different means:
//   sigma^2 = sum_k w_k sigma_k^2 + sum_k w_k (Tbar_k - Tbar)^2,  w_k = M_k / N.
struct VarianceSplit {
  double total, within, between;
};
VarianceSplit variance_split(const std::vector<std::vector<double>>& populations);

} // namespace tumble
