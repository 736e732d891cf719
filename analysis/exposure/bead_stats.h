#pragma once
// Why a bead is hot (docs/notation.md, "Wall exposure"): per population and frame, the beads'
// contact time with the heated walls t_w, their contact episodes n_w and the heat they took from
// the walls Q_w, against their temperature rise dT = T - T0. Read from the log's wall exposure
// (format 1.1); the heated wall parts and the materials' heat capacities from its case values.
#include <cstddef>
#include <string>
#include <vector>

#include "log/log_types.h"

namespace tumble {

// ---- statistics (pure) ---------------------------------------------------------------------

// Pearson's r = cov(x, y) / (s_x s_y); NaN when either has no spread or fewer than 2 values.
double pearson(const std::vector<double>& x, const std::vector<double>& y);
// Ranks 1..n, ties given the mean of the ranks they span (Spearman's convention).
std::vector<double> ranks(const std::vector<double>& x);
// Spearman's rho: Pearson's r of the ranks.
double spearman(const std::vector<double>& x, const std::vector<double>& y);
// Least squares y = slope x + intercept; NaN slope when x has no spread.
struct LineFit {
  double slope, intercept;
};
LineFit least_squares(const std::vector<double>& x, const std::vector<double>& y);
// The share of the heat held by the beads that they took straight from the walls:
//   S = sum_i max(0, min(H_i, Q_w,i)) / sum_i max(0, H_i),   H_i = m_i c_i (T_i - T0).
// A bead holds its own wall heat up to its content; the rest of its content came through other
// beads. (Summed over the whole bed, sum Q_w = sum H exactly; S < 1 measures the relaying.)
double direct_wall_share(const std::vector<double>& heat_content, const std::vector<double>& wall_heat);

// ---- from a log ------------------------------------------------------------------------------

// What the exposure analysis takes from a log's header.
struct ExposureSetup {
  std::vector<char> heated_part;          // per wall name: a fixed-temperature wall
  bool heated_parts_from_case = false;    // false: the log's case values do not say; all parts
  std::vector<double> bead_thermal_mass;  // per bead m c, J/K (NaN where c is not in the case values)
  double initial_temperature_k = 0;
};
ExposureSetup exposure_setup(const LogHeader& header);

// One frame's beads (all of them, the log's order).
struct BeadExposure {
  std::vector<double> contact_time;     // t_w: summed over the heated parts, s
  std::vector<double> episodes;         // n_w: summed over the heated parts
  std::vector<double> wall_heat;        // Q_w, J
  std::vector<double> temperature_rise; // dT = T - T0, K
  std::vector<double> heat_content;     // H = m c dT, J
};
BeadExposure bead_exposure(const ExposureSetup& setup, const std::vector<float>& contact_time_per_part,
                           const std::vector<std::uint32_t>& episodes_per_part, const std::vector<float>& wall_heat,
                           const std::vector<float>& temperature_k);

// One population in one frame.
struct ExposureRow {
  std::size_t count = 0;
  double t_w_mean_s, t_w_sd_s, n_w_mean, n_w_sd, q_w_mean_j, q_w_sd_j;
  double heat_content_j, wall_heat_j, heat_from_beads_j; // sums: H, Q_w, H - Q_w
  double wall_share;                                      // Q_w / H of the population
  double pearson_r, spearman_rho;                         // dT against t_w
  double slope_k_per_s, intercept_k;                      // dT = slope t_w + intercept
};
ExposureRow exposure_row(const BeadExposure& beads, const std::vector<char>& member);

} // namespace tumble
