// The time step and its phases. The contact loop runs over the half neighbour list in a fixed
// number of row blocks taken by whichever thread is free; each block adds into its own rows and
// its own window for later beads, summed in block order, so a given seed gives bitwise identical
// runs on any number of threads.
// This file is long (about 580 lines) because the time step's phases share the state and the
// thread team: the kick and drift with the skin check, the neighbour refresh and re-sort (or, in
// a decomposed run, the hooks to the other ranks: core/domain_link.h), the
// contact loop (its named pieces: gathering a row's touching pairs and a bead's wall contacts
// into batches, evaluating them, adding the results to both beads) with its block reduction and
// the beads' wall exposure, and the observables (summed over the ranks); the per-contact physics is elsewhere
// (contact/contact_evaluator.h and contact_batch.h), each formula in its function.
#include "core/simulation.h"

#include <sstream>

#include "common/error.h"

#include <algorithm>
#include <cmath>

#include "case/derived.h"
#include "contact/contact_batch.h"
#include "contact/contact_evaluator.h"
#include "heat/conductance.h"

namespace tumble {

namespace {
// Keeps the two largest values seen (first >= second).
inline void keep_two_largest(double e, double& first, double& second) {
  if (e > first) second = first, first = e;
  else if (e > second) second = e;
}
} // namespace

Simulation::Simulation(const Case& c, int threads)
    : case_(c), threads_(std::max(1, threads)), team_(threads_), dt_(derive(c).time_step_s),
      tables_(make_pair_tables(c)), sort_interval_(c.contact.sort_interval_steps) {
  drum_ = c.drum; // the shared geometry, without the case's packing and walls
  wall_slots_ = wall_slot_count(drum_);
  for (const auto& part : wall_parts) {
    const auto p = static_cast<std::size_t>(part.value);
    wall_fixed_[p] = c.drum.walls[p].thermal == WallThermal::fixed;
    wall_temperature_[p] = c.drum.walls[p].temperature_k;
  }
  gravity_ = Vec3(0, -c.gravity_m_s2, 0);
  double max_d = 0;
  for (const auto& p : c.populations) max_d = std::max(max_d, p.diameter_m);
  neighbors_.configure(max_d, c.contact.neighbor_skin_m, &team_);
}

void Simulation::place_beads(const std::vector<int>& species, const std::vector<Vec3>& position) {
  constexpr double pi = 3.14159265358979323846;
  const std::size_t n = position.size();
  particles_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int s = species[i];
    const Population& pop = case_.populations[static_cast<std::size_t>(s)];
    const Material& m = case_.material_of(pop);
    const double r = pop.diameter_m / 2, mass = m.density_kg_m3 * 4.0 / 3.0 * pi * r * r * r;
    particles_.species[i] = s;
    particles_.position[i] = position[i];
    particles_.radius[i] = r;
    particles_.mass[i] = mass;
    particles_.inverse_mass[i] = 1 / mass;
    particles_.inverse_inertia[i] = 1 / (0.4 * mass * r * r);
    particles_.thermal_mass[i] = std::isnan(m.heat_capacity_j_kgk) ? 0.0 : mass * m.heat_capacity_j_kgk;
    particles_.temperature[i] = case_.heat.initial_temperature_k;
  }
  wall_history_.assign(n * static_cast<std::size_t>(wall_slots_), Vec3::Zero());
  wall_touch_.assign(n, 0);
  rolling_.assign(n, 0.0);
  owned_ = n;
  neighbors_.row_offset.clear();
  neighbors_.build(particles_.position, particles_.radius);
  next_sort_step_ = 0; // the first rebuild sorts
  compute_forces_and_heat(false);
}

void Simulation::restore_counters(double time, std::int64_t step, double drum_angle,
                                  const std::array<double, wall_part_count>& wall_heat) {
  time_ = time, step_ = step, drum_angle_ = drum_angle, wall_heat_ = wall_heat;
  next_sort_step_ = step; // the next build re-sorts (a checkpoint restores its own schedule after this)
}

// ---- the time step -----------------------------------------------------------------------------

// Velocity Verlet: half kick and drift, forces at the new positions, half kick; then heat. The
// second half kick and the heat step are taken bead by bead in the forces' last pass, as soon as a
// bead's sums are complete (the same arithmetic as a pass of their own, without walking the beads
// again).
void Simulation::step() {
  kick_and_drift(0.5 * dt_, dt_);
  refresh_neighbors();
  const SecondHalfKick kick{0.5 * dt_, heat_on_ ? dt_ : 0.0};
  compute_forces_and_heat(true, &kick);
  count_wall_heat(kick.dt_heat);
  time_ += dt_;
  ++step_;
  if (state_not_finite_.load(std::memory_order_relaxed)) stop_at_non_finite_state();
  team_.step_done(); // the team's self-timing (shared or solo); no effect on any result
}

// v += F/m h, omega += tau/I h, then x += v dt, noting each thread's two largest excesses
// e_i = |x_i - x_i(build)| - a_i over the beads' allowances a_i: one pass over the beads.
void Simulation::kick_and_drift(double h, double dt) {
  Particles& p = particles_;
  const std::size_t n = owned_; // a decomposed run's ghosts move with their owners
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
  rebuild_due_ = skin_may_be_closed();
}

// A pair that is not in the list was at least R_i + R_j + a_i + a_j apart at the build; it can
// touch only once |d_i| + |d_j| > a_i + a_j, i.e. e_i + e_j > 0: the list holds while the two
// largest excesses sum to at most zero.
bool Simulation::skin_may_be_closed() const {
  double first = -HUGE_VAL, second = -HUGE_VAL;
  for (const auto& d : member_excess_)
    for (double e : d) keep_two_largest(e, first, second);
  if (domain_) domain_->two_largest(first, second); // the two may be on different ranks
  return first + second > 0;
}

// The allowances of the next build (docs/architecture.md, sim/neighbor). Beads up to the 99th percentile
// of speed, v_99, get a = skin/2; a faster bead gets a = (skin/2) v / v_99 (capped), so that it
// is expected to use up its allowance no sooner than the bulk uses up skin/2.
void Simulation::neighbor_allowances(std::vector<double>& allowance) {
  const Particles& p = particles_;
  const std::size_t n = owned_;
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

// The second half kick of beads [begin, end); with heat on (dt_heat > 0), paper eq. 5
// explicitly, m_i c_i dT_i/dt = sum_j Q_ij.
void Simulation::kick_and_conduct(std::size_t begin, std::size_t end, double h, double dt_heat) {
  Particles& p = particles_;
  int not_finite = 0; // the state's check: 0 K < T < 1e30 K, the walls' heat finite
  for (std::size_t i = begin; i < end; ++i) {
    p.velocity[i] += (h * p.inverse_mass[i]) * p.force[i];
    p.angular_velocity[i] += (h * p.inverse_inertia[i]) * p.torque[i];
    if (dt_heat > 0) {
      p.temperature[i] += dt_heat * p.heat_flow[i] / p.thermal_mass[i];
      p.wall_heat_received[i] += dt_heat * p.wall_heat_flow[i];
      not_finite |= !(p.temperature[i] > 0 && p.temperature[i] < 1e30) | !(std::fabs(p.wall_heat_received[i]) < 1e30);
    }
  }
  if (not_finite) state_not_finite_.store(true, std::memory_order_relaxed);
}

// The first bead (in log order) whose state is not finite (or whose temperature is not above
// 0 K), named with the quantity: the run stops there, before the state reaches a frame or a
// checkpoint, so the last checkpoint stays a good one to go back to.
void Simulation::stop_at_non_finite_state() const {
  const Particles& p = particles_;
  std::ptrdiff_t worst = -1;
  std::string what;
  auto bad = [](const Vec3& v) { return !(v.cwiseAbs().maxCoeff() < 1e30); };
  for (std::size_t i = 0; i < owned_; ++i) {
    std::string q = bad(p.position[i]) ? "position" : bad(p.velocity[i]) ? "velocity" : bad(p.angular_velocity[i]) ? "angular velocity"
                    : !(p.temperature[i] < 1e30) ? "temperature" : !(p.temperature[i] > 0) ? "temperature (at or below 0 K)"
                    : !(std::fabs(p.wall_heat_received[i]) < 1e30) ? "heat received from the walls" : "";
    if (q.empty()) continue;
    if (worst < 0 || p.id[i] < p.id[static_cast<std::size_t>(worst)]) worst = static_cast<std::ptrdiff_t>(i), what = q;
  }
  std::ostringstream s;
  s << case_.source_path << ": the state is not finite at step " << step_ << " (t = " << time_ << " s)";
  if (worst >= 0) {
    const std::size_t i = static_cast<std::size_t>(worst);
    s << ": bead " << p.id[i] << "'s " << what << " is ";
    if (what.rfind("temperature", 0) == 0) s << p.temperature[i] << " K";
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
    for (std::size_t w = 0; w < wall_part_count; ++w) wall_heat_[w] += dt_heat * wall_heat_rate_[w];
}

void Simulation::refresh_neighbors() {
  if (rebuild_due_) refresh_neighbors_now();
  else if (domain_) domain_->update_ghosts(*this);
}

// A build; the first at or after next_sort_step_ puts the beads in cell order before it (LAMMPS's
// atom_modify sort): neighbours then lie close in memory, and the mixing bed does not scatter them.
// A decomposed run instead moves the beads to their owners, in cell order, and makes the ghosts
// (core/domain_link.h) at every build; the list then holds owned-owned and owned-ghost pairs.
void Simulation::refresh_neighbors_now(bool replicated) {
  if (domain_) {
    domain_->redistribute(*this, replicated); // allowance_scratch_: owned beads' and ghosts'
    const std::size_t n = particles_.size();
    rolling_.assign(n, 0.0);
    refresh_wall_touch();
    neighbors_.build(particles_.position, particles_.radius, allowance_scratch_, owned_, particles_.id.data());
    return;
  }
  if (sort_interval_ > 0 && step_ >= next_sort_step_) reorder_beads();
  neighbor_allowances(allowance_scratch_);
  neighbors_.build(particles_.position, particles_.radius, allowance_scratch_);
}

void Simulation::attach(DomainLink* link, bool replicated) {
  domain_ = link;
  if (replicated) refresh_neighbors_now(true);
}

void Simulation::refresh_wall_touch() {
  const std::size_t n = particles_.size(), slots = static_cast<std::size_t>(wall_slots_);
  wall_touch_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t s = 0; s < slots; ++s)
      if (!wall_history_[i * slots + s].isZero(0)) wall_touch_[i] = 1;
}

void Simulation::sort_beads() {
  reorder_beads();
  neighbor_allowances(allowance_scratch_);
  neighbors_.build(particles_.position, particles_.radius, allowance_scratch_);
}

// Cell order for every per-bead array, the wall springs and the list's live contacts; the caller
// builds the list next.
void Simulation::reorder_beads() {
  const std::vector<std::uint32_t> order = neighbors_.spatial_order(particles_.position);
  const std::size_t n = order.size();
  std::vector<std::uint32_t> new_of_old(n);
  for (std::size_t i = 0; i < n; ++i) new_of_old[order[i]] = static_cast<std::uint32_t>(i);
  permute_beads(order);
  refresh_wall_touch();
  neighbors_.renumber(new_of_old);
  next_sort_step_ = step_ + std::max<std::int64_t>(1, sort_interval_);
}

void Simulation::permute_beads(const std::vector<std::uint32_t>& order) {
  const std::size_t slots = static_cast<std::size_t>(wall_slots_);
  particles_.permute(order);
  std::vector<Vec3> springs(order.size() * slots);
  for (std::size_t i = 0; i < order.size(); ++i) std::copy_n(&wall_history_[order[i] * slots], slots, &springs[i * slots]);
  wall_history_.swap(springs);
}

void Simulation::start_wall_exposure() {
  Particles& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.wall_contact_time[i].fill(0.0);
    for (std::size_t part = 0; part < wall_part_count; ++part)
      p.wall_contact_episodes[i][part] = (p.wall_parts_touching[i] >> part) & 1u;
    p.wall_heat_received[i] = 0;
  }
}

void Simulation::compute_forces_and_heat(bool step_exposure, const SecondHalfKick* kick) {
  Particles& p = particles_;
  const bool clip = case_.contact.clip_attractive_normal_force;
  const bool heat = heat_on_;
  const bool cap_whole = tables_.bead_bead.front().cap_whole_tangential_force; // the case's, in every pair's law
  const ConductanceModel model = case_.heat.conductance_model;
  const double dt = dt_, omega_d = drum_speed_;
  const BaffleDirections baffles(drum_, drum_angle_);
  const NeighborList& nl = neighbors_;
  const std::size_t blocks = nl.block_row.size() - 1;
  block_heat_rate_.resize(blocks);
  block_contacts_.resize(blocks);
  if (foreign_.size() < blocks) foreign_.resize(blocks);

  // The rows are cut into fixed blocks (more than threads), taken by whichever thread is free, so
  // a thread slowed by another process on its core does not hold the step up. A block adds into
  // the particles' arrays for the beads of its own rows, and into its own "foreign" window for
  // beads beyond them (j > i: only later rows); after every block is done, each bead sums the
  // windows that cover it in block order. The sums do not depend on which thread ran a block.
  Vec3* const own_force = p.force.data();
  Vec3* const own_torque = p.torque.data();
  double* const own_heat = p.heat_flow.data();
  double* const own_roll = rolling_.data();
  // Cast away const for the history only: each entry belongs to exactly one row, one block.
  Vec3* const history = const_cast<Vec3*>(nl.tangential_overlap.data());
  // The gather's arrays as plain pointers, loaded once rather than at every listed pair.
  const Vec3* const position = p.position.data();
  const double* const radius = p.radius.data();
  const std::int32_t* const species = p.species.data();
  const std::size_t* const row_offset = nl.row_offset.data();
  const std::uint32_t* const partner = nl.neighbor.data();
  auto contact_block = [&](std::size_t block) {
    const std::size_t row_begin = nl.block_row[block], row_end = nl.block_row[block + 1];
    ForeignWindow& far = foreign_[block];
    const std::size_t far_begin = row_end;
    far.reset(row_end, nl.block_window_end[block], heat);
    std::fill(own_force + row_begin, own_force + row_end, Vec3::Zero());
    std::fill(own_torque + row_begin, own_torque + row_end, Vec3::Zero());
    if (heat) std::fill(own_heat + row_begin, own_heat + row_end, 0.0);
    std::fill(own_roll + row_begin, own_roll + row_end, 0.0);
    std::array<double, wall_part_count> rate{};
    std::size_t contacts = 0;
    WallContact wall_contacts[max_wall_slots];

    // A contact's reaction on its partner: directly for a bead of this block, else into the window.
    auto add_to_partner = [&](std::uint32_t j, const ContactResult& c, double q) {
      if (j < row_end) {
        own_force[j] -= c.force, own_torque[j] += c.torque_j, own_roll[j] += c.roll_j;
        if (heat) own_heat[j] -= q;
      } else {
        const std::size_t w = j - far_begin;
        far.force[w] -= c.force, far.torque[w] += c.torque_j, far.roll[w] += c.roll_j;
        if (heat) far.heat[w] -= q;
      }
    };

    // A batch's results: each contact onto i and its reaction onto j; its spring back into the list.
    BeadBeadBatch batch;
    auto evaluate_batch = [&] {
      evaluate_bead_bead(batch, cap_whole, model, heat, dt, clip);
      for (int l = 0; l < batch.size; ++l) {
        const std::uint32_t i = batch.i[l];
        const ContactResult c{batch.force(l), batch.torque_i(l), batch.torque_j(l), batch.roll_i[l], batch.roll_j[l]};
        const double q = heat ? batch.heat[l] : 0.0; // (the batch has no heat flows with heat off)
        own_force[i] += c.force, own_torque[i] += c.torque_i, own_roll[i] += c.roll_i;
        if (heat) own_heat[i] += q;
        add_to_partner(batch.j[l], c, q);
        history[batch.entry[l]] = batch.history(l);
      }
      contacts += static_cast<std::size_t>(batch.size);
      batch.size = 0;
    };

    // Bead-bead contacts (paper eqs. 2-4) of row i into the batch: the row's touching pairs, then
    // their state; a pair that has come apart forgets its spring.
    auto add_touching_pairs = [&](std::size_t i, const BeadMotion& bi, std::size_t pair_row) {
      const Vec3 xi = position[i];
      // The wall springs of a bead that touched a wall are read after its pairs: fetch them now.
      if (wall_touch_[i]) __builtin_prefetch(&wall_history_[i * static_cast<std::size_t>(wall_slots_)]);
      for (std::size_t k = row_offset[i], end = row_offset[i + 1]; k < end;) {
        const int first = batch.size;
        for (; k < end && !batch.full(); ++k) {
          const std::uint32_t j = partner[k];
          const Vec3 d = xi - position[j];
          const double d2 = d.squaredNorm(), reach = bi.radius + radius[j];
          const bool touching = d2 < reach * reach;
          batch.propose(static_cast<std::uint32_t>(i), j, k, d, d2, reach, touching);
          history[k] *= static_cast<double>(static_cast<int>(touching)); // 1 or 0: a store, not a branch
        }
        for (int l = first; l < batch.size; ++l) {
          const std::uint32_t j = batch.j[l];
          const std::size_t pair = pair_row + static_cast<std::size_t>(species[j]);
          batch.complete(l, tables_.bead_bead[pair], tables_.bead_bead_conductance[pair], bi.radius, radius[j], bi.velocity,
                         p.velocity[j], bi.angular_velocity, p.angular_velocity[j], history[batch.entry[l]], p.temperature[i],
                         p.temperature[j]);
        }
        if (batch.full()) evaluate_batch();
      }
    };

    // A wall batch's results onto each bead, its heat also to the wall part's rate; the springs back.
    BeadWallBatch walls;
    auto evaluate_walls = [&] {
      evaluate_bead_wall(walls, cap_whole, model, heat, omega_d, dt, clip);
      for (int l = 0; l < walls.size; ++l) {
        const std::uint32_t i = walls.bead[l];
        own_force[i] += walls.force(l), own_torque[i] += walls.torque(l), own_roll[i] += walls.roll[l];
        if (heat) {
          own_heat[i] += walls.heat[l], p.wall_heat_flow[i] += walls.heat[l];
          rate[static_cast<std::size_t>(walls.part[l])] += walls.heat[l];
        }
        *walls.spring[l] = walls.history(l);
      }
      walls.size = 0;
    };

    // Gravity and the bead-wall contacts of bead i (into the wall batch), one spring slot per
    // wall part; the bead's wall exposure.
    auto add_gravity_and_walls = [&](std::size_t i, const BeadMotion& bi, int si) {
      own_force[i] += p.mass[i] * gravity_;
      p.wall_heat_flow[i] = 0;
      const int found = find_wall_contacts(drum_, baffles, position[i], bi.radius, wall_contacts);
      // Most beads touch no wall, touched none last step and hold no spring: nothing to do.
      if (found == 0 && !wall_touch_[i] && p.wall_parts_touching[i] == 0) return;
      Vec3* const springs = &wall_history_[i * static_cast<std::size_t>(wall_slots_)];
      bool touched[max_wall_slots] = {};
      std::uint8_t parts = 0;
      for (int w = 0; w < found; ++w) {
        const WallContact& wc = wall_contacts[w];
        const WallPart part = wall_part_of_slot(wc.slot);
        const auto pi = static_cast<std::size_t>(part);
        touched[wc.slot] = true;
        walls.add(static_cast<std::uint32_t>(i), part, &springs[wc.slot], tables_.wall(si, part),
                  tables_.bead_wall_conductance[si * wall_part_count + pi], wall_fixed_[pi], wall_temperature_[pi], wc,
                  bi.velocity, bi.angular_velocity, bi.radius, p.temperature[i]);
        if (walls.full()) evaluate_walls();
        parts |= static_cast<std::uint8_t>(1u << pi);
        ++contacts;
      }
      if (step_exposure) {
        accumulate_wall_exposure(parts, p.wall_parts_touching[i], dt, p.wall_contact_time[i], p.wall_contact_episodes[i]);
        p.wall_parts_touching[i] = parts;
      }
      // A wall contact that has ended forgets its spring (only a bead that touched one can hold one).
      if (wall_touch_[i])
        for (int slot = 0; slot < wall_slots_; ++slot)
          if (!touched[slot]) springs[slot].setZero();
      wall_touch_[i] = found > 0;
    };

    for (std::size_t i = row_begin; i < std::min(row_end, owned_); ++i) { // a ghost's row is empty
      const BeadMotion bi{p.velocity[i], p.angular_velocity[i], p.radius[i]};
      const int si = p.species[i];
      add_touching_pairs(i, bi, static_cast<std::size_t>(si) * tables_.species);
      add_gravity_and_walls(i, bi, si);
    }
    evaluate_batch();
    evaluate_walls();
    block_heat_rate_[block] = rate;
    block_contacts_[block] = contacts;
  };
  // Each bead: its own block's sums, then the earlier blocks' windows in order; then rolling
  // friction, each bead's summed magnitude along -omega, limited once; then, in a time step, the
  // second half kick and the heat step.
  auto add_windows = [&](std::size_t block) {
    const std::size_t row_begin = nl.block_row[block], row_end = nl.block_row[block + 1];
    for (std::size_t u = 0; u < block; ++u) {
      const ForeignWindow& far = foreign_[u];
      const std::size_t lo = std::max(row_begin, far.begin), hi = std::min(row_end, far.end);
      for (std::size_t i = lo; i < hi; ++i) {
        own_force[i] += far.force[i - far.begin];
        own_torque[i] += far.torque[i - far.begin];
        own_roll[i] += far.roll[i - far.begin];
        if (heat) own_heat[i] += far.heat[i - far.begin];
      }
    }
  };
  auto finish_block = [&](std::size_t block) {
    const std::size_t row_begin = std::min(nl.block_row[block], owned_), row_end = std::min(nl.block_row[block + 1], owned_);
    for (std::size_t i = row_begin; i < row_end; ++i)
      if (own_roll[i] > 0)
        own_torque[i] += rolling_torque(own_roll[i], spin_state(p.angular_velocity[i], p.inverse_inertia[i], dt));
    if (kick) kick_and_conduct(row_begin, row_end, kick->h, kick->dt_heat);
  };
  team_.run_chunks(blocks, contact_block);
  if (domain_) { // the ghosts' whole sums (windows included) go to their owners before the kick
    team_.run_chunks(blocks, add_windows);
    domain_->return_ghost_sums(*this);
    team_.run_chunks(blocks, finish_block);
  } else {
    team_.run_chunks(blocks, [&](std::size_t block) { add_windows(block), finish_block(block); });
  }

  contacts_ = 0;
  wall_heat_rate_.fill(0);
  for (std::size_t b = 0; b < blocks; ++b) {
    contacts_ += block_contacts_[b];
    for (std::size_t w = 0; w < wall_part_count; ++w) wall_heat_rate_[w] += block_heat_rate_[b][w];
  }
}

// ---- observables -------------------------------------------------------------------------------

double Simulation::kinetic_energy() const {
  const Particles& p = particles_;
  double e = 0;
  for (std::size_t i = 0; i < owned_; ++i)
    e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm() +
         0.5 / p.inverse_inertia[i] * p.angular_velocity[i].squaredNorm();
  return domain_ ? domain_->sum(e) : e;
}

std::size_t Simulation::bead_count() const {
  return domain_ ? static_cast<std::size_t>(domain_->sum(static_cast<std::uint64_t>(owned_))) : owned_;
}

double Simulation::highest_bead() const {
  double y = -HUGE_VAL;
  for (std::size_t i = 0; i < owned_; ++i) y = std::max(y, particles_.position[i].y());
  return domain_ ? domain_->max(y) : y;
}

double Simulation::mean_temperature() const {
  const Particles& p = particles_;
  double s = 0;
  for (std::size_t i = 0; i < owned_; ++i) s += p.temperature[i];
  if (domain_) s = domain_->sum(s);
  const std::size_t n = bead_count();
  return n ? s / static_cast<double>(n) : 0.0;
}

double Simulation::bed_heat_content() const {
  const Particles& p = particles_;
  const double t0 = case_.heat.initial_temperature_k;
  double s = 0;
  for (std::size_t i = 0; i < owned_; ++i) s += p.thermal_mass[i] * (p.temperature[i] - t0);
  return domain_ ? domain_->sum(s) : s;
}

std::size_t Simulation::total_contacts() const {
  return domain_ ? static_cast<std::size_t>(domain_->sum(static_cast<std::uint64_t>(contacts_))) : contacts_;
}

std::array<double, wall_part_count> Simulation::total_wall_heat() const {
  std::array<double, wall_part_count> q = wall_heat_;
  if (domain_) domain_->sum_in_place(q.data(), static_cast<int>(q.size()));
  return q;
}

double Simulation::energy_residual() const {
  double given = 0;
  for (double q : total_wall_heat()) given += q;
  return bed_heat_content() - given;
}

std::ptrdiff_t Simulation::escaped_bead() const {
  const Particles& p = particles_;
  for (std::size_t i = 0; i < owned_; ++i)
    if (!inside_drum(drum_, p.position[i], 0.0)) return static_cast<std::ptrdiff_t>(i);
  return -1;
}

std::int64_t Simulation::escaped_bead_id() const {
  const std::ptrdiff_t b = escaped_bead();
  const double id = b >= 0 ? static_cast<double>(particles_.id[static_cast<std::size_t>(b)]) : -1.0;
  return static_cast<std::int64_t>(domain_ ? domain_->max(id) : id);
}

} // namespace tumble
