#pragma once
// The DEM state of one run and its time step. Mechanics (Hertz-Mindlin, rolling friction, the
// rotating baffled drum) and contact heat conduction are computed in one contact loop; the heat
// in every heat channel (core/heat_channel.h): the run's own model and each heat variant's, on
// the one trajectory.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <vector>

#include "common/thread_team.h"
#include "contact/contact_law.h"
#include "core/contact_loop.h"
#include "core/domain_link.h"
#include "core/heat_channel.h"
#include "core/pair_tables.h"
#include "core/run_counters.h"
#include "core/run_parameters.h"
#include "core/step_profile.h"
#include "neighbor/neighbor_list.h"
#include "state/bead_state.h"
#include "walls/drum_walls.h"

namespace tumble {

class Simulation {
public:
  // The bed's parameters are copied: the simulation holds what it needs. The schedule and the
  // log's header (RunParameters' own part) stay with the run that drives it (core/run.cpp).
  Simulation(const BedParameters& parameters, int threads);
  Simulation(const Simulation&) = delete; // the contact loop points into it
  Simulation& operator=(const Simulation&) = delete;

  // Places the case's populations at random, without overlap, randomly mixed, in the lower part
  // of the still drum (seeded: the same seed gives the same beds). Returns every bead's species
  // in log order. With `split` (a decomposed run's link), the sub-domains are cut from the bed's
  // positions and only this rank's beads are placed here, with their log numbers: every rank
  // finds the same positions (about 40 B a bead while inserting) but holds the state of its own
  // beads alone; attach_share() then makes the ghosts.
  std::vector<std::int32_t> insert_beads(DomainLink* split = nullptr);
  // Places beads explicitly (tests): species per bead, positions; velocities zero; log numbers
  // `ids` (empty: 0, 1, ...); then the neighbour list and this step's sums, unless
  // `for_checkpoint` (the caller restores both from a checkpoint next, or attach_share makes them).
  void place_beads(const std::vector<int>& species, const std::vector<Vec3>& position, const std::vector<std::uint32_t>& ids = {},
                   bool for_checkpoint = false);

  void step(); // one time step: the phases in order, each a call

  // Drum and heat switches: during settling the drum is still and heat is off.
  void set_drum_speed(double rad_s) { drum_speed_ = rad_s; }
  void set_heat(bool on) { heat_on_ = on; }
  // Gravity as a vector (the case gives its magnitude along -y; verification tests turn it).
  void set_gravity(const Vec3& g) { gravity_ = g; }

  // The state: the bead store, the heat channels over it (0 the run's own, 1.. its heat variants
  // in parameters().heat_variants' order), the clock. The bed's observables are functions of
  // these (core/bed_observables.h).
  BeadState& beads() { return beads_; }
  const BeadState& beads() const { return beads_; }
  const std::vector<HeatChannel>& heat_channels() const { return heat_; }
  const BedParameters& parameters() const { return params_; }
  double time_step() const { return dt_; }
  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  double drum_angle() const { return drum_angle_; }

  // How the steps went: this rank's contacts now, the list's builds, the threads, the steps the
  // team ran on one thread because that was faster (another process had a core), and this rank's
  // wall time per phase since the profile's last reset (core/step_profile.h).
  std::size_t contact_count() const { return contacts_; }
  std::size_t neighbor_builds() const { return neighbors_.builds(); }
  int threads() const { return threads_; }
  std::uint64_t solo_steps() const { return team_.solo_steps(); }
  StepProfile& step_profile() const { return profile_; }

  // ---- domain decomposition (core/domain_link.h) ----
  // Splits the bed held whole here over the link's ranks (or takes back a restored rank's part
  // with `replicated` false), and builds the neighbour list over owned beads and ghosts.
  void attach(DomainLink* link, bool replicated = true);
  // Splits a bed of which each rank holds some share (insert_beads' part, any share) over the
  // link's sub-domains: the beads to their owners with their state, the ghosts, the list, and
  // this step's forces and heat flows anew with the ghosts. Collective.
  void attach_share(DomainLink* link);
  DomainLink* domain() const { return domain_; }
  // After changing velocities or temperatures from outside (tests): recompute this step's forces.
  void refresh() { compute_forces_and_heat(false); }

  // t = 0: the wall exposure (contact time, episodes, heat from the walls) starts from zero; a
  // contact in progress counts as an episode.
  void start_wall_exposure();

  // A checkpoint's parts (core/checkpoint.h): the store, the list and the contact loop's blocks,
  // the link; and the counters beside them (the clock, the walls' heat, the re-sort schedule),
  // taken and given back whole (run_counters.h's restarted() makes a fresh clock of them).
  CheckpointedRun checkpointed() { return {beads_, neighbors_, contact_loop_, domain_}; }
  RunCounters counters() const;
  void restore(const RunCounters& counters);
  // Puts the beads in cell order now (every per-bead array, the wall ξ and the contacts' ξ go
  // with them) and rebuilds the neighbour list.
  void sort_beads();

private:
  // The owned beads' allowances for the next build (the link appends the ghosts').
  std::vector<double>& owned_allowances() {
    neighbor_allowances(allowance_scratch_);
    return allowance_scratch_;
  }
  void place_own_beads(const std::vector<std::int32_t>& species_by_id, std::vector<Vec3> position_by_id, DomainLink* split);
  void kick_and_drift(double h, double dt); // v += F/m h, omega += tau/I h; x += v dt; drum turns
  void refresh_neighbors();                 // rebuild (and re-sort) when two beads may have closed the skin
  void refresh_neighbors_now(bool replicated = false);
  bool skin_may_be_closed() const;
  // Per-bead passes are cut into this many chunks, taken by whichever thread is free.
  std::size_t bead_chunks() const { return threads_ == 1 ? 1 : static_cast<std::size_t>(8 * threads_); }
  void neighbor_allowances(std::vector<double>& allowance);
  void reorder_beads();
  // Gravity, bead-bead, bead-wall contacts and heat flows (core/contact_loop.h); with
  // `step_exposure` (once per step) the beads' wall exposure advances by this step; with `kick`,
  // each bead then takes it (kick_and_conduct) as soon as its sums are complete.
  struct SecondHalfKick {
    double h, dt_heat; // v, omega += h F/m, h tau/I; T += Q/(m c) dt_heat (0: heat off)
  };
  void compute_forces_and_heat(bool step_exposure, const SecondHalfKick* kick = nullptr);
  void kick_and_conduct(std::size_t begin, std::size_t end, double h, double dt_heat);
  bool conduct_own(std::size_t begin, std::size_t end, double dt_heat);
  bool conduct_channels(std::size_t begin, std::size_t end, double dt_heat);
  void count_wall_heat(double dt_heat);
  void add_heat_channels();

  const BedParameters params_;
  int threads_;
  ThreadTeam team_;
  double dt_;
  BeadState beads_;
  NeighborList neighbors_;
  ContactLoop contact_loop_;
  std::vector<HeatChannel> heat_; // the run's own heat, then each heat variant's
  // m c of each species in every channel, [species * channels + c] (a channel of dealt thermal
  // materials: its m c per bead, looked up by id, in its place), and those channels.
  std::vector<double> species_thermal_mass_;
  std::vector<std::size_t> dealt_channels_;
  std::vector<std::array<double, 2>> member_excess_; // per chunk: the two largest |x - x_build| - a
  std::atomic<bool> state_not_finite_{false};       // set by any thread that met a non-finite state this step
  [[noreturn]] void stop_at_non_finite_state() const;
  std::vector<double> allowance_scratch_, speed_scratch_;
  std::int64_t sort_interval_;
  std::int64_t next_sort_step_ = 0;
  double time_ = 0;
  std::int64_t step_ = 0;
  double drum_angle_ = 0;
  double drum_speed_ = 0;
  bool heat_on_ = false;
  std::size_t contacts_ = 0;
  Vec3 gravity_;
  mutable StepProfile profile_; // laps only: no effect on any result
  DomainLink* domain_ = nullptr;
};

} // namespace tumble
