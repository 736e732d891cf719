#pragma once
// The penetration model of contact heating in a rotating drum (Schlünder and Mollekopf 1984;
// Kwapinska, Saage and Tsotsas 2008 set it beside DEM in drums), fed with what a log measures of
// its own bed, beside the DEM's mean temperature (docs/notation.md, "The penetration model").
//
// A wall element passes under the bed for t_c = 2 eps / omega per revolution (eps: the half-angle
// of the wetted arc). Meanwhile heat crosses two resistances in series: the contacts between the
// wall and the first layer of beads (alpha_ws) and the bed behind it, which takes heat as a
// semi-infinite continuum of conductivity lambda_bed and heat capacity (rho c)_bed for t_c
// (alpha_bed). The bed is taken as perfectly mixed at each pass. Then M c dT/dt = alpha A (T_w - T)
// and T(t) = T_w - (T_w - T_0) exp(-t / tau), tau = M c / (alpha A).
//
// From each frame of the log: eps from the beads touching the cylinder; A, the heated walls'
// area under the bed; the bed as the circular segment of half-angle eps, its solid fraction,
// coordination number, the contact network's lambda_bed and (rho c)_bed; alpha_ws as the wall
// contacts' conductances over the wetted cylinder; and the DEM's own heat flow from the walls,
// the first layer's temperature, and the coefficients they give.
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "physics/models.h"
#include "pipeline/analyze_logs.h"
#include "table/result_table.h"

namespace tumble {

// ---- the model (pure) -------------------------------------------------------------------------

// The mean heat transfer coefficient into a semi-infinite body whose surface is held at a step
// temperature for t_c (the penetration theory; Schlünder and Mollekopf 1984; Carslaw and Jaeger
// 1959, ch. II, the semi-infinite solid): q(t) = lambda dT / sqrt(pi a t), a = lambda / (rho c),
// averaged over t_c,
//   alpha_bed = 2 sqrt(lambda (rho c) / (pi t_c)).
double penetration_coefficient(double lambda_w_mk, double volumetric_heat_capacity_j_m3k, double contact_time_s);

// Two resistances in series (Schlünder and Mollekopf 1984): 1/alpha = 1/alpha_ws + 1/alpha_bed.
double series_coefficient(double alpha_ws, double alpha_bed);

// The effective conductivity of a network of contacts of conductance K_c joining centres l_c
// apart, isotropic (Batchelor and O'Brien 1977; Argento and Bouvard 1996):
//   lambda = (1 / 3V) sum_c K_c |l_c|^2.
// A simple cubic lattice of spacing d with K on every bond gives K / d.
double network_conductivity(double sum_conductance_length2, double volume_m3);

// The area of the circular segment of half-angle eps of a circle of radius R: R^2 (2 eps - sin 2 eps) / 2.
double segment_area(double radius_m, double half_angle_rad);

// The wetted arc's half-angle from the polar angles of the beads touching the cylinder: the span
// between their 2nd and 98th percentiles about their circular mean (so that a few beads carried up
// by the baffles do not widen it), over 2 x 0.96, the share of an evenly covered arc that lies
// between them. NaN for fewer than 3 beads.
double wetted_half_angle(std::vector<double> angles_rad);

// T(t) = T_w - (T_w - T_0) exp(-t / tau).
double model_mean_temperature(double t0_k, double tw_k, double tau_s, double t_s);

// The time constant of T(t) = T_w - (T_w - T_0) exp(-t / tau) fitted by least squares through the
// origin to y = -ln((T_w - T) / (T_w - T_0)) against t: 1/tau = sum t y / sum t^2 (frames with t > 0).
double fitted_time_constant(const std::vector<double>& t_s, const std::vector<double>& temperature_k, double t0_k, double tw_k);

// ---- one frame's beads ------------------------------------------------------------------------

// The bead-bead contacts of a frame (spheres that overlap, delta = R_i + R_j - |x_j - x_i| > 0),
// each once, with K_c the run's law (physics/conductance.h) from the thermal class pair's
// coefficient (pair_coefficient[a * classes + b], class_of per bead: the log's heat model,
// physics/heat_model.h): their number and sum K_c |l_c|^2.
struct ContactNetwork {
  std::size_t contacts = 0;
  double sum_conductance_length2 = 0;
};
ContactNetwork contact_network(const std::vector<float>& xyz, const std::vector<double>& radius,
                               const std::vector<std::int32_t>& class_of,
                               const std::vector<double>& pair_coefficient,
                               ConductanceModel conductance_model);

// The beads touching the cylinder of radius R_d about the z axis (delta_w = |x_perp| + R - R_d > 0):
// their polar angles and the sum of their contact conductances, the wall a plane in the law as in
// the simulator (cylinder_coefficient per thermal class).
struct WallLayer {
  std::vector<double> angles_rad;
  double conductance_w_k = 0;
};
WallLayer cylinder_layer(const std::vector<float>& xyz, const std::vector<double>& radius,
                         const std::vector<std::int32_t>& class_of,
                         const std::vector<double>& cylinder_coefficient,
                         ConductanceModel conductance_model, double drum_radius_m);

// ---- from a log -------------------------------------------------------------------------------

struct PenetrationFrame {
  std::size_t frame;
  double time_s, mean_temperature_k;
  double half_angle_rad, contact_time_s; // eps; t_c = 2 eps / omega
  double cylinder_area_m2, heated_area_m2; // the wetted cylinder; every heated part under the bed
  double bed_volume_m3, solid_fraction, coordination;
  double lambda_bed_w_mk, heat_capacity_j_m3k;
  double alpha_ws, alpha_bed, alpha; // the model's, W/m^2K
  std::size_t wall_contacts;         // beads touching the cylinder
  // The DEM's own over the interval since the previous frame chosen (NaN on the first):
  double wall_heat_rate_w;       // into the bed from the heated parts
  double first_layer_k;          // the mean temperature of the beads that touched a heated part, by contact time
  double alpha_ws_dem, alpha_dem; // Q / (A (T_w - T_layer)), Q / (A (T_w - T))
  double wall_episode_s;         // the beads' mean stay at a heated wall: contact time / episodes
};

struct PenetrationResult {
  std::string log, heat_variant, conductance_model;
  double t0_k = 0, tw_k = 0, thermal_mass_j_k = 0, speed_rad_s = 0, steady_from_s = 0;
  std::vector<PenetrationFrame> frames;
  // Over the frames at t >= steady_from_s: each input's mean and sd, the model's alpha from them.
  struct Mean {
    double mean, sd;
  };
  std::size_t steady_frames = 0;
  Mean half_angle, contact_time, heated_area, solid_fraction, coordination, lambda_bed, heat_capacity, alpha_ws,
      alpha_bed, alpha_ws_dem, alpha_dem, wall_episode;
  double alpha = 0;        // series_coefficient of the means
  double tau_model_s = 0;  // M c / (alpha A)
  // The same model with the wall layer renewed at the beads' own stay at the wall (the mean
  // wall_episode in place of t_c: the DEM's beads slide and roll along the wall and leave it long
  // before the wall element leaves the bed).
  double alpha_bed_renewed = 0, alpha_renewed = 0, tau_renewed_s = 0;
  double tau_dem_s = 0;    // fitted to the DEM's T(t) over every frame chosen
  double tau_dem_steady_s = 0; // from the DEM's alpha: M c / (alpha_dem A)
};

// Reads the frames chosen (o.frames, o.every; o.heat_variant: one channel, "" the run's own).
PenetrationResult run_penetration_model(const std::string& log, const AnalysisOptions& o, double steady_from_s,
                                        const ProgressFn& progress = {});

// The per-frame table and the one-row summary as typed tables (table/result_table.h), which the
// CSV writers below write.
ResultTable penetration_table(const PenetrationResult& r);
ResultTable penetration_summary_table(const PenetrationResult& r);

// The per-frame table ('#' comments: the model, the means, the time constants; the model's T(t)
// beside the DEM's), written whole or not at all; and the summary lines (time constants).
void write_penetration_csv(const std::string& path, const PenetrationResult& r, int digits);
void write_penetration_csv(std::ostream& out, const PenetrationResult& r, int digits);
// The same result in one row: every mean and sd, the coefficients, the time constants.
void write_penetration_summary_csv(const std::string& path, const PenetrationResult& r, int digits);
void write_penetration_summary_csv(std::ostream& out, const PenetrationResult& r, int digits);
std::string penetration_summary(const PenetrationResult& r);

} // namespace tumble
