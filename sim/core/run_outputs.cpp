#include "core/run_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "common/error.h"

namespace tumble {

bool CheckpointTrigger::operator()(std::int64_t step) const {
  const bool by_time = period_ > 0 && step % period_ < frame_period_;
  const bool by_wall = wall_interval_s_ > 0 &&
                       std::chrono::duration<double>(Clock::now() - last_written_).count() >= wall_interval_s_;
  return by_time || by_wall || step == last_;
}

// A run's identity: 128 random bits as hex, which its checkpoints carry (a checkpoint of another
// run beside the same log name is never taken for one of this run's, nor removed by it).
std::string new_run_id() {
  std::random_device rd;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%08x%08x%08x%08x", rd(), rd(), rd(), rd());
  return buf;
}

LogHeader make_header(const RunParameters& r, const Simulation& sim, const RunOptions& o) {
  LogHeader h = r.header;
  h.command_line = o.command_line;
  h.run_id = new_run_id();
  // Quantized exposure: contact time to a power of ten at or below the time step; wall heat to a
  // power of ten at or below the temperature precision times the smallest bead's m c.
  const double dt = sim.time_step();
  double smallest_thermal_mass = HUGE_VAL;
  for (double mc : sim.particles().thermal_mass)
    if (mc > 0) smallest_thermal_mass = std::min(smallest_thermal_mass, mc);
  if (!std::isfinite(smallest_thermal_mass)) smallest_thermal_mass = 1;
  auto power_of_ten_below = [](double x) { return std::pow(10.0, std::floor(std::log10(x) + 1e-9)); };
  h.wall_contact_time_precision_s = power_of_ten_below(dt);
  h.wall_heat_precision_j = power_of_ten_below(h.temperature_precision_k * smallest_thermal_mass);
  const Particles& pa = sim.particles();
  pa.in_id_order(pa.radius, h.radius_m);
  pa.in_id_order(pa.species, h.species_of);
  return h;
}

namespace {
// A stop signal seen by any rank stops every rank at the same step (a decomposed run asks the
// others every 16 steps; a lone run at every step).
int stop_signal_agreed(const Simulation& sim) {
  DomainLink* d = sim.domain();
  if (!d) return stop_signal_caught();
  if (sim.step_count() % 16 != 0) return 0;
  return static_cast<int>(d->max(static_cast<double>(stop_signal_caught())));
}
} // namespace

int step_until(Simulation& sim, const std::function<bool()>& done, const std::vector<ScheduledOutput>& outputs) {
  while (!done()) {
    sim.step();
    if (const int sig = stop_signal_agreed(sim)) return sig;
    for (const ScheduledOutput& out : outputs)
      if (out.due(sim.step_count())) out.write();
  }
  return 0;
}

namespace {
// The first double of an array of vectors, or null for an empty one (a decomposed run's ranks
// other than 0 gather nothing): never a member access through a null pointer.
template <class V> auto first_of(V& v) -> decltype(v.data()->data()) { return v.empty() ? nullptr : v.data()->data(); }
} // namespace

void FrameOutput::write(LogGroup group, const Simulation& sim, double time, bool velocities) {
  const Particles& p = sim.particles();
  FrameView f;
  f.step = sim.step_count();
  f.time_s = time;
  f.drum_angle_rad = sim.drum_angle();
  sim.in_id_order(p.position, position_);
  sim.in_id_order(p.temperature, temperature_);
  f.position = first_of(position_);
  f.temperature_k = temperature_.data();
  if (velocities) {
    sim.in_id_order(p.velocity, velocity_);
    sim.in_id_order(p.angular_velocity, angular_velocity_);
    f.velocity = first_of(velocity_);
    f.angular_velocity = first_of(angular_velocity_);
  }
  if (group == LogGroup::run) {
    sim.in_id_order(p.wall_contact_time, wall_contact_time_);
    sim.in_id_order(p.wall_contact_episodes, wall_contact_episodes_);
    sim.in_id_order(p.wall_heat_received, wall_heat_received_);
    f.wall_contact_time = first_of(wall_contact_time_);
    f.wall_contact_episodes = first_of(wall_contact_episodes_);
    f.wall_heat_received = wall_heat_received_.data();
  }
  f.kinetic_energy_j = sim.kinetic_energy();
  f.mean_temperature_k = sim.mean_temperature();
  const auto wall_heat = sim.total_wall_heat();
  f.wall_heat_j.assign(wall_heat.begin(), wall_heat.end());
  f.contacts = static_cast<std::int64_t>(sim.total_contacts());
  f.energy_residual_j = sim.energy_residual();
  if (log_) log_->append(group, f);
  if (const auto id = sim.escaped_bead_id(); id >= 0) {
    std::ostringstream s;
    s << source_ << ": bead " << id << " left the drum at t = " << sim.time() << " s";
    if (const auto b = sim.escaped_bead(); b >= 0 && p.id[static_cast<std::size_t>(b)] == id) {
      const Vec3& x = p.position[static_cast<std::size_t>(b)];
      s << " (position " << x.x() << ", " << x.y() << ", " << x.z() << " m)";
    }
    s << "; the run is stopped (time step too large for the case?)";
    throw InputError(s.str());
  }
}

void Progress::update(double done, std::int64_t steps) {
  if (!line_.due()) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = static_cast<double>(steps - steps0_) / std::max(elapsed, 1e-9);
  const double left = done > done0_ ? elapsed * (total_ - done) / (done - done0_) : 0;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s t = %.3f s (%.1f %%), %.0f steps/s, %.0f s left", phase_, done,
                100 * done / std::max(total_, 1e-30), rate, left);
  line_.show(buf);
}

namespace {
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int sig) { stop_signal = sig; }
} // namespace

void catch_stop_signals() {
  stop_signal = 0;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  // A closed pipe (tumble-sim ... | head) or a closed terminal stops the run as a signal does:
  // a checkpoint, then the line; the run can be resumed.
  std::signal(SIGPIPE, on_stop_signal);
  std::signal(SIGHUP, on_stop_signal);
}
int stop_signal_caught() { return static_cast<int>(stop_signal); }

} // namespace tumble
