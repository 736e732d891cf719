// Benchmark (scripts/bench sim, never a test): cost per particle-step against bed size. The mono
// case's beads and materials in a drum scaled so that the fill stays that of cases/mono.toml
// (13 %), the bed generated as a simple cubic lattice of touching beads (spacing 0.9995 d: 3 contacts a bead in the half list, as the settled bed has 2.5) filling the drum from the bottom,
// the drum turning and heat on; after 140 steps of warm-up, N steps are timed. The same generated
// state at the mono bed's size (16 366 beads, 0.3 m) is the reference, so the two compare.
//   big_bed_bench CASES/mono.toml BEADS THREADS STEPS
// Prints beads, drum diameter, particle-steps/s and the resident memory per bead.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "case/case_loader.h"
#include "common/error.h"
#include "core/simulation.h"

namespace {
double resident_bytes() {
  std::ifstream in("/proc/self/statm");
  double pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * 4096.0;
}
} // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: big_bed_bench MONO.toml BEADS THREADS STEPS\n");
    return 2;
  }
  try {
    const long beads = std::stol(argv[2]);
    const int threads = std::stoi(argv[3]);
    const long steps = std::stol(argv[4]);
    // Same fill as the mono case: the drum's cross-section grows with the bead count.
    const double diameter = 0.3 * std::sqrt(static_cast<double>(beads) / 16366.0);
    const tumble::Case c = tumble::load_case_file(
        argv[1], {"populations.CA-3.count=" + std::to_string(beads), "drum.inner_diameter_m=" + std::to_string(diameter)});
    const double before = resident_bytes();
    tumble::Simulation sim(tumble::resolve_run(c), threads);
    const double d = c.populations[0].diameter_m, a = 0.9995 * d, r_drum = diameter / 2;
    const double r_free = r_drum - c.drum.baffle_height_m - d;
    std::vector<tumble::Vec3> x;
    for (double y = -r_free + a / 2; static_cast<long>(x.size()) < beads && y < r_free; y += a)
      for (double px = -r_free; static_cast<long>(x.size()) < beads && px < r_free; px += a)
        for (double z = d; static_cast<long>(x.size()) < beads && z < c.drum.depth_m - d / 2; z += a)
          if (px * px + y * y < r_free * r_free) x.emplace_back(px, y, z);
    if (static_cast<long>(x.size()) < beads) throw tumble::InputError("the lattice does not hold the beads");
    sim.place_beads(std::vector<int>(x.size(), 0), x);
    sim.sort_beads(); // as a run does every contact.sort_interval_steps
    sim.set_drum_speed(c.drum.speed_rad_s);
    sim.set_heat(true);
    // 140 steps: past the thread team's first self-timing trial (64 shared + 64 solo steps).
    for (int s = 0; s < 140; ++s) sim.step();
    const double after = resident_bytes();
    const auto t0 = std::chrono::steady_clock::now();
    for (long s = 0; s < steps; ++s) sim.step();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%ld beads, drum %.3f m, %d thread(s): %.3g particle-steps/s; %.0f bytes resident per bead\n", beads, diameter,
                threads, static_cast<double>(beads) * static_cast<double>(steps) / wall, (after - before) / static_cast<double>(beads));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "big_bed_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
