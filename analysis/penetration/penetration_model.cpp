// The penetration model from a log's own bed (penetration/penetration_model.h). This file is long
// (about 480 lines) because the model's pure formulas, the two measurements of a frame's beads
// (their overlaps, the wall layer), what it takes from the log's thermal model, the per-frame and
// interval measurements, and the two tables it writes all turn on one result struct, and each is
// short.
#include "penetration/penetration_model.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>

#include "common/error.h"
#include "common/output_path.h"
#include "common/text_escape.h"
#include "common/units.h"
#include "indices/segregation_indices.h"
#include "log/log_reader.h"
#include "physics/conductance.h"
#include "physics/heat_model.h"
#include "pipeline/frame_loop.h"
#include "pipeline/heat_variant_tables.h"
#include "selection/common_parse.h"
#include "tumble/version.h"

namespace tumble {

namespace {
constexpr double pi = 3.14159265358979323846;
const double nan = std::nan("");
} // namespace

double penetration_coefficient(double lambda_w_mk, double volumetric_heat_capacity_j_m3k, double contact_time_s) {
  return 2 * std::sqrt(lambda_w_mk * volumetric_heat_capacity_j_m3k / (pi * contact_time_s));
}

double series_coefficient(double alpha_ws, double alpha_bed) { return 1 / (1 / alpha_ws + 1 / alpha_bed); }

double network_conductivity(double sum_conductance_length2, double volume_m3) { return sum_conductance_length2 / (3 * volume_m3); }

double segment_area(double radius_m, double half_angle_rad) {
  return radius_m * radius_m * (2 * half_angle_rad - std::sin(2 * half_angle_rad)) / 2;
}

double wetted_half_angle(std::vector<double> angles) {
  if (angles.size() < 3) return nan;
  double s = 0, c = 0;
  for (double a : angles) s += std::sin(a), c += std::cos(a);
  const double mean = std::atan2(s, c);
  for (double& a : angles) a = std::remainder(a - mean, 2 * pi);
  std::sort(angles.begin(), angles.end());
  const auto at = [&](double q) { // linear between the order statistics
    const double x = q * static_cast<double>(angles.size() - 1);
    const auto k = static_cast<std::size_t>(x);
    const double w = x - static_cast<double>(k);
    return k + 1 < angles.size() ? angles[k] * (1 - w) + angles[k + 1] * w : angles[k];
  };
  // Beads spread evenly along an arc of 2 eps put 96 % of it between those percentiles.
  return (at(0.98) - at(0.02)) / (2 * 0.96);
}

double model_mean_temperature(double t0_k, double tw_k, double tau_s, double t_s) {
  return tw_k - (tw_k - t0_k) * std::exp(-t_s / tau_s);
}

double fitted_time_constant(const std::vector<double>& t, const std::vector<double>& temperature, double t0_k, double tw_k) {
  double sty = 0, stt = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!(t[k] > 0)) continue;
    const double y = -std::log((tw_k - temperature[k]) / (tw_k - t0_k));
    sty += t[k] * y, stt += t[k] * t[k];
  }
  return stt > 0 && sty > 0 ? stt / sty : nan;
}

namespace {

// Bead pairs whose spheres overlap, each once: a grid of cells one largest diameter wide, each
// bead against the later beads of its own and the neighbouring cells.
template <class F> void for_each_overlap(const std::vector<float>& xyz, const std::vector<double>& radius, F f) {
  const std::size_t n = radius.size();
  if (n < 2) return;
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], double(xyz[3 * i + d])), hi[d] = std::max(hi[d], double(xyz[3 * i + d]));
  // Cells a largest diameter wide, but no more than about 8 per bead (a bead flung far away must
  // not make the grid huge).
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  const double cell = std::max(2 * *std::max_element(radius.begin(), radius.end()), extent / std::cbrt(8.0 * static_cast<double>(n)));
  long dim[3];
  for (int d = 0; d < 3; ++d) dim[d] = std::max(1L, static_cast<long>((hi[d] - lo[d]) / cell) + 1);
  const auto coord = [&](std::size_t i, int d) { return std::min(dim[d] - 1, static_cast<long>((xyz[3 * i + d] - lo[d]) / cell)); };
  const auto index = [&](long x, long y, long z) { return static_cast<std::size_t>((z * dim[1] + y) * dim[0] + x); };
  const std::size_t cells = index(dim[0] - 1, dim[1] - 1, dim[2] - 1) + 1;
  std::vector<std::size_t> start(cells + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) ++start[index(coord(i, 0), coord(i, 1), coord(i, 2)) + 1];
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[fill[index(coord(i, 0), coord(i, 1), coord(i, 2))]++] = i;
  for (std::size_t i = 0; i < n; ++i) {
    const long cx = coord(i, 0), cy = coord(i, 1), cz = coord(i, 2);
    for (long z = std::max(0L, cz - 1); z <= std::min(dim[2] - 1, cz + 1); ++z)
      for (long y = std::max(0L, cy - 1); y <= std::min(dim[1] - 1, cy + 1); ++y)
        for (long x = std::max(0L, cx - 1); x <= std::min(dim[0] - 1, cx + 1); ++x) {
          const std::size_t c = index(x, y, z);
          for (std::size_t k = start[c]; k < start[c + 1]; ++k) {
            const std::size_t j = order[k];
            if (j <= i) continue;
            const double dx = double(xyz[3 * j]) - xyz[3 * i], dy = double(xyz[3 * j + 1]) - xyz[3 * i + 1],
                         dz = double(xyz[3 * j + 2]) - xyz[3 * i + 2];
            const double d = std::sqrt(dx * dx + dy * dy + dz * dz), overlap = radius[i] + radius[j] - d;
            if (overlap > 0) f(i, j, d, overlap);
          }
        }
  }
}

} // namespace

ContactNetwork contact_network(const std::vector<float>& xyz, const std::vector<double>& radius,
                               const std::vector<std::int32_t>& class_of,
                               const std::vector<double>& pair_coefficient,
                               ConductanceModel conductance_model) {
  const auto classes = static_cast<std::size_t>(std::lround(std::sqrt(static_cast<double>(pair_coefficient.size()))));
  ContactNetwork net;
  for_each_overlap(xyz, radius, [&](std::size_t i, std::size_t j, double d, double overlap) {
    const auto a = static_cast<std::size_t>(class_of[i]), b = static_cast<std::size_t>(class_of[j]);
    net.sum_conductance_length2 +=
        contact_conductance(conductance_model, pair_coefficient[a * classes + b],
                            std::sqrt(overlap), radius[i], radius[j], overlap) *
        d * d;
    ++net.contacts;
  });
  return net;
}

WallLayer cylinder_layer(const std::vector<float>& xyz, const std::vector<double>& radius,
                         const std::vector<std::int32_t>& class_of,
                         const std::vector<double>& cylinder_coefficient,
                         ConductanceModel conductance_model, double drum_radius_m) {
  WallLayer layer;
  for (std::size_t i = 0; i < radius.size(); ++i) {
    const double x = xyz[3 * i], y = xyz[3 * i + 1], r = radius[i];
    const double overlap = std::hypot(x, y) + r - drum_radius_m; // into the concave cylinder
    if (!(overlap > 0)) continue;
    layer.angles_rad.push_back(std::atan2(y, x));
    layer.conductance_w_k += contact_conductance(
        conductance_model, cylinder_coefficient[static_cast<std::size_t>(class_of[i])],
        std::sqrt(overlap), r, HUGE_VAL, overlap);
  }
  return layer;
}

namespace {

// What the model takes from the log's thermal model (its heat channel's own, for a heat variant;
// physics/heat_model.h, as the simulator resolved it and the log recorded it, format 1.3): the
// conductance law with its coefficients per bead class, the heated parts, each bead's m c.
struct PenetrationSetup {
  ConductanceModel conductance_model = ConductanceModel::paper;
  std::vector<std::int32_t> class_of;       // per bead, its thermal class
  std::vector<double> pair_coefficient;     // [class a * classes + b]
  std::vector<double> cylinder_coefficient; // [class]
  std::vector<char> heated;                 // per log wall name
  std::size_t cylinder = 0;                 // the cylinder's index among the log's wall names
  double tw_k = 0, t0_k = 0, radius_m = 0, depth_m = 0, omega = 0;
  std::vector<double> thermal_mass; // per bead, J/K
  double thermal_mass_total = 0;    // M c, J/K
  double bead_volume_m3 = 0;        // the beads' own volume
};

PenetrationSetup penetration_setup(const LogHeader& h, const std::string& log, const std::string& channel) {
  const std::ptrdiff_t v = channel.empty() ? -1 : h.heat_variant_index(channel);
  const HeatModel& m = v < 0 ? h.heat_model : h.heat_variants[static_cast<std::size_t>(v)].heat_model;
  if (m.classes == 0)
    throw InputError("--penetration: " + log + " is a log of format 1." + std::to_string(h.format_minor_version) +
                     ", which does not record its thermal model (1.3 does): rerun its case with this tumble-sim");
  PenetrationSetup s;
  s.conductance_model = m.conductance_model;
  const auto cylinder = static_cast<std::size_t>(WallPart::cylinder);
  s.pair_coefficient = m.bead_bead_conductance;
  for (std::size_t k = 0; k < m.classes; ++k) s.cylinder_coefficient.push_back(m.bead_wall_conductance[k * wall_part_count + cylinder]);
  bool found_cylinder = false;
  for (std::size_t w = 0; w < h.wall_names.size(); ++w) {
    const std::optional<WallPart> part = value_of(wall_parts, h.wall_names[w]);
    if (!part) throw InputError("--penetration: " + log + ": unknown wall part '" + h.wall_names[w] + "'");
    s.heated.push_back(m.wall_fixed[static_cast<std::size_t>(*part)]);
    if (*part == WallPart::cylinder) s.cylinder = w, found_cylinder = true;
  }
  if (!found_cylinder || !s.heated[s.cylinder])
    throw InputError("--penetration: " + log + ": its cylinder is not heated (the model heats the bed through its wetted cylinder)");
  s.tw_k = m.wall_temperature_k[cylinder];
  s.t0_k = m.initial_temperature_k;
  s.radius_m = h.drum.inner_radius_m, s.depth_m = h.drum.depth_m, s.omega = std::abs(h.drum.speed_rad_s);
  if (!(s.omega > 0)) throw InputError("--penetration: " + log + ": the drum does not turn (drum.speed_rpm = 0): no passes");
  for (std::size_t i = 0; i < h.radius_m.size(); ++i) {
    const auto species = static_cast<std::size_t>(h.species_of[i]);
    const std::size_t k = m.thermal_class(species, static_cast<std::uint32_t>(i)); // the log's beads are in id order
    const double r = h.radius_m[i];
    if (!(m.thermal_mass_j_k[k] > 0))
      throw InputError("--penetration: " + log + ": the species " + h.species[species].name + " has no heat capacity");
    s.class_of.push_back(static_cast<std::int32_t>(k));
    s.thermal_mass.push_back(m.thermal_mass_j_k[k]);
    s.thermal_mass_total += s.thermal_mass.back();
    s.bead_volume_m3 += 4.0 / 3.0 * pi * r * r * r;
  }
  return s;
}

// The finite values' mean and sample sd (indices/segregation_indices.h: spread); one value: sd 0.
PenetrationResult::Mean mean_sd(const std::vector<double>& x) {
  std::vector<double> v;
  for (double a : x)
    if (std::isfinite(a)) v.push_back(a);
  const Spread s = spread(v);
  return {s.mean, v.size() == 1 ? 0.0 : s.std_dev};
}

// The frame's model inputs from the beads' positions (no history needed).
void measure_bed(PenetrationFrame& row, const PenetrationSetup& s, const LogHeader& h, const std::vector<float>& xyz) {
  WallLayer layer = cylinder_layer(xyz, h.radius_m, s.class_of, s.cylinder_coefficient,
                                   s.conductance_model, s.radius_m);
  row.wall_contacts = layer.angles_rad.size();
  row.half_angle_rad = wetted_half_angle(std::move(layer.angles_rad));
  row.contact_time_s = 2 * row.half_angle_rad / s.omega;
  row.cylinder_area_m2 = 2 * row.half_angle_rad * s.radius_m * s.depth_m;
  row.bed_volume_m3 = segment_area(s.radius_m, row.half_angle_rad) * s.depth_m;
  row.solid_fraction = s.bead_volume_m3 / row.bed_volume_m3;
  const ContactNetwork net =
      contact_network(xyz, h.radius_m, s.class_of, s.pair_coefficient, s.conductance_model);
  row.coordination = 2.0 * static_cast<double>(net.contacts) / static_cast<double>(h.radius_m.size());
  row.lambda_bed_w_mk = network_conductivity(net.sum_conductance_length2, row.bed_volume_m3);
  row.heat_capacity_j_m3k = s.thermal_mass_total / row.bed_volume_m3;
  row.alpha_ws = layer.conductance_w_k / row.cylinder_area_m2;
  row.alpha_bed = penetration_coefficient(row.lambda_bed_w_mk, row.heat_capacity_j_m3k, row.contact_time_s);
  row.alpha = series_coefficient(row.alpha_ws, row.alpha_bed);
}

// The DEM's own over the interval since the frame before: the heated parts' heat into the bed,
// the beads' contact time with them (against the cylinder's, it scales the wetted cylinder to
// every heated part under the bed), the first layer's temperature by contact time, the episodes.
struct FrameExposure {
  std::vector<float> contact;
  std::vector<std::uint32_t> episodes;
};
void add_dem_interval(PenetrationFrame& row, const PenetrationSetup& s, const FrameExposure& now, const FrameExposure& before,
                      const std::vector<float>& temp, double heat_j, double interval_s) {
  const std::size_t walls = s.heated.size(), n = temp.size();
  double heated_time = 0, cylinder_time = 0, layer = 0, new_episodes = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t w = 0; w < walls; ++w) {
      if (!s.heated[w]) continue;
      const double dt = double(now.contact[i * walls + w]) - before.contact[i * walls + w];
      if (!(dt > 0)) continue;
      heated_time += dt, layer += dt * temp[i];
      new_episodes += double(now.episodes[i * walls + w]) - double(before.episodes[i * walls + w]);
      if (w == s.cylinder) cylinder_time += dt;
    }
  if (!(cylinder_time > 0 && interval_s > 0)) return;
  row.heated_area_m2 = row.cylinder_area_m2 * heated_time / cylinder_time;
  row.wall_heat_rate_w = heat_j / interval_s;
  row.first_layer_k = layer / heated_time;
  row.alpha_ws_dem = row.wall_heat_rate_w / (row.heated_area_m2 * (s.tw_k - row.first_layer_k));
  row.alpha_dem = row.wall_heat_rate_w / (row.heated_area_m2 * (s.tw_k - row.mean_temperature_k));
  row.wall_episode_s = new_episodes > 0 ? heated_time / new_episodes : nan;
}

// The means over the steady frames, the model's coefficients and both time constants.
void finish_model(PenetrationResult& r) {
  std::vector<double> col[12];
  for (const auto& row : r.frames) {
    if (row.time_s < r.steady_from_s) continue;
    ++r.steady_frames;
    const double v[12] = {row.half_angle_rad, row.contact_time_s, row.heated_area_m2, row.solid_fraction, row.coordination,
                          row.lambda_bed_w_mk, row.heat_capacity_j_m3k, row.alpha_ws, row.alpha_bed, row.alpha_ws_dem,
                          row.alpha_dem, row.wall_episode_s};
    for (int k = 0; k < 12; ++k) col[k].push_back(v[k]);
  }
  if (r.steady_frames < 2)
    throw InputError("--penetration: " + r.log + ": " + std::to_string(r.steady_frames) + " frame(s) chosen at t >= " +
                     std::to_string(r.steady_from_s) + " s; the model's means need two or more (--steady-from, --frames)");
  PenetrationResult::Mean* m[12] = {&r.half_angle, &r.contact_time, &r.heated_area, &r.solid_fraction, &r.coordination,
                                    &r.lambda_bed, &r.heat_capacity, &r.alpha_ws, &r.alpha_bed, &r.alpha_ws_dem,
                                    &r.alpha_dem, &r.wall_episode};
  for (int k = 0; k < 12; ++k) *m[k] = mean_sd(col[k]);
  r.alpha = series_coefficient(r.alpha_ws.mean, r.alpha_bed.mean);
  r.tau_model_s = r.thermal_mass_j_k / (r.alpha * r.heated_area.mean);
  r.tau_dem_steady_s = r.thermal_mass_j_k / (r.alpha_dem.mean * r.heated_area.mean);
  r.alpha_bed_renewed = penetration_coefficient(r.lambda_bed.mean, r.heat_capacity.mean, r.wall_episode.mean);
  r.alpha_renewed = series_coefficient(r.alpha_ws.mean, r.alpha_bed_renewed);
  r.tau_renewed_s = r.thermal_mass_j_k / (r.alpha_renewed * r.heated_area.mean);
  std::vector<double> t, temperature;
  for (const auto& row : r.frames) t.push_back(row.time_s), temperature.push_back(row.mean_temperature_k);
  r.tau_dem_s = fitted_time_constant(t, temperature, r.t0_k, r.tw_k);
}

} // namespace

// The phases: the case's conductances and heat capacities; per frame, the bed's inputs from the
// beads' positions and the DEM's own over the interval; the means and time constants.
PenetrationResult run_penetration_model(const std::string& path, const AnalysisOptions& o, double steady_from_s,
                                        const ProgressFn& progress) {
  if (o.heat_variant == "all")
    throw InputError("--penetration with --heat-variant all: the model reads one heat; give one variant's name (or none)");
  const LogReader log = open_for_heat(path, o.heat_variant);
  if (!log.has_wall_exposure())
    throw InputError("--penetration: " + path + " has no wall exposure (a log of format 1.0): rerun its case");
  const PenetrationSetup s = penetration_setup(log.header(), log.path(), o.heat_variant);
  const auto frames = select_frames_every(o.frames, o.every, frames_held(log.frame_count(), o, 0), log.path());
  PenetrationResult r;
  r.log = path, r.heat_variant = o.heat_variant, r.steady_from_s = steady_from_s;
  r.conductance_model = std::string(name_of(conductance_models, s.conductance_model));
  r.t0_k = s.t0_k, r.tw_k = s.tw_k, r.speed_rad_s = s.omega, r.thermal_mass_j_k = s.thermal_mass_total;
  const std::vector<std::vector<double>> wall_heat = log.wall_heat();
  // The interval from the frame before: its time, its walls' heat and its beads' wall contact.
  std::size_t previous = 0, done = 0;
  double previous_s = 0;
  FrameExposure before;
  for_each_frame(log, frames, {true, false}, [&](const LoggedFrame& frame) {
    const std::vector<float>& temp = frame.temperature;
    FrameExposure now{frame.wall_contact_time, frame.wall_contact_episodes};
    PenetrationFrame row{};
    row.frame = frame.frame, row.time_s = frame.time_s;
    double mct = 0;
    for (std::size_t i = 0; i < temp.size(); ++i)
      mct += s.thermal_mass[i] * temp[i];
    row.mean_temperature_k = mct / r.thermal_mass_j_k; // by heat capacity: what M c dT/dt balances
    measure_bed(row, s, log.header(), frame.position);
    row.heated_area_m2 = row.wall_heat_rate_w = row.first_layer_k = row.alpha_ws_dem = row.alpha_dem = row.wall_episode_s = nan;
    if (done > 0) {
      double heat = 0;
      for (std::size_t w = 0; w < s.heated.size(); ++w)
        if (s.heated[w])
          heat += wall_heat[frame.frame][w] - wall_heat[previous][w];
      add_dem_interval(row, s, now, before, temp, heat, row.time_s - previous_s);
    }
    r.frames.push_back(row);
    previous = frame.frame, previous_s = frame.time_s;
    before = std::move(now);
    if (progress)
      progress(++done, frames.size());
  });
  finish_model(r);
  return r;
}

namespace {

void write_comments(std::ostream& out, const PenetrationResult& r) {
  out << "# tumble-analyze " << version_string << "\n# log " << r.log << "\n"
      << "# the penetration model (Schluender and Mollekopf 1984) from the log's own bed; heat: "
      << (r.heat_variant.empty() ? "the run's own" : "heat variant " + r.heat_variant) << ", conductance law " << r.conductance_model
      << "\n";
  std::istringstream summary(penetration_summary(r));
  for (std::string line; std::getline(summary, line);) out << "# " << line << "\n";
}

// An empty table of the model's, its comments the CSVs' heading (write_comments).
ResultTable commented_table(const PenetrationResult& r) {
  std::ostringstream c;
  write_comments(c, r);
  ResultTable t;
  t.comments = c.str();
  return t;
}

} // namespace

std::string penetration_summary(const PenetrationResult& r) {
  std::ostringstream s;
  s << std::setprecision(4);
  const auto pm = [&](const PenetrationResult::Mean& x, double scale = 1) {
    std::ostringstream t;
    t << std::setprecision(4) << x.mean * scale << " +- " << std::setprecision(2) << x.sd * scale;
    return t.str();
  };
  s << "the beads' heat capacity M c = " << r.thermal_mass_j_k << " J/K, walls at " << r.tw_k - kelvin_offset << " C, from "
    << r.t0_k - kelvin_offset << " C; over " << r.steady_frames << " frames at t >= " << r.steady_from_s << " s: wetted half-angle " << pm(r.half_angle, 180 / pi)
    << " deg, contact time per pass " << pm(r.contact_time) << " s, heated area " << pm(r.heated_area) << " m2, solid fraction "
    << pm(r.solid_fraction) << ", coordination " << pm(r.coordination) << ", lambda_bed " << pm(r.lambda_bed)
    << " W/mK, (rho c)_bed " << pm(r.heat_capacity, 1e-6) << " MJ/m3K; alpha_ws " << pm(r.alpha_ws) << ", alpha_bed "
    << pm(r.alpha_bed) << ", alpha " << r.alpha << " W/m2K; the DEM's alpha " << pm(r.alpha_dem) << " W/m2K (its wall-to-first-layer "
    << pm(r.alpha_ws_dem) << "), beads' stay at a heated wall " << pm(r.wall_episode) << " s\n"
    << "renewed at the beads' stay: alpha_bed " << r.alpha_bed_renewed << ", alpha " << r.alpha_renewed << " W/m2K\n"
    << "time constants: model " << std::setprecision(5) << r.tau_model_s << " s (renewed at the beads' stay: " << r.tau_renewed_s
    << " s), DEM " << r.tau_dem_s
    << " s (fitted to its mean temperature), " << r.tau_dem_steady_s << " s (from its alpha); DEM / model "
    << std::setprecision(3) << r.tau_model_s / r.tau_dem_s << " in heating rate\n";
  return s.str();
}

ResultTable penetration_table(const PenetrationResult& r) {
  ResultTable t = commented_table(r);
  constexpr ColumnRole mech = ColumnRole::mechanical, heat = ColumnRole::thermal;
  add_rows(t, r.frames, PenetrationFrame{}, [&](TableRow& row, const PenetrationFrame& f) {
    row.count("frame", static_cast<double>(f.frame)).number("time_s", "s", f.time_s, mech);
    row.number("t_mean_c", "C", f.mean_temperature_k - kelvin_offset, heat)
        .number("t_model_c", "C",
                model_mean_temperature(r.t0_k, r.tw_k, r.tau_model_s, f.time_s) - kelvin_offset,
                heat)
        .number("t_renewed_c", "C",
                model_mean_temperature(r.t0_k, r.tw_k, r.tau_renewed_s, f.time_s) - kelvin_offset,
                heat);
    row.number("half_angle_deg", "deg", f.half_angle_rad * 180 / pi, mech)
        .number("contact_time_s", "s", f.contact_time_s, mech)
        .number("cylinder_area_m2", "m2", f.cylinder_area_m2, mech)
        .number("heated_area_m2", "m2", f.heated_area_m2, mech)
        .number("bed_volume_m3", "m3", f.bed_volume_m3, mech)
        .number("solid_fraction", "1", f.solid_fraction, mech)
        .number("coordination", "1", f.coordination, mech);
    row.number("lambda_bed_w_mk", "W/m K", f.lambda_bed_w_mk, heat)
        .number("heat_capacity_j_m3k", "J/m3 K", f.heat_capacity_j_m3k, heat)
        .number("alpha_ws_w_m2k", "W/m2 K", f.alpha_ws, heat)
        .number("alpha_bed_w_m2k", "W/m2 K", f.alpha_bed, heat)
        .number("alpha_w_m2k", "W/m2 K", f.alpha, heat);
    row.count("wall_contacts", static_cast<double>(f.wall_contacts))
        .number("wall_heat_rate_w", "W", f.wall_heat_rate_w, heat)
        .number("first_layer_c", "C", f.first_layer_k - kelvin_offset, heat)
        .number("alpha_ws_dem_w_m2k", "W/m2 K", f.alpha_ws_dem, heat)
        .number("alpha_dem_w_m2k", "W/m2 K", f.alpha_dem, heat)
        .number("wall_episode_s", "s", f.wall_episode_s, mech);
  });
  return t;
}

void write_penetration_csv(std::ostream& out, const PenetrationResult& r, int digits) {
  write_csv(out, penetration_table(r), digits);
}

ResultTable penetration_summary_table(const PenetrationResult& r) {
  ResultTable t = commented_table(r);
  constexpr ColumnRole mech = ColumnRole::mechanical, heat = ColumnRole::thermal;
  const double deg = 180 / pi;
  const struct {
    const char* name;
    const char* unit;
    const PenetrationResult::Mean* mean;
    double scale;
    ColumnRole role;
  } means[] = {{"half_angle_deg", "deg", &r.half_angle, deg, mech},
               {"contact_time_s", "s", &r.contact_time, 1.0, mech},
               {"heated_area_m2", "m2", &r.heated_area, 1.0, mech},
               {"solid_fraction", "1", &r.solid_fraction, 1.0, mech},
               {"coordination", "1", &r.coordination, 1.0, mech},
               {"lambda_bed_w_mk", "W/m K", &r.lambda_bed, 1.0, heat},
               {"heat_capacity_j_m3k", "J/m3 K", &r.heat_capacity, 1.0, heat},
               {"alpha_ws_w_m2k", "W/m2 K", &r.alpha_ws, 1.0, heat},
               {"alpha_bed_w_m2k", "W/m2 K", &r.alpha_bed, 1.0, heat},
               {"alpha_ws_dem_w_m2k", "W/m2 K", &r.alpha_ws_dem, 1.0, heat},
               {"alpha_dem_w_m2k", "W/m2 K", &r.alpha_dem, 1.0, heat},
               {"wall_episode_s", "s", &r.wall_episode, 1.0, mech}};
  TableRow row(t);
  row.text("log", r.log)
      .text("heat", r.heat_variant.empty() ? "own" : r.heat_variant)
      .text("conductance_model", r.conductance_model);
  row.number("steady_from_s", "s", r.steady_from_s, mech)
      .count("steady_frames", static_cast<double>(r.steady_frames));
  row.number("thermal_mass_j_k", "J/K", r.thermal_mass_j_k, heat)
      .number("t0_c", "C", r.t0_k - kelvin_offset, heat)
      .number("tw_c", "C", r.tw_k - kelvin_offset, heat);
  for (const auto& m : means)
    row.number(std::string(m.name) + "_mean", m.unit, m.mean->mean * m.scale, m.role)
        .number(std::string(m.name) + "_sd", m.unit, m.mean->sd * m.scale, m.role);
  row.number("alpha_w_m2k", "W/m2 K", r.alpha, heat)
      .number("tau_model_s", "s", r.tau_model_s, heat)
      .number("tau_dem_s", "s", r.tau_dem_s, heat)
      .number("tau_dem_alpha_s", "s", r.tau_dem_steady_s, heat)
      .number("alpha_bed_renewed_w_m2k", "W/m2 K", r.alpha_bed_renewed, heat)
      .number("alpha_renewed_w_m2k", "W/m2 K", r.alpha_renewed, heat)
      .number("tau_renewed_s", "s", r.tau_renewed_s, heat);
  row.end();
  return t;
}

void write_penetration_summary_csv(std::ostream& out, const PenetrationResult& r, int digits) {
  write_csv(out, penetration_summary_table(r), digits);
}

void write_penetration_summary_csv(const std::string& path, const PenetrationResult& r, int digits) {
  write_text_file(path, "penetration summary", [&](std::ostream& out) { write_penetration_summary_csv(out, r, digits); });
}

void write_penetration_csv(const std::string& path, const PenetrationResult& r, int digits) {
  write_text_file(path, "penetration model", [&](std::ostream& out) { write_penetration_csv(out, r, digits); });
}

} // namespace tumble
