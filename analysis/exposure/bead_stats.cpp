#include "exposure/bead_stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "selection/common_parse.h"
#include "indices/segregation_indices.h"

namespace tumble {
namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double pi = 3.14159265358979323846;

std::string case_value(const LogHeader& h, const std::string& key) { return logged_case_value(h.case_values, key); }
} // namespace

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n) return nan;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(n);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxy += dx * dy, sxx += dx * dx, syy += dy * dy;
  }
  if (!(sxx > 0) || !(syy > 0)) return nan;
  return sxy / std::sqrt(sxx * syy);
}

std::vector<double> ranks(const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && x[order[j + 1]] == x[order[i]]) ++j;
    const double mean_rank = 0.5 * static_cast<double>(i + j) + 1; // ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) r[order[k]] = mean_rank;
    i = j + 1;
  }
  return r;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) { return pearson(ranks(x), ranks(y)); }

LineFit least_squares(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n) return {nan, nan};
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(n);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  if (!(sxx > 0)) return {nan, nan};
  const double slope = sxy / sxx;
  return {slope, my - slope * mx};
}

double direct_wall_share(const std::vector<double>& heat_content, const std::vector<double>& wall_heat) {
  double direct = 0, held = 0;
  for (std::size_t i = 0; i < heat_content.size(); ++i) {
    if (!std::isfinite(heat_content[i])) return nan;
    direct += std::max(0.0, std::min(heat_content[i], wall_heat[i]));
    held += std::max(0.0, heat_content[i]);
  }
  return held > 0 ? direct / held : nan;
}

ExposureSetup exposure_setup(const LogHeader& h) {
  ExposureSetup s;
  s.initial_temperature_k = h.initial_temperature_k;
  bool any = false;
  for (const auto& name : h.wall_names) {
    const std::string mode = case_value(h, "walls." + name + ".thermal");
    s.heated_part.push_back(mode == "fixed");
    any = any || !mode.empty();
  }
  s.heated_parts_from_case = any;
  if (!any) s.heated_part.assign(h.wall_names.size(), 1);
  std::vector<double> heat_capacity;
  for (const auto& sp : h.species) {
    const auto c = parse_quantity(case_value(h, "materials." + sp.material + ".heat_capacity_j_kgk"), "none");
    heat_capacity.push_back(c && *c > 0 ? *c : nan);
  }
  for (std::size_t i = 0; i < h.radius_m.size(); ++i) {
    const auto sp = static_cast<std::size_t>(h.species_of[i]);
    const double r = h.radius_m[i];
    s.bead_thermal_mass.push_back(h.species[sp].density_kg_m3 * 4.0 / 3.0 * pi * r * r * r * heat_capacity[sp]);
  }
  return s;
}

BeadExposure bead_exposure(const ExposureSetup& s, const std::vector<float>& time_per_part,
                           const std::vector<std::uint32_t>& episodes_per_part, const std::vector<float>& wall_heat,
                           const std::vector<float>& temperature_k) {
  const std::size_t n = temperature_k.size(), parts = s.heated_part.size();
  BeadExposure b;
  b.contact_time.assign(n, 0.0);
  b.episodes.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t p = 0; p < parts; ++p)
      if (s.heated_part[p]) {
        b.contact_time[i] += time_per_part[i * parts + p];
        b.episodes[i] += episodes_per_part[i * parts + p];
      }
  b.wall_heat.assign(wall_heat.begin(), wall_heat.end());
  for (std::size_t i = 0; i < n; ++i) {
    b.temperature_rise.push_back(temperature_k[i] - s.initial_temperature_k);
    b.heat_content.push_back(s.bead_thermal_mass[i] * b.temperature_rise.back());
  }
  return b;
}

ExposureRow exposure_row(const BeadExposure& b, const std::vector<char>& member) {
  std::vector<double> t, e, q, dt, h;
  for (std::size_t i = 0; i < member.size(); ++i)
    if (member[i]) {
      t.push_back(b.contact_time[i]), e.push_back(b.episodes[i]), q.push_back(b.wall_heat[i]);
      dt.push_back(b.temperature_rise[i]), h.push_back(b.heat_content[i]);
    }
  ExposureRow r;
  r.count = t.size();
  if (t.empty()) {
    r.t_w_mean_s = r.t_w_sd_s = r.n_w_mean = r.n_w_sd = r.q_w_mean_j = r.q_w_sd_j = nan;
    r.heat_content_j = r.wall_heat_j = r.heat_from_beads_j = r.wall_share = nan;
    r.pearson_r = r.spearman_rho = r.slope_k_per_s = r.intercept_k = nan;
    return r;
  }
  const Spread st = spread(t), se = spread(e), sq = spread(q);
  r.t_w_mean_s = st.mean, r.t_w_sd_s = st.std_dev;
  r.n_w_mean = se.mean, r.n_w_sd = se.std_dev;
  r.q_w_mean_j = sq.mean, r.q_w_sd_j = sq.std_dev;
  r.heat_content_j = std::accumulate(h.begin(), h.end(), 0.0);
  r.wall_heat_j = std::accumulate(q.begin(), q.end(), 0.0);
  r.heat_from_beads_j = r.heat_content_j - r.wall_heat_j;
  r.wall_share = r.heat_content_j > 0 ? r.wall_heat_j / r.heat_content_j : nan;
  r.pearson_r = pearson(t, dt);
  r.spearman_rho = spearman(t, dt);
  const LineFit fit = least_squares(t, dt);
  r.slope_k_per_s = fit.slope, r.intercept_k = fit.intercept;
  return r;
}

} // namespace tumble
