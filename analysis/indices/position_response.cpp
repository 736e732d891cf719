// The position/response split of indices/position_response.h.
#include "indices/position_response.h"

namespace tumble {

namespace {
// Per cell: its beads and their temperature sum; per population and cell, the same.
struct CellSums {
  std::vector<std::size_t> n;
  std::vector<double> t;
  std::vector<std::vector<std::size_t>> n_pop;
  std::vector<std::vector<double>> t_pop;
};

CellSums cell_sums(const std::vector<int>& cell, std::size_t cells, const std::vector<std::vector<char>>& members,
                   const std::vector<float>& temperature, double reference) {
  CellSums s{std::vector<std::size_t>(cells), std::vector<double>(cells),
             std::vector<std::vector<std::size_t>>(members.size(), std::vector<std::size_t>(cells)),
             std::vector<std::vector<double>>(members.size(), std::vector<double>(cells))};
  for (std::size_t i = 0; i < cell.size(); ++i) {
    if (cell[i] < 0) continue;
    const auto k = static_cast<std::size_t>(cell[i]);
    const double t = static_cast<double>(temperature[i]) - reference;
    ++s.n[k], s.t[k] += t;
    for (std::size_t p = 0; p < members.size(); ++p)
      if (members[p][i]) ++s.n_pop[p][k], s.t_pop[p][k] += t;
  }
  return s;
}
} // namespace

PositionResponse position_response(const std::vector<int>& cell, std::size_t cells, const std::vector<std::vector<char>>& members,
                                   const std::vector<float>& temperature, std::size_t min_beads) {
  // The counted beads' mean first (the reference every term is computed from).
  std::vector<int> counted_cell = cell;
  {
    std::vector<std::size_t> n(cells);
    for (int k : cell)
      if (k >= 0) ++n[static_cast<std::size_t>(k)];
    for (int& k : counted_cell)
      if (k >= 0 && n[static_cast<std::size_t>(k)] < min_beads) k = -1;
  }
  PositionResponse r;
  double sum = 0;
  for (std::size_t i = 0; i < counted_cell.size(); ++i)
    if (counted_cell[i] >= 0) sum += temperature[i], ++r.beads_counted;
  const double reference = r.beads_counted ? sum / static_cast<double>(r.beads_counted) : 0.0;
  const CellSums s = cell_sums(counted_cell, cells, members, temperature, reference);
  double total = 0; // sum of (T - reference) over the counted beads
  for (std::size_t k = 0; k < cells; ++k) r.cells_used += s.n[k] > 0, total += s.t[k];
  const double n_all = static_cast<double>(r.beads_counted);
  const double t_bar = n_all > 0 ? total / n_all : 0.0; // Tbar - reference
  r.t_mean_k = reference + t_bar;
  for (std::size_t p = 0; p < members.size(); ++p) {
    PositionResponse::Population pop;
    double t_sum = 0;
    for (std::size_t k = 0; k < cells; ++k) pop.counted += s.n_pop[p][k], t_sum += s.t_pop[p][k];
    const double n_p = static_cast<double>(pop.counted);
    if (pop.counted > 0) {
      for (std::size_t k = 0; k < cells; ++k) {
        if (s.n[k] == 0) continue;
        const double t_cell = s.t[k] / static_cast<double>(s.n[k]);
        const double w_pop = static_cast<double>(s.n_pop[p][k]) / n_p, w_all = static_cast<double>(s.n[k]) / n_all;
        pop.position_k += (w_pop - w_all) * t_cell;
        if (s.n_pop[p][k] > 0) pop.response_k += w_pop * (s.t_pop[p][k] / static_cast<double>(s.n_pop[p][k]) - t_cell);
      }
      pop.t_mean_k = reference + t_sum / n_p;
      pop.deviation_k = t_sum / n_p - t_bar;
      const double w = n_p / n_all, deviation = pop.deviation_k;
      r.var_between_k2 += w * deviation * deviation;
      r.var_position_k2 += w * pop.position_k * pop.position_k;
      r.var_response_k2 += w * pop.response_k * pop.response_k;
      r.var_cross_k2 += 2 * w * pop.position_k * pop.response_k;
    }
    r.populations.push_back(pop);
  }
  return r;
}

} // namespace tumble
