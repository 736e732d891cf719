// The time step and its phases. The contact loop runs over the half neighbour list in a fixed
// number of row blocks taken by whichever thread is free; each block adds into its own rows and
// its own window for later beads, summed in block order, so a given seed gives bitwise identical
// runs on any number of threads.
// This file is long (about 500 lines) because the time step's phases share the state and the
// thread team: the kick and drift with the skin check, the neighbour refresh and re-sort (or, in
// a decomposed run, the hooks to the other ranks: core/domain_link.h), the
// contact loop (its named pieces: gathering a row's touching pairs and a bead's wall contacts
// into batches, evaluating them, adding the results to both beads) with its block reduction and
// the beads' wall exposure, and the heat step of every heat channel (the observables are
// core/bed_observables.cpp's); the per-contact
// physics is elsewhere (contact/contact_evaluator.h and contact_batch.h), each formula in its
// function.
#include "core/simulation.h"

#include <sstream>

#include "common/error.h"
#include "log/log_types.h"

#include <algorithm>
#include <cmath>


namespace tumble {

namespace {
// Keeps the two largest values seen (first >= second).
inline void keep_two_largest(double e, double& first, double& second) {
  if (e > first) second = first, first = e;
  else if (e > second) second = e;
}
} // namespace

namespace {
// The contact loop's view of the run's models.
ContactModels contact_models_of(const BedParameters& r) {
  ContactModels m;
  m.tables = &r.tables, m.drum = &r.drum;
  m.clip_attractive_normal_force = r.clip_attractive_normal_force;
  return m;
}
} // namespace

Simulation::Simulation(const BedParameters& parameters, int threads)
    : params_(parameters), threads_(std::max(1, threads)), team_(threads_),
      dt_(params_.time_step_s), contact_loop_(contact_models_of(params_)),
      sort_interval_(params_.sort_interval_steps) {
  beads_.wall_tangential_overlap.width = static_cast<std::size_t>(wall_slot_count(params_.drum));
  gravity_ = params_.gravity;
  neighbors_.configure(params_.max_diameter_m(), params_.neighbor_skin_m, &team_);
  add_heat_channels();
}

// Channel 0 the run's own, then each heat variant's, in the beads' heat fields (their widths).
void Simulation::add_heat_channels() {
  heat_.push_back({"", &params_.heat, {}, {}});
  std::vector<std::string> names{""};
  for (const HeatVariant& v : params_.heat_variants)
    heat_.push_back({v.name, &v.model, {}, {}}), names.push_back(v.name);
  beads_.name_heat_channels(names);
  share_pair_conductances(heat_);
  const std::size_t channels = heat_.size(), species = params_.species.size();
  species_thermal_mass_.assign(species * channels, 0.0);
  for (std::size_t c = 0; c < channels; ++c) {
    const HeatModel& m = *heat_[c].model;
    if (m.dealt())
      dealt_channels_.push_back(c);
    else
      for (std::size_t s = 0; s < species; ++s)
        species_thermal_mass_[s * channels + c] = m.thermal_mass_j_k[s];
  }
}

void Simulation::place_beads(const std::vector<int>& species, const std::vector<Vec3>& position, const std::vector<std::uint32_t>& ids,
                             bool for_checkpoint) {
  const std::size_t n = position.size();
  beads_.resize(n);
  if (!ids.empty())
    std::copy(ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(std::min(n, ids.size())),
              beads_.id.begin());
  for (std::size_t i = 0; i < n; ++i) {
    const int s = species[i];
    const SpeciesParameters& sp = params_.species[static_cast<std::size_t>(s)];
    const double r = sp.radius_m, mass = sp.mass_kg;
    beads_.species[i] = s;
    beads_.position[i] = position[i];
    beads_.radius[i] = r;
    beads_.mass[i] = mass;
    beads_.inverse_mass[i] = 1 / mass;
    beads_.inverse_inertia[i] = 1 / (0.4 * mass * r * r);
    for (std::size_t c = 0; c < heat_.size(); ++c)
      beads_.temperature.at(i, c) = heat_[c].model->initial_temperature_k;
  }
  beads_.owned = n; // (resize: no ξ, no wall touched, no rolling sums)
  neighbors_.clear();
  next_sort_step_ = 0; // the first rebuild sorts
  if (for_checkpoint) return;
  neighbors_.build(beads_.position, beads_.radius);
  compute_forces_and_heat(false);
}

RunCounters Simulation::counters() const {
  RunCounters c;
  c.time = time_, c.step = step_, c.drum_angle = drum_angle_;
  for (const HeatChannel& h : heat_)
    c.channels.push_back(h.name), c.wall_heat.push_back(h.wall_heat);
  c.threads = threads_, c.contacts = contacts_, c.next_sort_step = next_sort_step_;
  return c;
}

void Simulation::restore(const RunCounters& c) {
  time_ = c.time, step_ = c.step, drum_angle_ = c.drum_angle;
  for (std::size_t k = 0; k < heat_.size() && k < c.wall_heat.size(); ++k)
    heat_[k].wall_heat = c.wall_heat[k];
  contacts_ = c.contacts, next_sort_step_ = c.next_sort_step;
}

// ---- the time step -----------------------------------------------------------------------------

// Velocity Verlet: half kick and drift, forces at the new positions, half kick; then heat. The
// second half kick and the heat step are taken bead by bead in the forces' last pass, as soon as a
// bead's sums are complete (the same arithmetic as a pass of their own, without walking the beads
// again).
void Simulation::step() {
  profile_.lap(StepPhase::outputs); // since the last step: its outputs
  kick_and_drift(0.5 * dt_, dt_);
  refresh_neighbors();
  const SecondHalfKick kick{0.5 * dt_, heat_on_ ? dt_ : 0.0};
  compute_forces_and_heat(true, &kick);
  count_wall_heat(kick.dt_heat);
  time_ += dt_;
  ++step_;
  if (state_not_finite_.load(std::memory_order_relaxed)) stop_at_non_finite_state();
  profile_.count_step();
  team_.step_done(); // the team's self-timing (shared or solo); no effect on any result
}

// v += F/m h, omega += tau/I h, then x += v dt, noting each thread's two largest excesses
// e_i = |x_i - x_i(build)| - a_i over the beads' allowances a_i: one pass over the beads.
void Simulation::kick_and_drift(double h, double dt) {
  BeadState& p = beads_;
  const std::size_t n = beads_.owned; // a decomposed run's ghosts move with their owners
  const std::vector<Vec3>& built = neighbors_.build_positions();
  const std::vector<double>& allowance = neighbors_.allowances();
  const bool built_for_these = built.size() == p.size(), uniform = allowance.size() != p.size();
  const double base = neighbors_.base_allowance();
  const std::size_t chunks = bead_chunks();
  member_excess_.resize(chunks);
  team_.run_chunks(chunks, [&](std::size_t m) {
    const std::size_t begin = ThreadTeam::block_begin(n, m, chunks), end = ThreadTeam::block_begin(n, m + 1, chunks);
    // A bead within half its allowance has e <= -a/2 <= -base/2: counted as -base/2 without a root.
    // The kick and drift on the arrays as plain doubles (x, y, z of bead i at 3i..3i+2): one loop
    // the compiler turns into vector instructions.
    double* const v = p.velocity.data()->data();
    double* const w = p.angular_velocity.data()->data();
    double* const x = p.position.data()->data();
    const double* const f = p.force.data()->data();
    const double* const tau = p.torque.data()->data();
    const double* const inverse_mass = p.inverse_mass.data();
    const double* const inverse_inertia = p.inverse_inertia.data();
    int not_finite = 0; // the state's check, as an integer OR the loop keeps in vector registers
    for (std::size_t i = begin; i < end; ++i) {
      const double kick = h * inverse_mass[i], spin_kick = h * inverse_inertia[i];
      for (std::size_t c = 3 * i; c < 3 * i + 3; ++c) {
        v[c] += kick * f[c];
        w[c] += spin_kick * tau[c];
        x[c] += dt * v[c];
        not_finite |= !(std::fabs(x[c]) < 1e30) | !(std::fabs(w[c]) < 1e30);
      }
    }
    if (not_finite) state_not_finite_.store(true, std::memory_order_relaxed);
    double first = -base / 2, second = -base / 2;
    if (built_for_these)
      for (std::size_t i = begin; i < end; ++i) {
        const double d2 = (p.position[i] - built[i]).squaredNorm(), a = uniform ? base : allowance[i];
        if (d2 <= 0.25 * a * a) continue;
        keep_two_largest(std::sqrt(d2) - a, first, second);
      }
    member_excess_[m] = {first, second};
  });
  drum_angle_ += drum_speed_ * dt;
  // A list not built for these beads (a decomposed run: on any rank) counts as closed: one
  // collective call decides.
  if (!built_for_these) member_excess_.assign(1, {HUGE_VAL, HUGE_VAL});
  profile_.lap(StepPhase::kick_and_drift);
}

// A pair that is not in the list was at least R_i + R_j + a_i + a_j apart at the build; it can
// touch only once |d_i| + |d_j| > a_i + a_j, i.e. e_i + e_j > 0: the list holds while the two
// largest excesses sum to at most zero.
bool Simulation::skin_may_be_closed() const {
  double first = -HUGE_VAL, second = -HUGE_VAL;
  for (const auto& d : member_excess_)
    for (double e : d) keep_two_largest(e, first, second);
  if (domain_) domain_->two_largest(first, second); // the two may be on different ranks
  profile_.lap(StepPhase::skin_check);
  return first + second > 0;
}

// The allowances of the next build (docs/architecture.md, sim/neighbor). Beads up to the 99th percentile
// of speed, v_99, get a = skin/2; a faster bead gets a = (skin/2) v / v_99 (capped), so that it
// is expected to use up its allowance no sooner than the bulk uses up skin/2.
void Simulation::neighbor_allowances(std::vector<double>& allowance) {
  const BeadState& p = beads_;
  const std::size_t n = beads_.owned;
  const double base = neighbors_.base_allowance(), cap = neighbors_.max_allowance();
  allowance.assign(n, base);
  if (n < 100 || cap <= base) return;
  speed_scratch_.resize(n);
  for (std::size_t i = 0; i < n; ++i) speed_scratch_[i] = p.velocity[i].squaredNorm();
  const std::size_t k = n - n / 100;
  std::nth_element(speed_scratch_.begin(), speed_scratch_.begin() + static_cast<std::ptrdiff_t>(k), speed_scratch_.end());
  const double v_ref = std::sqrt(speed_scratch_[k]);
  if (!(v_ref > 0)) return;
  for (std::size_t i = 0; i < n; ++i) {
    const double v2 = p.velocity[i].squaredNorm();
    if (v2 > v_ref * v_ref) allowance[i] = std::min(cap, base * std::sqrt(v2) / v_ref);
  }
}

// The second half kick of beads [begin, end); with heat on (dt_heat > 0), the heat step in every
// heat channel.
void Simulation::kick_and_conduct(std::size_t begin, std::size_t end, double h, double dt_heat) {
  BeadState& p = beads_;
  for (std::size_t i = begin; i < end; ++i) {
    p.velocity[i] += (h * p.inverse_mass[i]) * p.force[i];
    p.angular_velocity[i] += (h * p.inverse_inertia[i]) * p.torque[i];
  }
  if (dt_heat > 0) {
    const bool finite = heat_.size() == 1 ? conduct_own(begin, end, dt_heat)
                                          : conduct_channels(begin, end, dt_heat);
    if (!finite)
      state_not_finite_.store(true, std::memory_order_relaxed);
  }
}

// Paper eq. 5 explicitly, m_i c_i dT_i/dt = sum_j Q_ij (m c the channel's model's, per thermal
// class): a bead's temperature after one heat step.
static inline double conducted(double t, double q, double thermal_mass, double dt_heat) {
  return t + dt_heat * q / thermal_mass;
}
// The heat a bead has received from the walls since t = 0, after one heat step.
static inline double received_after(double received, double from_walls, double dt_heat) {
  return received + dt_heat * from_walls;
}
// The state's check of the heat: 0 K < T < 1e30 K; the walls' heat finite.
static inline bool temperature_finite(double t) {
  return t > 0 && t < 1e30;
}
static inline bool received_finite(double received) {
  return std::fabs(received) < 1e30;
}

// One channel's heat step of one bead; true while its state is finite.
static inline bool conduct_bead(double& t, double& received, double q, double from_walls,
                                double thermal_mass, double dt_heat) {
  t = conducted(t, q, thermal_mass, dt_heat);
  received = received_after(received, from_walls, dt_heat);
  return temperature_finite(t) & received_finite(received);
}

// The run's own channel alone (no heat variants): bead after bead in vector lanes (the fields
// are distinct arrays: no element is read after another is written). The heat from the walls
// is this step's for a bead that touches a wall now (BeadState::wall_touching, set by the contact
// loop), none for the others (received + 0: the same value).
bool Simulation::conduct_own(std::size_t begin, std::size_t end, double dt_heat) {
  BeadState& p = beads_;
  const HeatModel& model = *heat_[0].model;
  double* const t = p.temperature.values.data();
  double* const received = p.wall_heat_received.values.data();
  const double* const q = p.heat_flow.values.data();
  const double* const from_walls = p.wall_heat_flow.values.data();
  const double* const thermal_mass = model.thermal_mass_j_k.data();
  const std::int32_t* const species = p.species.data();
  const std::uint8_t* const touching = p.wall_touching.data();
  int finite = 1;
  if (model.dealt()) { // m c per (species, dealt thermal material): physics/heat_model.h
    const std::uint8_t* const dealt = model.dealt_material.data();
    const std::uint32_t* const id = p.id.data();
    const std::size_t materials = model.materials;
#pragma omp simd reduction(& : finite)
    for (std::size_t i = begin; i < end; ++i)
      finite &= conduct_bead(
          t[i], received[i], q[i], touching[i] ? from_walls[i] : 0.0,
          thermal_mass[static_cast<std::size_t>(species[i]) * materials + dealt[id[i]]], dt_heat);
    return finite;
  }
#pragma omp simd reduction(& : finite)
  for (std::size_t i = begin; i < end; ++i)
    finite &= conduct_bead(t[i], received[i], q[i], touching[i] ? from_walls[i] : 0.0,
                           thermal_mass[species[i]], dt_heat);
  return finite;
}

// Every channel, bead by bead, each bead's channels in vector lanes (its values side by side:
// state/bead_fields.h, Channels): each channel's arithmetic the same as alone (conducted,
// received_after), the
// heat from the walls only for a bead touching a wall now, as in conduct_own; then the state's
// check of the temperatures over all of them at once.
bool Simulation::conduct_channels(std::size_t begin, std::size_t end, double dt_heat) {
  BeadState& p = beads_;
  const std::size_t channels = heat_.size();
  std::vector<double> dealt_mass; // a bead's m c in every channel, when some are dealt
  double* const t = p.temperature.values.data();
  double* const received = p.wall_heat_received.values.data();
  const double* const q = p.heat_flow.values.data();
  const double* const from_walls = p.wall_heat_flow.values.data();
  int finite = 1;
  for (std::size_t i = begin; i < end; ++i) {
    const auto species = static_cast<std::size_t>(p.species[i]);
    const double* thermal_mass = species_thermal_mass_.data() + species * channels;
    if (!dealt_channels_.empty()) {
      dealt_mass.assign(thermal_mass, thermal_mass + channels);
      for (const std::size_t c : dealt_channels_)
        dealt_mass[c] = heat_[c].model->thermal_mass(species, p.id[i]);
      thermal_mass = dealt_mass.data();
    }
    const std::size_t at = i * channels;
#pragma omp simd
    for (std::size_t c = 0; c < channels; ++c)
      t[at + c] = conducted(t[at + c], q[at + c], thermal_mass[c], dt_heat);
    if (!p.wall_touching[i])
      continue;
#pragma omp simd reduction(& : finite)
    for (std::size_t c = 0; c < channels; ++c) {
      received[at + c] = received_after(received[at + c], from_walls[at + c], dt_heat);
      finite &= received_finite(received[at + c]);
    }
  }
#pragma omp simd reduction(& : finite)
  for (std::size_t x = begin * channels; x < end * channels; ++x)
    finite &= temperature_finite(t[x]);
  return finite;
}

// The first bead (in log order) whose state is not finite (or whose temperature is not above
// 0 K), named with the quantity: the run stops there, before the state reaches a frame or a
// checkpoint, so the last checkpoint stays a good one to go back to.
void Simulation::stop_at_non_finite_state() const {
  const BeadState& p = beads_;
  std::ptrdiff_t worst = -1;
  std::string what;
  double worst_temperature = 0;
  auto bad = [](const Vec3& v) { return !(v.cwiseAbs().maxCoeff() < 1e30); };
  for (std::size_t i = 0; i < beads_.owned; ++i) {
    std::string q = bad(p.position[i]) ? "position" : bad(p.velocity[i]) ? "velocity" : bad(p.angular_velocity[i]) ? "angular velocity" : "";
    double t = 0;
    for (std::size_t c = 0; c < heat_.size() && q.empty(); ++c) {
      t = p.temperature.at(i, c);
      const std::string in = heat_[c].name.empty() ? "" : " in heat variant " + heat_[c].name;
      q = !(t < 1e30) ? "temperature" + in
          : !(t > 0)  ? "temperature" + in + " (at or below 0 K)"
          : !(std::fabs(p.wall_heat_received.at(i, c)) < 1e30) ? "heat received from the walls" + in
                                                               : "";
    }
    if (q.empty()) continue;
    if (worst < 0 || p.id[i] < p.id[static_cast<std::size_t>(worst)]) worst = static_cast<std::ptrdiff_t>(i), what = q, worst_temperature = t;
  }
  std::ostringstream s;
  s << params_.source << ": the state is not finite at step " << step_ << " (t = " << time_ << " s)";
  if (worst >= 0) {
    const std::size_t i = static_cast<std::size_t>(worst);
    s << ": bead " << p.id[i] << "'s " << what << " is ";
    if (what.rfind("temperature", 0) == 0) s << worst_temperature << " K";
    else if (what == "position") s << p.position[i].x() << ", " << p.position[i].y() << ", " << p.position[i].z();
    else s << "not finite";
  }
  s << "; the run stops (no frame or checkpoint holds it; resume from the last checkpoint with a smaller time step, or "
       "check the materials' values)";
  throw InputError(s.str());
}

// The walls' counters give the heat the beads took from them this step.
void Simulation::count_wall_heat(double dt_heat) {
  if (dt_heat > 0)
    for (HeatChannel& c : heat_)
      for (std::size_t w = 0; w < wall_part_count; ++w) c.wall_heat[w] += dt_heat * c.wall_heat_rate[w];
}

// A decomposed run's ghosts get their owners' new motion at every step, sent before the skin
// check's collective and received after it, so that the two waits for the other ranks overlap; at
// a build the ghosts are then made anew.
void Simulation::refresh_neighbors() {
  if (domain_)
    domain_->post_ghost_motion(beads_), profile_.lap(StepPhase::ghost_motion);
  const bool rebuild_due = skin_may_be_closed();
  if (domain_)
    domain_->finish_ghost_motion(beads_), profile_.lap(StepPhase::ghost_motion);
  if (rebuild_due) refresh_neighbors_now();
}

// A build; the first at or after next_sort_step_ puts the beads in cell order before it (LAMMPS's
// atom_modify sort): neighbours then lie close in memory, and the mixing bed does not scatter them.
// A decomposed run instead moves the beads to their owners, in cell order, and makes the ghosts
// (core/domain_link.h) at every build; the list then holds owned-owned and owned-ghost pairs.
void Simulation::refresh_neighbors_now(bool replicated) {
  if (domain_) {
    DomainBed bed{beads_, neighbors_,
                  [this]() -> std::vector<double>& { return owned_allowances(); }};
    domain_->redistribute(bed, replicated); // allowance_scratch_: owned beads' and ghosts'
    profile_.lap(StepPhase::redistribution);
    const std::size_t n = beads_.size();
    beads_.rolling.assign(n, 0.0);
    beads_.refresh_wall_touching();
    neighbors_.build(beads_.position, beads_.radius, allowance_scratch_, beads_.owned,
                     beads_.id.data());
    profile_.lap(StepPhase::list_build);
    return;
  }
  if (sort_interval_ > 0 && step_ >= next_sort_step_) reorder_beads();
  neighbor_allowances(allowance_scratch_);
  neighbors_.build(beads_.position, beads_.radius, allowance_scratch_);
  profile_.lap(StepPhase::list_build);
}

void Simulation::attach(DomainLink* link, bool replicated) {
  domain_ = link;
  if (replicated) refresh_neighbors_now(true);
}

void Simulation::attach_share(DomainLink* link) {
  domain_ = link;
  refresh_neighbors_now(false);
  compute_forces_and_heat(false);
}

void Simulation::sort_beads() {
  reorder_beads();
  neighbor_allowances(allowance_scratch_);
  neighbors_.build(beads_.position, beads_.radius, allowance_scratch_);
}

// Cell order for every per-bead array, the wall springs and the list's live contacts; the caller
// builds the list next.
void Simulation::reorder_beads() {
  const std::vector<std::uint32_t> order = neighbors_.spatial_order(beads_.position);
  const std::size_t n = order.size();
  std::vector<std::uint32_t> new_of_old(n);
  for (std::size_t i = 0; i < n; ++i) new_of_old[order[i]] = static_cast<std::uint32_t>(i);
  beads_.permute(order);
  beads_.refresh_wall_touching();
  neighbors_.renumber(new_of_old);
  next_sort_step_ = step_ + std::max<std::int64_t>(1, sort_interval_);
}

void Simulation::start_wall_exposure() {
  BeadState& p = beads_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.wall_contact_time[i].fill(0.0);
    for (std::size_t part = 0; part < wall_part_count; ++part)
      p.wall_contact_episodes[i][part] = (p.wall_parts_touching[i] >> part) & 1u;
  }
  std::fill(p.wall_heat_received.values.begin(), p.wall_heat_received.values.end(), 0.0);
}

// The contact loop's phases (core/contact_loop.h), then, in a time step, each block's second
// half kick and heat step; a decomposed run's ghosts hand their whole sums (windows included)
// to their owners before the kick: while the sums travel, every owned bead they do not reach
// finishes its step, then the ones they do (the same arithmetic bead by bead).
void Simulation::compute_forces_and_heat(bool step_exposure, const SecondHalfKick* kick) {
  const ContactBed bed{beads_, neighbors_, beads_.owned, heat_};
  const ContactStep step{dt_, drum_speed_, drum_angle_, gravity_, heat_on_, step_exposure};
  contact_loop_.sum_blocks(team_, bed, step);
  profile_.lap(StepPhase::contacts);
  const std::size_t blocks = ContactLoop::block_count;
  auto add_windows = [&](std::size_t block) { contact_loop_.add_windows(block, bed, heat_on_); };
  auto finish_rows = [&](std::size_t begin, std::size_t end) {
    contact_loop_.finish_rows(begin, end, bed, dt_);
    if (kick) kick_and_conduct(begin, end, kick->h, kick->dt_heat);
  };
  if (domain_) {
    team_.run_chunks(blocks, add_windows);
    profile_.lap(StepPhase::contacts);
    domain_->send_ghost_sums(beads_);
    profile_.lap(StepPhase::ghost_sums);
    const std::vector<std::uint32_t>& receivers = domain_->sum_receivers();
    team_.run_chunks(blocks, [&](std::size_t block) { // each block's rows between the receivers
      const auto [begin, end] = contact_loop_.owned_rows(block, beads_.owned);
      std::size_t i = begin;
      for (auto r = std::lower_bound(receivers.begin(), receivers.end(), begin); r != receivers.end() && *r < end; ++r)
        finish_rows(i, *r), i = *r + 1;
      finish_rows(i, end);
    });
    profile_.lap(StepPhase::kick_and_heat);
    domain_->add_ghost_sums(beads_);
    profile_.lap(StepPhase::ghost_sums);
    for (const std::uint32_t i : receivers) finish_rows(i, i + 1);
  } else {
    team_.run_chunks(blocks, [&](std::size_t block) {
      add_windows(block);
      const auto [begin, end] = contact_loop_.owned_rows(block, beads_.owned);
      finish_rows(begin, end);
    });
  }
  profile_.lap(StepPhase::kick_and_heat);
  contacts_ = contact_loop_.contacts();
  for (std::size_t c = 0; c < heat_.size(); ++c) heat_[c].wall_heat_rate = contact_loop_.wall_heat_rate(c);
}

} // namespace tumble
