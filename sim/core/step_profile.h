#pragma once
// Where the time steps' wall time goes on this rank, phase by phase (tumble-sim --profile): each
// phase's seconds are the steady clock's laps between the phase boundaries of Simulation::step.
// A lap costs tens of nanoseconds against a step's milliseconds, so the clock always runs; only
// the report is asked for. In a decomposed run the phases that talk to other ranks (the skin
// check, the ghosts' motion, the redistribution, the ghosts' sums) include the time spent
// waiting for the slowest rank.
#include <array>
#include <chrono>
#include <cstdint>

namespace tumble {

enum class StepPhase : int {
  kick_and_drift,  // the first half kick and the drift, with each bead's skin excess
  skin_check,      // the two largest excesses over every rank (collective)
  ghost_motion,    // between builds: the ghosts' motion and temperatures from their owners
  redistribution,  // at a build of a decomposed run: migration, cell order, new ghosts, contacts carried
  list_build,      // at a build: the re-sort (serial) and the neighbour list
  contacts,        // the contact loop's sums (every pair and wall contact), and the blocks' windows
  ghost_sums,      // the ghosts' force, torque, rolling and heat sums back to their owners
  kick_and_heat,   // the second half kick and the heat step (serial: with the windows)
  outputs,         // between steps: frames, checkpoints, the progress line
  count
};

inline constexpr std::array<const char*, static_cast<std::size_t>(StepPhase::count)> step_phase_names{
    "kick and drift", "skin check", "ghost motion", "redistribution", "neighbour list", "contacts",
    "ghost sums",     "kick and heat", "outputs"};

class StepProfile {
public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t phases = static_cast<std::size_t>(StepPhase::count);

  // The time since the last lap goes to phase p.
  void lap(StepPhase p) {
    const Clock::time_point now = Clock::now();
    seconds_[static_cast<std::size_t>(p)] += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }
  // Forgets everything: the laps start now.
  void reset() {
    seconds_.fill(0.0);
    last_ = Clock::now();
    steps_ = 0;
  }
  void count_step() { ++steps_; }
  const std::array<double, phases>& seconds() const { return seconds_; }
  std::uint64_t steps() const { return steps_; }

private:
  std::array<double, phases> seconds_{};
  Clock::time_point last_ = Clock::now();
  std::uint64_t steps_ = 0;
};

} // namespace tumble
