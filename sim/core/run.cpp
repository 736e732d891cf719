#include "core/run.h"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>
#include <sstream>
#include <unistd.h>

#include "case/case_loader.h"
#include "case/derived.h"
#include "common/error.h"
#include "common/progress_line.h"
#include "core/checkpoint.h"
#include "core/run_phases.h"
#include "core/simulation.h"
#include "log/checkpoint_file.h"
#include "log/log_reader.h"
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
  h.storage = c.log.mode;
  h.position_precision_m = c.log.position_precision_m;
  h.temperature_precision_k = c.log.temperature_precision_k;
  h.write_velocities = c.log.write_velocities;
  h.wall_exposure = true;
  // Quantized exposure: contact time to a power of ten at or below the time step; wall heat to a
  // power of ten at or below the temperature precision times the smallest bead's m c.
  const double dt = sim.time_step();
  double smallest_thermal_mass = HUGE_VAL;
  for (double mc : sim.particles().thermal_mass)
    if (mc > 0) smallest_thermal_mass = std::min(smallest_thermal_mass, mc);
  if (!std::isfinite(smallest_thermal_mass)) smallest_thermal_mass = 1;
  auto power_of_ten_below = [](double x) { return std::pow(10.0, std::floor(std::log10(x) + 1e-9)); };
  h.wall_contact_time_precision_s = power_of_ten_below(dt);
  h.wall_heat_precision_j = power_of_ten_below(c.log.temperature_precision_k * smallest_thermal_mass);
  h.normal_force_model = std::string("hertz-mindlin (EDEM damping); attractive damped normal force ") +
                         (c.contact.clip_attractive_normal_force ? "clipped at zero" : "kept");
  h.conductance_model = std::string(name_of(conductance_models, c.heat.conductance_model));
  h.drum = {c.drum.inner_diameter_m / 2, c.drum.depth_m, drum_speed_rad_s(c.drum), c.drum.baffle_count,
            c.drum.baffle_height_m, c.drum.baffle_thickness_m};
  h.initial_temperature_k = c.heat.initial_temperature_k;
  const WallSpec& cyl = c.drum.walls[static_cast<std::size_t>(WallPart::cylinder)];
  h.wall_temperature_k = cyl.thermal == WallThermal::fixed ? cyl.temperature_k : c.heat.initial_temperature_k;
  for (const auto& part : wall_parts) h.wall_names.emplace_back(part.name);
  for (const auto& p : c.populations)
    h.species.push_back({p.name, p.name, c.material_of(p).name, c.material_of(p).density_kg_m3});
  const Particles& pa = sim.particles();
  pa.in_id_order(pa.radius, h.radius_m);
  pa.in_id_order(pa.species, h.species_of);
  return h;
}

// A frame in the log's order (bead id), gathered from the simulation's cell order; the view
// points into `buffers`, which must outlive it.
struct FrameBuffers {
  std::vector<Vec3> position, velocity, angular_velocity;
  std::vector<double> temperature, wall_heat_received;
  std::vector<std::array<double, wall_part_count>> wall_contact_time;
  std::vector<std::array<std::uint32_t, wall_part_count>> wall_contact_episodes;
};

FrameView frame_of(const Simulation& sim, double time, bool velocities, FrameBuffers& buffers) {
  const Particles& p = sim.particles();
  FrameView f;
  f.step = sim.step_count();
  f.time_s = time;
  f.drum_angle_rad = sim.drum_angle();
  p.in_id_order(p.position, buffers.position);
  p.in_id_order(p.temperature, buffers.temperature);
  f.position = buffers.position.data()->data();
  f.temperature_k = buffers.temperature.data();
  if (velocities) {
    p.in_id_order(p.velocity, buffers.velocity);
    p.in_id_order(p.angular_velocity, buffers.angular_velocity);
    f.velocity = buffers.velocity.data()->data();
    f.angular_velocity = buffers.angular_velocity.data()->data();
  }
  p.in_id_order(p.wall_contact_time, buffers.wall_contact_time);
  p.in_id_order(p.wall_contact_episodes, buffers.wall_contact_episodes);
  p.in_id_order(p.wall_heat_received, buffers.wall_heat_received);
  f.wall_contact_time = buffers.wall_contact_time.data()->data();
  f.wall_contact_episodes = buffers.wall_contact_episodes.data()->data();
  f.wall_heat_received = buffers.wall_heat_received.data();
  f.kinetic_energy_j = sim.kinetic_energy();
  f.mean_temperature_k = sim.mean_temperature();
  f.wall_heat_j.assign(sim.wall_heat().begin(), sim.wall_heat().end());
  f.contacts = static_cast<std::int64_t>(sim.contact_count());
  f.energy_residual_j = sim.energy_residual();
  return f;
}

void check_inside(const Case& c, const Simulation& sim) {
  if (const auto b = sim.escaped_bead(); b >= 0) {
    const Particles& p = sim.particles();
    const Vec3& x = p.position[static_cast<std::size_t>(b)];
    std::ostringstream s;
    s << c.source_path << ": bead " << p.id[static_cast<std::size_t>(b)] << " left the drum at t = " << sim.time() << " s (position " << x.x()
      << ", " << x.y() << ", " << x.z() << " m); the run is stopped (time step too large for the case?)";
    throw InputError(s.str());
  }
}

// The run's progress: simulated time, rate and time left, on one line (common/progress_line.h).
class Progress {
public:
  Progress(bool quiet, const char* phase, double total) : line_(quiet), phase_(phase), total_(total) {}
  void update(double done, std::int64_t steps) {
    if (!line_.due()) return;
    const double elapsed = seconds_since(start_);
    const double rate = static_cast<double>(steps - steps0_) / std::max(elapsed, 1e-9);
    // Time left at the rate since this process started (a resumed run began at done0_, not 0).
    const double left = done > done0_ ? elapsed * (total_ - done) / (done - done0_) : 0;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s t = %.3f s (%.1f %%), %.0f steps/s, %.0f s left", phase_, done,
                  100 * done / std::max(total_, 1e-30), rate, left);
    line_.show(buf);
  }
  void start(std::int64_t steps, double done) { steps0_ = steps, done0_ = done, start_ = Clock::now(); }
  void finish() { line_.finish(); }

private:
  ProgressLine line_;
  const char* phase_;
  double total_;
  std::int64_t steps0_ = 0;
  double done0_ = 0;
  Clock::time_point start_ = Clock::now();
};


// A busy machine: the share of steps the threads ran as one because that was faster.
std::string busy_note(const Simulation& sim, std::uint64_t solo_steps, std::int64_t steps) {
  const double share = steps > 0 ? static_cast<double>(solo_steps) / static_cast<double>(steps) : 0.0;
  if (sim.threads() == 1 || share < 0.2) return "";
  char buf[96];
  std::snprintf(buf, sizeof buf, ", %.0f %% of steps on one thread: the machine was busy", 100 * share);
  return buf;
}

} // namespace

std::int64_t total_steps_of(const Case& c, double duration, double dt) {
  const auto frame_steps = std::max<std::int64_t>(1, std::llround(c.time.frame_interval_s / dt));
  // A duration of a whole number of frame intervals ends exactly on a frame.
  const double intervals = duration / c.time.frame_interval_s;
  return std::abs(intervals - std::round(intervals)) < 1e-9 * std::max(1.0, intervals) ? std::llround(intervals) * frame_steps
                                                                                      : std::llround(duration / dt);
}

// The rotating, heated phase from the simulation's current step to the duration's end: a frame
// every frame interval, a checkpoint on the case's schedule (and on SIGINT/SIGTERM), the summary.
int tumble_and_heat(const Case& c, Simulation& sim, LogWriter& log, const RunOptions& o, double duration) {
  const double dt = sim.time_step();
  const auto frame_steps = std::max<std::int64_t>(1, std::llround(c.time.frame_interval_s / dt));
  const auto total_steps = total_steps_of(c, duration, dt);
  const std::int64_t first_step = sim.step_count();
  const auto checkpoint_steps = c.checkpoint.interval_s > 0 ? std::max<std::int64_t>(1, std::llround(c.checkpoint.interval_s / dt)) : 0;
  auto last_checkpoint_wall = Clock::now();
  auto checkpoint = [&] {
    write_checkpoint(log.path(), sim.step_count(), checkpoint_records(sim, c.effective_toml, log.frame_count(LogGroup::run), duration));
    last_checkpoint_wall = Clock::now();
  };
  // A fresh run checkpoints at t = 0, just after settling, so that settling is never lost.
  if (first_step == 0 && (checkpoint_steps > 0 || c.checkpoint.wall_interval_s > 0)) checkpoint();
  const auto run_start = Clock::now();
  const std::uint64_t solo_steps_before = sim.solo_steps();
  FrameBuffers frame_buffers;
  Progress progress(o.quiet, "tumbling", duration);
  progress.start(first_step, sim.time());
  double worst_residual = 0;
  stop_signal = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  while (sim.step_count() < total_steps) {
    sim.step();
    if (stop_signal) {
      checkpoint();
      log.close(false);
      std::fprintf(stderr, "tumble-sim: interrupted by signal %d at t = %.4f s; %s holds %zu frames; continue with --resume\n",
                   static_cast<int>(stop_signal), sim.time(), o.log_path.c_str(), log.frame_count(LogGroup::run));
      return 128 + static_cast<int>(stop_signal);
    }
    if (sim.step_count() % frame_steps == 0 || sim.step_count() == total_steps) {
      const double t = static_cast<double>(sim.step_count()) * dt;
      log.append(LogGroup::run, frame_of(sim, t, c.log.write_velocities, frame_buffers));
      check_inside(c, sim);
      double given = 0;
      for (double q : sim.wall_heat()) given += std::abs(q);
      if (given > 0) worst_residual = std::max(worst_residual, std::abs(sim.energy_residual()) / given);
      const bool by_time = checkpoint_steps > 0 && sim.step_count() % checkpoint_steps < frame_steps;
      const bool by_wall = c.checkpoint.wall_interval_s > 0 && seconds_since(last_checkpoint_wall) >= c.checkpoint.wall_interval_s;
      if (by_time || by_wall || sim.step_count() == total_steps) checkpoint();
    }
    progress.update(sim.time(), sim.step_count());
  }
  progress.finish();
  const double run_wall = seconds_since(run_start);
  log.close(true);
  const double n = static_cast<double>(sim.particles().size());
  const auto steps = total_steps - first_step;
  std::fprintf(stderr,
               "tumble-sim: simulated %.4g s in %lld steps of %.3g s, %.1f s wall: %.3g particle-steps/s on %d thread%s "
               "(%zu neighbour-list builds%s); %zu frames in %s; energy balance residual %.2g (relative)\n",
               static_cast<double>(steps) * dt, static_cast<long long>(steps), dt, run_wall,
               n * static_cast<double>(steps) / std::max(run_wall, 1e-9), sim.threads(), sim.threads() == 1 ? "" : "s",
               sim.neighbor_builds(), busy_note(sim, sim.solo_steps() - solo_steps_before, steps).c_str(), log.frame_count(LogGroup::run), o.log_path.c_str(), worst_residual);
  return 0;
}

int run_case(const Case& c, const RunOptions& o) {
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Simulation sim(c, threads);
  const double dt = sim.time_step();
  const double duration = o.duration_s >= 0 ? o.duration_s : c.time.duration_s;

  sim.insert_beads();
  FrameBuffers frame_buffers;
  LogWriter log = LogWriter::create(o.log_path, make_header(c, sim, o), o.overwrite);
  remove_checkpoints(o.log_path); // a new run: no checkpoint of an older one may stay beside it
  stop_signal = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  auto interrupted = [&](const char* phase) {
    log.close(false);
    std::fprintf(stderr, "tumble-sim: interrupted by signal %d during %s at t = %.4f s; %s holds no run frame yet\n",
                 static_cast<int>(stop_signal), phase, sim.time(), o.log_path.c_str());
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
    progress.start(0, 0.0);
    log.append(LogGroup::settling, frame_of(sim, 0.0, false, frame_buffers));
    while (true) {
      sim.step();
      if (stop_signal) return interrupted("settling");
      if (sim.step_count() % settle_frame_steps == 0) {
        log.append(LogGroup::settling, frame_of(sim, sim.time(), false, frame_buffers));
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
    log.append(LogGroup::settling, frame_of(sim, sim.time(), false, frame_buffers));
    check_inside(c, sim);
  }
  const double settle_wall = seconds_since(wall_start);
  const std::int64_t settle_steps = sim.step_count();

  // t = 0: rotation and heating start.
  sim.restore_counters(0.0, 0, 0.0, {});
  sim.start_wall_exposure();
  sim.set_drum_speed(drum_speed_rad_s(c.drum));
  sim.set_heat(c.heat.enabled);
  log.append(LogGroup::run, frame_of(sim, 0.0, c.log.write_velocities, frame_buffers));
  if (!o.quiet)
    std::fprintf(stderr, "tumble-sim: settled in %lld steps (%.1f s wall)\n", static_cast<long long>(settle_steps), settle_wall);
  return tumble_and_heat(c, sim, log, o, duration);
}

} // namespace tumble
