#include "core/run.h"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <omp.h>
#include <sstream>
#include <unistd.h>

#include "case/case_loader.h"
#include "case/derived.h"
#include "common/error.h"
#include "core/simulation.h"
#include "log/log_writer.h"
#include "tumble/version.h"

namespace tumble {
namespace {

volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int sig) { stop_signal = sig; }

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

LogHeader make_header(const Case& c, const Simulation& sim, const RunOptions& o) {
  LogHeader h;
  h.program_version = version_string;
  h.command_line = o.command_line;
  h.case_name = c.name;
  h.case_text = c.effective_toml;
  h.case_values = flatten_case_values(c);
  h.storage = c.log.mode == LogMode::quantized ? LogStorage::quantized : LogStorage::lossless;
  h.position_precision_m = c.log.position_precision_m;
  h.temperature_precision_k = c.log.temperature_precision_k;
  h.write_velocities = c.log.write_velocities;
  h.normal_force_model = std::string("hertz-mindlin (EDEM damping); attractive damped normal force ") +
                         (c.contact.clip_attractive_normal_force ? "clipped at zero" : "kept");
  h.conductance_model = std::string(name_of(conductance_models, c.heat.conductance_model));
  h.drum = {c.drum.inner_diameter_m / 2, c.drum.depth_m, c.drum.speed_rpm * 2 * M_PI / 60, c.drum.baffle_count,
            c.drum.baffle_height_m, c.drum.baffle_thickness_m};
  h.initial_temperature_k = c.heat.initial_temperature_k;
  const WallSpec& cyl = c.drum.walls[static_cast<std::size_t>(WallPart::cylinder)];
  h.wall_temperature_k = cyl.thermal == WallThermal::fixed ? cyl.temperature_k : c.heat.initial_temperature_k;
  for (const auto& part : wall_parts) h.wall_names.emplace_back(part.name);
  for (const auto& p : c.populations)
    h.species.push_back({p.name, p.name, c.material_of(p).name, c.material_of(p).density_kg_m3});
  const Particles& pa = sim.particles();
  h.radius_m = pa.radius;
  h.species_of = pa.species;
  return h;
}

FrameView frame_of(const Simulation& sim, double time, bool velocities) {
  const Particles& p = sim.particles();
  FrameView f;
  f.step = sim.step_count();
  f.time_s = time;
  f.drum_angle_rad = sim.drum_angle();
  f.position = p.position.data()->data();
  f.temperature_k = p.temperature.data();
  if (velocities) {
    f.velocity = p.velocity.data()->data();
    f.angular_velocity = p.angular_velocity.data()->data();
  }
  f.kinetic_energy_j = sim.kinetic_energy();
  f.mean_temperature_k = sim.mean_temperature();
  f.wall_heat_j.assign(sim.wall_heat().begin(), sim.wall_heat().end());
  f.contacts = static_cast<std::int64_t>(sim.contact_count());
  f.energy_residual_j = sim.energy_residual();
  return f;
}

void check_inside(const Case& c, const Simulation& sim) {
  if (const auto b = sim.escaped_bead(); b >= 0) {
    const Vec3& x = sim.particles().position[static_cast<std::size_t>(b)];
    std::ostringstream s;
    s << c.source_path << ": bead " << b << " left the drum at t = " << sim.time() << " s (position " << x.x()
      << ", " << x.y() << ", " << x.z() << " m); the run is stopped (time step too large for the case?)";
    throw InputError(s.str());
  }
}

class Progress {
public:
  Progress(bool quiet, const char* phase, double total) : quiet_(quiet), phase_(phase), total_(total) {}
  void update(double done, std::int64_t steps) {
    if (quiet_ || seconds_since(last_) < 2.0) return;
    last_ = Clock::now();
    const double elapsed = seconds_since(start_);
    const double rate = static_cast<double>(steps - steps0_) / std::max(elapsed, 1e-9);
    const double left = done > 0 ? elapsed * (total_ - done) / done : 0;
    std::fprintf(stderr, "%s%s t = %.3f s (%.1f %%), %.0f steps/s, %.0f s left%s", isatty(2) ? "\r" : "", phase_,
                 done, 100 * done / std::max(total_, 1e-30), rate, left, isatty(2) ? "   " : "\n");
    std::fflush(stderr);
  }
  void start(std::int64_t steps) { steps0_ = steps, start_ = last_ = Clock::now(); }
  void finish() {
    if (!quiet_ && isatty(2)) std::fprintf(stderr, "\n");
  }

private:
  bool quiet_;
  const char* phase_;
  double total_;
  std::int64_t steps0_ = 0;
  Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

} // namespace

int run_case(const Case& c, const RunOptions& o) {
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  Simulation sim(c, threads);
  const DerivedCase derived = derive(c);
  const double dt = sim.time_step();
  const double duration = o.duration_s >= 0 ? o.duration_s : c.time.duration_s;

  sim.insert_beads();
  LogWriter log = LogWriter::create(o.log_path, make_header(c, sim, o), o.overwrite);
  stop_signal = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  auto interrupted = [&](const char* phase) {
    log.close(false);
    std::fprintf(stderr, "tumble-sim: interrupted by signal %d during %s at t = %.4f s; %s holds %zu frames\n",
                 static_cast<int>(stop_signal), phase, sim.time(), o.log_path.c_str(), log.frame_count(LogGroup::run));
    return 128 + static_cast<int>(stop_signal);
  };

  // Settling: the drum still, heat off, until the bed is at rest (after the fall time).
  const auto wall_start = Clock::now();
  {
    double lowest = 0, highest = -1e9;
    for (const auto& x : sim.particles().position) highest = std::max(highest, x.y());
    lowest = -sim.drum().radius;
    const double fall_time = std::sqrt(2 * std::max(0.0, highest - lowest) / std::max(c.gravity_m_s2, 1e-9));
    const auto settle_frame_steps = std::max<std::int64_t>(1, std::llround(c.settling.frame_interval_s / dt));
    const double threshold = c.settling.kinetic_energy_per_bead_j * static_cast<double>(sim.particles().size());
    Progress progress(o.quiet, "settling", c.settling.max_time_s);
    progress.start(0);
    log.append(LogGroup::settling, frame_of(sim, 0.0, false));
    while (true) {
      sim.step();
      if (stop_signal) return interrupted("settling");
      if (sim.step_count() % settle_frame_steps == 0) {
        log.append(LogGroup::settling, frame_of(sim, sim.time(), false));
        check_inside(c, sim);
      }
      progress.update(sim.time(), sim.step_count());
      if (sim.time() >= c.settling.max_time_s) {
        std::fprintf(stderr, "tumble-sim: settling stopped at its time cap %.3g s with %.3g J of kinetic energy per bead\n",
                     c.settling.max_time_s, sim.kinetic_energy() / static_cast<double>(sim.particles().size()));
        break;
      }
      if (sim.time() > fall_time && sim.step_count() % 50 == 0 && sim.kinetic_energy() < threshold) break;
    }
    progress.finish();
    log.append(LogGroup::settling, frame_of(sim, sim.time(), false));
    check_inside(c, sim);
  }
  const double settle_wall = seconds_since(wall_start);
  const std::int64_t settle_steps = sim.step_count();

  // t = 0: rotation and heating start.
  sim.restore_counters(0.0, 0, 0.0, {});
  sim.set_drum_speed(c.drum.speed_rpm * 2 * M_PI / 60);
  sim.set_heat(c.heat.enabled);
  const auto frame_steps = std::max<std::int64_t>(1, std::llround(c.time.frame_interval_s / dt));
  // A duration of a whole number of frame intervals ends exactly on a frame.
  const double intervals = duration / c.time.frame_interval_s;
  const auto total_steps = std::abs(intervals - std::round(intervals)) < 1e-9 * std::max(1.0, intervals)
                               ? std::llround(intervals) * frame_steps
                               : std::llround(duration / dt);
  log.append(LogGroup::run, frame_of(sim, 0.0, c.log.write_velocities));
  const auto run_start = Clock::now();
  Progress progress(o.quiet, "tumbling", duration);
  progress.start(0);
  double worst_residual = 0;
  while (sim.step_count() < total_steps) {
    sim.step();
    if (stop_signal) return interrupted("tumbling");
    if (sim.step_count() % frame_steps == 0 || sim.step_count() == total_steps) {
      const double t = static_cast<double>(sim.step_count()) * dt;
      log.append(LogGroup::run, frame_of(sim, t, c.log.write_velocities));
      check_inside(c, sim);
      double given = 0;
      for (double q : sim.wall_heat()) given += std::abs(q);
      if (given > 0) worst_residual = std::max(worst_residual, std::abs(sim.energy_residual()) / given);
    }
    progress.update(sim.time(), sim.step_count());
  }
  progress.finish();
  const double run_wall = seconds_since(run_start);
  log.close(true);

  const double n = static_cast<double>(sim.particles().size());
  std::fprintf(stderr,
               "tumble-sim: settled in %lld steps (%.1f s wall); simulated %.4g s in %lld steps of %.3g s, %.1f s wall: "
               "%.3g particle-steps/s on %d thread%s (%zu neighbour-list builds); %zu frames in %s; energy balance "
               "residual %.2g (relative)\n",
               static_cast<long long>(settle_steps), settle_wall, duration, static_cast<long long>(total_steps), dt,
               run_wall, n * static_cast<double>(total_steps) / std::max(run_wall, 1e-9), threads,
               threads == 1 ? "" : "s", sim.neighbor_builds(), log.frame_count(LogGroup::run), o.log_path.c_str(), worst_residual);
  (void)derived;
  return 0;
}

} // namespace tumble
