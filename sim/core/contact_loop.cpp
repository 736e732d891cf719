// The contact loop's three phases (core/contact_loop.h). A block's pass is a BlockPass: it
// gathers a row's touching pairs (and then the bead's wall contacts) into batches, evaluates a
// batch when it is full, and scatters its results onto both beads; the per-contact physics is in
// contact/contact_evaluator.h and contact_batch.h, each formula in its function. This file is
// long (about 510 lines) because the pass's gather and scatter for pairs and walls, for the
// mechanics and for every heat channel, share one class and its arrays, and the blocks' plan
// (balance, windows) that makes the sums the same on any thread count sits beside them.
#include "core/contact_loop.h"

#include <algorithm>
#include <cmath>

#include "contact/contact_batch.h"
#include "contact/contact_evaluator.h"
#include "walls/drum_walls.h"

namespace tumble {

void ContactLoop::ForeignWindow::reset(std::size_t from, std::size_t to, std::pair<std::size_t, std::size_t> ghosts,
                                       std::size_t heat_channels) {
  begin = from, end = std::max(from, to);
  ghost_begin = ghosts.first, ghost_end = std::max(ghosts.first, ghosts.second);
  force.assign(size(), Vec3::Zero());
  torque.assign(size(), Vec3::Zero());
  roll.assign(size(), 0.0);
  if (heat_channels)
    heat.assign(heat_channels * size(), 0.0); // [slot * channels + c]
}

namespace {

// A heat channel's model, for one pass (its values are the beads' heat fields' channel).
struct ChannelModel {
  const HeatModel* model;
  std::size_t pair_conductance_of; // HeatChannel's
};

// One block's pass: its rows' sums go straight into the beads' arrays, a partner beyond the
// block's rows (j > i: a later row) into the block's window.
class BlockPass {
public:
  BlockPass(const ContactModels& models, const ContactBed& bed, const ContactStep& step,
            const BaffleDirections& baffles, std::size_t row_end, ContactLoop::ForeignWindow& far,
            std::vector<std::array<double, wall_part_count>>& rate,
            std::vector<double>& lane_conductance,
            std::vector<std::array<double, batch_capacity>>& lane_heat)
      : rate(rate), m_(models), bed_(bed), p_(bed.beads), s_(step), baffles_(baffles),
        row_end_(row_end), far_(far), force_(p_.force.data()), torque_(p_.torque.data()),
        roll_(bed.beads.rolling.data()), tangential_overlap_(bed.pairs.tangential_overlaps()),
        position_(p_.position.data()), radius_(p_.radius.data()), species_(p_.species.data()),
        row_offset_(bed.pairs.offsets()), partner_(bed.pairs.partners()),
        cap_whole_(m_.tables->bead_bead.front().cap_whole_tangential_force),
        temperature_(p_.temperature.values.data()), heat_flow_(p_.heat_flow.values.data()),
        wall_heat_flow_(p_.wall_heat_flow.values.data()), lane_heat_(lane_heat),
        lane_conductance_(lane_conductance) {
    for (const HeatChannel& c : bed.heat)
      channels_.push_back({c.model, c.pair_conductance_of});
    rate.assign(channels_.size(), {});
    if (step.heat)
      lane_conductance_.resize(channels_.size() * batch_capacity),
          lane_heat_.resize(channels_.size());
    if (step.heat && channels_.size() > 1) { // heat variants: scatter_pair_heat_across_channels
      prefetch_heat_rows_ = channels_.size() * sizeof(double);
      lane_pair_conductance_.resize(channels_.size() * batch_capacity);
      for (const ChannelModel& c : channels_)
        conductance_at_.push_back(c.pair_conductance_of * batch_capacity);
    }
  }

  // The block's rows' sums to zero, and its window (later owned beads [row_end, window_end),
  // the ghosts it touches) made empty.
  void clear_rows(std::size_t row_begin, std::size_t window_end, std::pair<std::size_t, std::size_t> ghosts);
  // Gravity, then row i's bead-bead contacts, then bead i's wall contacts.
  void gather_bead(std::size_t i) {
    const BeadMotion bi{p_.velocity[i], p_.angular_velocity[i], p_.radius[i]};
    const int si = p_.species[i];
    gather_pairs(i, bi, static_cast<std::size_t>(si) * m_.tables->species);
    gather_walls(i, bi, si);
  }
  void flush() { scatter_pairs(), scatter_walls(); }

  std::vector<std::array<double, wall_part_count>>& rate; // W from each wall part, per heat channel
  std::size_t contacts = 0;

private:
  void gather_pairs(std::size_t i, const BeadMotion& bi, std::size_t pair_row);
  void scatter_pairs();
  void add_to_partner(std::uint32_t j, const ContactResult& c);
  void scatter_pair_heat();
  void scatter_pair_heat_across_channels();
  void gather_walls(std::size_t i, const BeadMotion& bi, int si);
  void scatter_walls();
  void scatter_wall_heat();
  // Each lane's place in a heat model's tables when its classes are not the species (dealt
  // thermal materials, physics/heat_model.h): from the beads' species and ids, into lane_place_.
  void place_pairs_in(const HeatModel& h);
  void place_walls_in(const HeatModel& h);

  const ContactModels& m_;
  const ContactBed& bed_;
  BeadState& p_;
  const ContactStep& s_;
  const BaffleDirections& baffles_;
  const std::size_t row_end_;
  ContactLoop::ForeignWindow& far_;
  // The arrays as plain pointers, loaded once rather than at every listed pair.
  Vec3* const force_;
  Vec3* const torque_;
  double* const roll_;
  std::vector<ChannelModel> channels_;
  Vec3* const tangential_overlap_; // each entry belongs to exactly one row, one block
  const Vec3* const position_;
  const double* const radius_;
  const std::int32_t* const species_;
  const std::size_t* const row_offset_;
  const std::uint32_t* const partner_;
  const bool cap_whole_; // the case's Coulomb choice, in every pair's law
  BeadBeadBatch pairs_;
  BeadWallBatch walls_;
  WallContact wall_contacts_[max_wall_slots];
  std::uint32_t lane_place_[batch_capacity];
  // The heat fields, every channel of a bead side by side ([bead * channels + c]: Channels).
  const double* const temperature_;
  double* const heat_flow_;
  double* const wall_heat_flow_;
  std::size_t prefetch_heat_rows_ = 0; // bytes of a bead's temperatures to fetch ahead (0: none)
  std::vector<double> lane_pair_conductance_; // with variants: each lane's K in every channel,
                                              // [lane * channels + c]
  std::vector<std::size_t>
      conductance_at_; // channel c's K of lane l: lane_conductance_[conductance_at_[c] + l]
  std::vector<std::array<double, batch_capacity>>& lane_heat_; // each heat channel's flows of a batch (pairs or walls)
  std::vector<double>& lane_conductance_; // [c * batch_capacity + lane]: the batch's K, in each
                                          // channel that computes its own
};

void BlockPass::clear_rows(std::size_t row_begin, std::size_t window_end, std::pair<std::size_t, std::size_t> ghosts) {
  far_.reset(row_end_, window_end, ghosts, s_.heat ? channels_.size() : 0);
  std::fill(force_ + row_begin, force_ + row_end_, Vec3::Zero());
  std::fill(torque_ + row_begin, torque_ + row_end_, Vec3::Zero());
  const std::size_t channels = channels_.size();
  if (s_.heat)
    std::fill(heat_flow_ + row_begin * channels, heat_flow_ + row_end_ * channels, 0.0);
  std::fill(roll_ + row_begin, roll_ + row_end_, 0.0);
}

// Bead-bead contacts (paper eqs. 2-4) of row i into the batch: the row's touching pairs, then
// their state; a pair that has come apart forgets its ξ.
void BlockPass::gather_pairs(std::size_t i, const BeadMotion& bi, std::size_t pair_row) {
  const Vec3 xi = position_[i];
  // The wall ξ of a bead that touched a wall are read after its pairs: fetch them now.
  if (p_.wall_touching[i])
    __builtin_prefetch(p_.wall_tangential_overlap.of(i));
  for (std::size_t k = row_offset_[i], end = row_offset_[i + 1]; k < end;) {
    const int first = pairs_.size;
    for (; k < end && !pairs_.full(); ++k) {
      const std::uint32_t j = partner_[k];
      const Vec3 d = xi - position_[j];
      const double d2 = d.squaredNorm(), reach = bi.radius + radius_[j];
      const bool touching = d2 < reach * reach;
      pairs_.propose(static_cast<std::uint32_t>(i), j, k, d, d2, reach, touching);
      tangential_overlap_[k] *= static_cast<double>(static_cast<int>(touching)); // 1 or 0: a store, not a branch
    }
    for (int l = first; l < pairs_.size; ++l) {
      const std::uint32_t j = pairs_.j[l];
      // With heat variants, the partner's temperatures in every channel are read when the batch
      // is scattered (scatter_pair_heat_across_channels): fetch their lines now.
      if (prefetch_heat_rows_)
        for (std::size_t b = 0; b < prefetch_heat_rows_; b += 64)
          __builtin_prefetch(reinterpret_cast<const char*>(temperature_ + j * channels_.size()) +
                             b);
      const std::size_t pair = pair_row + static_cast<std::size_t>(species_[j]);
      pairs_.complete(l, pair, m_.tables->bead_bead[pair], bi.radius, radius_[j], bi.velocity, p_.velocity[j],
                      bi.angular_velocity, p_.angular_velocity[j], tangential_overlap_[pairs_.entry[l]]);
    }
    if (pairs_.full()) scatter_pairs();
  }
}

// A batch evaluated, and its results: each contact onto i and its reaction onto j; its ξ back
// into the list; then, with heat on, each heat channel's flows.
void BlockPass::scatter_pairs() {
  evaluate_bead_bead(pairs_, cap_whole_, s_.dt, m_.clip_attractive_normal_force);
  for (int l = 0; l < pairs_.size; ++l) {
    const std::uint32_t i = pairs_.i[l];
    const ContactResult c{pairs_.force(l), pairs_.torque_i(l), pairs_.torque_j(l), pairs_.roll_i[l], pairs_.roll_j[l]};
    force_[i] += c.force, torque_[i] += c.torque_i, roll_[i] += c.roll_i;
    add_to_partner(pairs_.j[l], c);
    tangential_overlap_[pairs_.entry[l]] = pairs_.tangential_overlap(l);
  }
  if (s_.heat) scatter_pair_heat();
  contacts += static_cast<std::size_t>(pairs_.size);
  pairs_.size = 0;
}

// A contact's reaction on its partner: directly for a bead of this block, else into the window.
void BlockPass::add_to_partner(std::uint32_t j, const ContactResult& c) {
  if (j < row_end_) {
    force_[j] -= c.force, torque_[j] += c.torque_j, roll_[j] += c.roll_j;
  } else {
    const std::size_t w = far_.slot(j);
    far_.force[w] -= c.force, far_.torque[w] += c.torque_j, far_.roll[w] += c.roll_j;
  }
}

// Each heat channel's flows of the batch, q = K_ij (T_j - T_i) into i and -q into j (or its
// window); each contact's K computed once for the channels that share it, in vector lanes across
// the batch. The run's own channel alone: its flows across the lanes too (pair_heat_flows), then
// added lane by lane.
void BlockPass::scatter_pair_heat() {
  const std::size_t channels = channels_.size();
  // With heat variants, the lanes' √δ once for every K computed (a K per law and coefficients).
  double sqrt_overlap[batch_capacity];
  const double* const roots = channels > 1 ? sqrt_overlap : nullptr;
  if (roots) {
#pragma omp simd
    for (int l = 0; l < pairs_.size; ++l)
      sqrt_overlap[l] = std::sqrt(pairs_.overlap[l]);
  }
  for (std::size_t k = 0; k < channels; ++k) {
    const ChannelModel& c = channels_[k];
    if (c.pair_conductance_of != k)
      continue;
    double* const conductance = lane_conductance_.data() + k * batch_capacity;
    const double* const coefficient = c.model->bead_bead_conductance.data();
    if (c.model->dealt()) {
      place_pairs_in(*c.model);
      pair_conductances_at(pairs_, c.model->conductance_model, coefficient, lane_place_,
                           conductance, roots);
    } else {
      pair_conductances(pairs_, c.model->conductance_model, coefficient, conductance, roots);
    }
  }
  if (channels > 1)
    return scatter_pair_heat_across_channels();
  double* const q = lane_heat_[0].data();
  pair_heat_flows(pairs_, lane_conductance_.data(), temperature_, q);
  for (int l = 0; l < pairs_.size; ++l) {
    const std::uint32_t i = pairs_.i[l], j = pairs_.j[l];
    heat_flow_[i] += q[l];
    if (j < row_end_)
      heat_flow_[j] -= q[l];
    else
      far_.heat[far_.slot(j)] -= q[l];
  }
}

// With heat variants: lane by lane, each contact's flows in every channel in vector lanes (a
// bead's channels are side by side), each the same arithmetic as pair_heat_flows and added into
// the same sums in the same lane order as the run's own alone.
void BlockPass::scatter_pair_heat_across_channels() {
  const std::size_t channels = channels_.size();
  double* const conductance = lane_pair_conductance_.data(); // [lane * channels + c]
  for (std::size_t k = 0; k < channels; ++k) {
    const double* const of = lane_conductance_.data() + conductance_at_[k];
    for (int l = 0; l < pairs_.size; ++l)
      conductance[static_cast<std::size_t>(l) * channels + k] = of[l];
  }
  for (int l = 0; l < pairs_.size; ++l) {
    const std::uint32_t i = pairs_.i[l], j = pairs_.j[l];
    const double* const k_ij = conductance + static_cast<std::size_t>(l) * channels;
    const double* const t_i = temperature_ + i * channels;
    const double* const t_j = temperature_ + j * channels;
    double* const q_i = heat_flow_ + i * channels;
    double* const q_j =
        j < row_end_ ? heat_flow_ + j * channels : far_.heat.data() + far_.slot(j) * channels;
#pragma omp simd
    for (std::size_t c = 0; c < channels; ++c) {
      const double q = k_ij[c] * (t_j[c] - t_i[c]); // paper eq. 4
      q_i[c] += q, q_j[c] -= q;
    }
  }
}

// Gravity and the bead-wall contacts of bead i (into the wall batch), one ξ slot per wall; the
// bead's wall exposure.
void BlockPass::gather_walls(std::size_t i, const BeadMotion& bi, int si) {
  force_[i] += p_.mass[i] * s_.gravity;
  const int found = find_wall_contacts(*m_.drum, baffles_, position_[i], bi.radius, wall_contacts_);
  // Most beads touch no wall, touched none last step and hold no ξ: nothing to do.
  if (found == 0 && !p_.wall_touching[i] && p_.wall_parts_touching[i] == 0)
    return;
  Vec3* const overlaps = p_.wall_tangential_overlap.of(i);
  // The bead's heat from the walls this step, in every channel: only a bead touching a wall
  // now has any (wall_touching below; the heat step reads it for those alone).
  if (found > 0)
    for (std::size_t c = 0; c < channels_.size(); ++c)
      wall_heat_flow_[i * channels_.size() + c] = 0;
  bool touched[max_wall_slots] = {};
  std::uint8_t parts = 0;
  for (int w = 0; w < found; ++w) {
    const WallContact& wc = wall_contacts_[w];
    const WallPart part = wall_part_of_slot(wc.slot);
    const auto pi = static_cast<std::size_t>(part);
    touched[wc.slot] = true;
    walls_.add(static_cast<std::uint32_t>(i), si, part, &overlaps[wc.slot], m_.tables->wall(si, part), wc, bi.velocity,
               bi.angular_velocity, bi.radius);
    if (walls_.full()) scatter_walls();
    parts |= static_cast<std::uint8_t>(1u << pi);
    ++contacts;
  }
  if (s_.step_exposure) {
    accumulate_wall_exposure(parts, p_.wall_parts_touching[i], s_.dt, p_.wall_contact_time[i], p_.wall_contact_episodes[i]);
    p_.wall_parts_touching[i] = parts;
  }
  // A wall contact that has ended forgets its ξ (only a bead that touched one can hold one).
  if (p_.wall_touching[i])
    for (std::size_t slot = 0; slot < p_.wall_tangential_overlap.width; ++slot)
      if (!touched[slot]) overlaps[slot].setZero();
  p_.wall_touching[i] = found > 0;
}

// A wall batch evaluated, and its results onto each bead; the ξ back into their slots; then, with
// heat on, each heat channel's flows.
void BlockPass::scatter_walls() {
  evaluate_bead_wall(walls_, cap_whole_, s_.drum_speed, s_.dt, m_.clip_attractive_normal_force);
  for (int l = 0; l < walls_.size; ++l) {
    const std::uint32_t i = walls_.bead[l];
    force_[i] += walls_.force(l), torque_[i] += walls_.torque(l), roll_[i] += walls_.roll[l];
    *walls_.overlap_slot[l] = walls_.tangential_overlap(l);
  }
  if (s_.heat) scatter_wall_heat();
  walls_.size = 0;
}

// A lane's class pair, class_i * classes + class_j, each class species * materials + the bead's
// dealt material (looked up by its id: the same on any thread count and rank layout).
void BlockPass::place_pairs_in(const HeatModel& h) {
  const std::uint32_t* const id = p_.id.data();
  for (int l = 0; l < pairs_.size; ++l) {
    const std::uint32_t i = pairs_.i[l], j = pairs_.j[l];
    const std::size_t ci = h.thermal_class(static_cast<std::size_t>(species_[i]), id[i]);
    const std::size_t cj = h.thermal_class(static_cast<std::size_t>(species_[j]), id[j]);
    lane_place_[l] = static_cast<std::uint32_t>(ci * h.classes + cj);
  }
}

// A wall lane's class and part, class * wall_part_count + part.
void BlockPass::place_walls_in(const HeatModel& h) {
  const std::uint32_t* const id = p_.id.data();
  for (int l = 0; l < walls_.size; ++l) {
    const std::uint32_t i = walls_.bead[l];
    const std::size_t ci = h.thermal_class(static_cast<std::size_t>(species_[i]), id[i]);
    lane_place_[l] = static_cast<std::uint32_t>(ci * wall_part_count + static_cast<std::size_t>(walls_.part[l]));
  }
}

// Each heat channel's flows of the wall batch (wall_heat_flows) into the bead, its heat from the
// walls, and the wall part's rate: computed channel by channel, added lane by lane across the
// channels (each sum in lane order, as for the pairs: scatter_pair_heat).
void BlockPass::scatter_wall_heat() {
  const std::size_t channels = channels_.size();
  for (std::size_t k = 0; k < channels; ++k) {
    const HeatModel& h = *channels_[k].model;
    if (h.dealt()) place_walls_in(h);
    wall_heat_flows(walls_, h.conductance_model, h.bead_wall_conductance.data(),
                    h.wall_fixed.data(), h.wall_temperature_k.data(), temperature_ + k,
                    lane_heat_[k].data(), h.dealt() ? lane_place_ : nullptr, channels);
  }
  for (int l = 0; l < walls_.size; ++l) {
    const std::uint32_t i = walls_.bead[l];
    const auto part = static_cast<std::size_t>(walls_.part[l]);
    for (std::size_t k = 0; k < channels; ++k) {
      const double q = lane_heat_[k][l];
      heat_flow_[i * channels + k] += q, wall_heat_flow_[i * channels + k] += q;
      rate[k][part] += q;
    }
  }
}

} // namespace

void ContactLoop::sum_blocks(ThreadTeam& team, const ContactBed& bed, const ContactStep& step) {
  plan_for(bed.pairs, bed.owned);
  const std::size_t blocks = block_count;
  block_heat_rate_.resize(blocks);
  block_contacts_.resize(blocks);
  foreign_.resize(blocks);
  block_lane_conductance_.resize(blocks);
  block_lane_heat_.resize(blocks);
  const BaffleDirections baffles(*models_.drum, step.drum_angle);
  team.run_chunks(blocks, [&](std::size_t block) {
    const std::size_t row_begin = block_row_[block], row_end = block_row_[block + 1];
    BlockPass pass(models_, bed, step, baffles, row_end, foreign_[block], block_heat_rate_[block], block_lane_conductance_[block],
                   block_lane_heat_[block]);
    pass.clear_rows(row_begin, window_end_[block], ghost_window_[block]);
    for (std::size_t i = row_begin; i < std::min(row_end, bed.owned); ++i) pass.gather_bead(i); // a ghost's row is empty
    pass.flush();
    block_contacts_[block] = pass.contacts;
  });
}

// Each bead of the block: the earlier blocks' windows that cover it, in block order.
void ContactLoop::add_windows(std::size_t block, const ContactBed& bed, bool heat) const {
  BeadState& p = bed.beads;
  const std::size_t row_begin = block_row_[block], row_end = block_row_[block + 1];
  for (std::size_t u = 0; u < block; ++u) {
    const ForeignWindow& far = foreign_[u];
    // The window's two spans (later owned beads, ghosts) where they cover this block's rows.
    const std::size_t span_begin[2] = {far.begin, far.ghost_begin}, span_end[2] = {far.end, far.ghost_end};
    for (int span = 0; span < 2; ++span) {
      const std::size_t lo = std::max(row_begin, span_begin[span]), hi = std::min(row_end, span_end[span]);
      if (lo >= hi) continue;
      const std::size_t at = far.slot(lo); // bead i's sums at at + (i - lo)
      for (std::size_t i = lo; i < hi; ++i) {
        p.force[i] += far.force[at + i - lo];
        p.torque[i] += far.torque[at + i - lo];
        bed.beads.rolling[i] += far.roll[at + i - lo];
      }
      if (!heat) continue;
      const std::size_t channels = bed.heat.size(); // every channel of beads [lo, hi), side by side
      double* const q = p.heat_flow.values.data() + lo * channels;
      const double* const from = far.heat.data() + at * channels;
      for (std::size_t x = 0; x < (hi - lo) * channels; ++x)
        q[x] += from[x];
    }
  }
}

std::pair<std::size_t, std::size_t> ContactLoop::owned_rows(std::size_t block, std::size_t owned) const {
  return {std::min(block_row_[block], owned), std::min(block_row_[block + 1], owned)};
}

// Rolling friction: each bead's summed magnitude along -omega, limited once (contact_law.h).
void ContactLoop::finish_rows(std::size_t row_begin, std::size_t row_end, const ContactBed& bed, double dt) const {
  BeadState& p = bed.beads;
  for (std::size_t i = row_begin; i < row_end; ++i)
    if (bed.beads.rolling[i] > 0)
      p.torque[i] += rolling_torque(bed.beads.rolling[i],
                                    spin_state(p.angular_velocity[i], p.inverse_inertia[i], dt));
}

std::size_t ContactLoop::contacts() const {
  std::size_t n = 0;
  for (std::size_t c : block_contacts_) n += c;
  return n;
}

std::array<double, wall_part_count> ContactLoop::wall_heat_rate(std::size_t channel) const {
  std::array<double, wall_part_count> rate{};
  for (const auto& block : block_heat_rate_)
    for (std::size_t w = 0; w < wall_part_count; ++w) rate[w] += block[channel][w];
  return rate;
}

// ---- the blocks --------------------------------------------------------------------------------

void ContactLoop::plan_for(const NeighborList& list, std::size_t owned) {
  owned = std::min(owned, list.rows());
  if (planned_build_ == list.generation() && block_row_.size() == block_count + 1) {
    if (windows_owned_ != owned) set_windows(list, owned); // a restored rank's blocks, planned before it knew its beads
    return;
  }
  balance(list);
  set_windows(list, owned);
  planned_build_ = list.generation();
}

void ContactLoop::restore_blocks(const NeighborList& list, std::vector<std::size_t> block_rows) {
  balance(list);
  planned_build_ = list.generation();
  if (block_rows.size() == block_row_.size() && block_rows.front() == 0 && block_rows.back() == list.rows() &&
      std::is_sorted(block_rows.begin(), block_rows.end())) {
    block_row_ = std::move(block_rows);
  }
  set_windows(list, list.rows()); // set anew by the first pass if some rows are ghosts'
}

// Split the rows so that each block gets as much work, counted as 2 per bead (integration,
// walls) + 1 per entry + 3 per entry in contact (its ξ is live): measured costs of the contact
// loop, rounded.
void ContactLoop::balance(const NeighborList& list) {
  const std::size_t blocks = block_count, n = list.rows();
  const std::size_t* const offset = list.offsets();
  const Vec3* const overlap = list.tangential_overlaps();
  block_row_.assign(blocks + 1, n);
  block_row_[0] = 0;
  std::vector<std::size_t>& row_work = row_work_; // cumulative; kept, so a build allocates nothing
  row_work.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t w = 2 + (offset[i + 1] - offset[i]);
    for (std::size_t k = offset[i]; k < offset[i + 1]; ++k) w += overlap[k].isZero(0) ? 0 : 3;
    row_work[i + 1] = row_work[i] + w;
  }
  for (std::size_t b = 1; b < blocks; ++b) {
    const std::size_t target = row_work[n] * b / blocks;
    const auto at = std::lower_bound(row_work.begin(), row_work.end(), target) - row_work.begin();
    block_row_[b] = std::clamp(static_cast<std::size_t>(at), block_row_[b - 1], n);
  }
}

// Each block's window: its rows' partners beyond its rows (a row's partners are sorted), the
// owned ones up to window_end_, the ghosts (index >= owned) in ghost_window_.
void ContactLoop::set_windows(const NeighborList& list, std::size_t owned) {
  const std::size_t blocks = block_row_.size() - 1;
  const std::size_t* const offset = list.offsets();
  const std::uint32_t* const partner = list.partners();
  window_end_.assign(blocks, 0);
  ghost_window_.assign(blocks, {owned, owned});
  for (std::size_t b = 0; b < blocks; ++b) {
    std::size_t end = block_row_[b + 1], ghost_lo = SIZE_MAX, ghost_hi = 0;
    for (std::size_t i = block_row_[b]; i < block_row_[b + 1]; ++i) {
      const std::uint32_t* const first = partner + offset[i];
      const std::uint32_t* const last = partner + offset[i + 1];
      const std::uint32_t* const ghosts = std::lower_bound(first, last, owned);
      if (ghosts > first) end = std::max<std::size_t>(end, ghosts[-1] + 1u);
      if (ghosts < last) ghost_lo = std::min<std::size_t>(ghost_lo, *ghosts), ghost_hi = std::max<std::size_t>(ghost_hi, last[-1] + 1u);
    }
    window_end_[b] = end;
    if (ghost_lo < ghost_hi) ghost_window_[b] = {std::max(ghost_lo, block_row_[b + 1]), ghost_hi};
  }
  windows_owned_ = owned;
}

} // namespace tumble
