// The MPI decomposition against the lone run, in one process per rank (CTest runs this under
// mpirun with 2 and 4 ranks): every rank steps its part of a bed while also stepping the whole
// bed alone, and rank 0 compares them in bead-id order.
//
// Tolerances: the decomposed run adds each bead's contact sums in another order (its ghosts'
// share arrives after its own rows), so the two runs differ by round-off, ~1e-16 relative per
// step, which the bed's collisions amplify; 1e-10 of the largest force at the first step and
// 1e-9 m after 400 steps are a thousand times what we measured and a million times below a
// missing or doubled contact (a 3 mm bead's overlap is ~1e-5 m).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "core/checkpoint.h"
#include "core/random.h"
#include "core/simulation.h"
#include "parallel/mpi_domain.h"
#include "support/test_case.h"

using namespace tumble;
using namespace tumble::test;

namespace {

int world_rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

// A baffled drum with 1 500 falling beads, random velocities, spins and temperatures.
TestCaseSpec bed_spec() {
  TestCaseSpec spec;
  spec.drum_diameter_m = 0.1;
  spec.depth_m = 0.02;
  spec.count = 1500;
  spec.diameter_m = 0.003;
  spec.gravity = 9.81;
  spec.baffles = 4;
  spec.baffle_height_m = 0.005;
  spec.rolling_friction = 0.01;
  spec.wall_rolling_friction = 0.01;
  return spec;
}

void stir(Simulation& sim) {
  Random rng(11);
  Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.5, 0.1), rng.uniform(-0.2, 0.2));
    p.angular_velocity[i] = Vec3(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50));
    p.temperature[i] = 298.15 + rng.uniform(0, 20);
  }
  sim.set_heat(true);
  sim.refresh();
}

template <class T> std::vector<T> whole(const Simulation& sim, const std::vector<T>& field) {
  std::vector<T> out;
  sim.in_id_order(field, out);
  return out;
}

double largest_difference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

} // namespace

TEST_CASE("a decomposed bed steps as the lone bed: contacts, forces, trajectories, history, heat", "[mpi]") {
  const Case c = test_case(bed_spec());
  Simulation alone(resolve_run(c), 1), split(resolve_run(c), 1);
  alone.insert_beads(), split.insert_beads();
  // Let the beads fall into each other first, so that the contacts carry history.
  alone.set_drum_speed(4.0), split.set_drum_speed(4.0);
  for (int s = 0; s < 1500; ++s) alone.step(), split.step();
  stir(alone), stir(split);
  MpiDomain domain(MPI_COMM_WORLD, 1.1);
  split.attach(&domain);
  REQUIRE(split.bead_count() == alone.bead_count());
  REQUIRE(domain.ghosts() > 0);
  // The stirred temperatures are heat content the walls did not give: the balance from here.
  const double residual_at_start = split.energy_residual(), alone_at_start = alone.energy_residual();

  alone.step(), split.step();
  const auto force = whole(split, split.particles().force), torque = whole(split, split.particles().torque);
  const std::size_t contacts = split.total_contacts();
  if (world_rank() == 0) {
    std::vector<Vec3> f0, t0;
    alone.particles().in_id_order(alone.particles().force, f0);
    alone.particles().in_id_order(alone.particles().torque, t0);
    double scale = 0, torque_scale = 0;
    for (std::size_t i = 0; i < f0.size(); ++i) scale = std::max(scale, f0[i].norm()), torque_scale = std::max(torque_scale, t0[i].norm());
    INFO("contacts " << contacts << " decomposed, " << alone.contact_count() << " alone; largest force " << scale << " N");
    std::printf("first step: %zu contacts; largest force difference %.3g of %.3g N, torque %.3g of %.3g N m\n", contacts,
                largest_difference(force, f0), scale, largest_difference(torque, t0), torque_scale);
    CHECK(contacts == alone.contact_count());
    CHECK(alone.contact_count() > 1000);
    CHECK(largest_difference(force, f0) <= 1e-10 * scale);
    CHECK(largest_difference(torque, t0) <= 1e-10 * torque_scale);
  }

  // 400 steps of the turning drum: beads cross between the ranks with their springs.
  for (int s = 0; s < 400; ++s) alone.step(), split.step();
  const auto x = whole(split, split.particles().position), v = whole(split, split.particles().velocity);
  const auto temperature = whole(split, split.particles().temperature);
  const double residual = split.energy_residual() - residual_at_start, given = [&] {
    double q = 0;
    for (double w : split.total_wall_heat()) q += std::abs(w);
    return q;
  }();
  const double arrived = domain.sum(static_cast<double>(domain.contacts_arrived()));
  const double beads_arrived = domain.sum(static_cast<double>(domain.beads_arrived()));
  if (world_rank() == 0) {
    std::vector<Vec3> x0, v0;
    std::vector<double> t0;
    alone.particles().in_id_order(alone.particles().position, x0);
    alone.particles().in_id_order(alone.particles().velocity, v0);
    alone.particles().in_id_order(alone.particles().temperature, t0);
    double dt = 0;
    for (std::size_t i = 0; i < t0.size(); ++i) dt = std::max(dt, std::abs(t0[i] - temperature[i]));
    std::printf("after 400 steps: %.0f beads changed rank carrying %.0f contacts; largest difference in x %.3g m, v %.3g m/s, "
                "T %.3g K; energy residual %.3g J of %.3g J\n", beads_arrived, arrived, largest_difference(x, x0),
                largest_difference(v, v0), dt, residual, given);
    INFO("beads that changed rank " << beads_arrived << ", live contacts they carried " << arrived);
    CHECK(beads_arrived > 10);
    CHECK(arrived > 10);
    CHECK(largest_difference(x, x0) <= 1e-9);
    CHECK(largest_difference(v, v0) <= 1e-6);
    CHECK(dt <= 1e-9);
    INFO("energy residual " << residual << " J of " << given << " J from the walls");
    CHECK(given > 0);
    CHECK(std::abs(residual) <= 1e-9 * given);
    CHECK(std::abs(residual - (alone.energy_residual() - alone_at_start)) <= 1e-9 * given);
  }
}

TEST_CASE("a bed inserted on its owners, each rank placing its own beads, is the bed inserted whole, and steps as it does", "[mpi]") {
  const Case c = test_case(bed_spec());
  Simulation alone(resolve_run(c), 1), split(resolve_run(c), 1);
  const std::vector<std::int32_t> species = alone.insert_beads();
  MpiDomain domain(MPI_COMM_WORLD, 1.1);
  const std::vector<std::int32_t> species_seen = split.insert_beads(&domain);
  CHECK(species_seen == species); // every rank knows the whole bed's species (the log's header)
  // Before the ghosts are made this rank holds its own beads alone, about its share.
  const std::size_t share = split.particles().size();
  CHECK(share <= 1.1 * static_cast<double>(species.size()) / domain.ranks());
  CHECK(domain.sum(static_cast<std::uint64_t>(share)) == species.size());
  split.attach_share(&domain);
  CHECK(domain.sum(static_cast<double>(domain.beads_arrived())) == 0); // each bead was placed on its owner
  REQUIRE(split.bead_count() == alone.bead_count());
  REQUIRE(domain.ghosts() > 0);
  const auto x = whole(split, split.particles().position);
  const auto s = whole(split, split.particles().species);
  const auto f = whole(split, split.particles().force);
  if (world_rank() == 0) {
    std::vector<Vec3> x0, f0;
    std::vector<std::int32_t> s0;
    alone.particles().in_id_order(alone.particles().position, x0);
    alone.particles().in_id_order(alone.particles().species, s0);
    alone.particles().in_id_order(alone.particles().force, f0);
    CHECK(largest_difference(x, x0) == 0); // the same positions, bit for bit
    CHECK(s == s0);
    CHECK(s0 == species);
    double scale = 0;
    for (const Vec3& v : f0) scale = std::max(scale, v.norm());
    CHECK(largest_difference(f, f0) <= 1e-10 * scale); // the forces at rest, with the ghosts' share
  }
  // Falling together: the same beds 300 steps on (round-off apart, as in the case above).
  for (int step = 0; step < 300; ++step) alone.step(), split.step();
  const auto x1 = whole(split, split.particles().position);
  if (world_rank() == 0) {
    std::vector<Vec3> x0;
    alone.particles().in_id_order(alone.particles().position, x0);
    CHECK(largest_difference(x1, x0) <= 1e-9);
  }
}

TEST_CASE("the sub-domains are made anew when the bed shifts", "[mpi]") {
  const Case c = test_case(bed_spec());
  Simulation split(resolve_run(c), 1);
  split.insert_beads();
  MpiDomain domain(MPI_COMM_WORLD, 1.1);
  split.attach(&domain);
  const double start = domain.imbalance();
  CHECK(start <= 1.1);
  // Gravity along +x: the bed slides to one side of the drum, out of the first cuts' balance.
  split.set_gravity(Vec3(9.81, 0, 0));
  std::size_t most = 0;
  for (int s = 0; s < 3000; ++s) {
    split.step();
    most = std::max(most, static_cast<std::size_t>(domain.max(static_cast<double>(split.owned()))));
  }
  INFO("start imbalance " << start << ", rebalances " << domain.rebalances() << ", now " << domain.imbalance());
  CHECK(domain.rebalances() >= 1);
  CHECK(domain.imbalance() <= 1.1 + 0.05); // rebalanced at a build; beads drift until the next
  CHECK(split.bead_count() == 1500);       // none lost
  CHECK(static_cast<double>(most) <= 1.25 * 1500.0 / domain.ranks());
}

TEST_CASE("a field registered at run time migrates with its beads and reaches their ghosts, bit for bit", "[mpi]") {
  const Case c = test_case(bed_spec());
  Simulation split(resolve_run(c), 1);
  split.insert_beads();
  using namespace bead_field;
  auto tag_of = [](std::uint32_t id) { return std::sqrt(2.0 + id) * 1e-3 + 1.0 / (3.0 + id); };
  std::vector<double>& tag = split.particles().add_field("test_tag", migrate | ghost_build);
  for (std::size_t i = 0; i < tag.size(); ++i) tag[i] = tag_of(split.particles().id[i]);
  MpiDomain domain(MPI_COMM_WORLD, 1.1);
  split.attach(&domain);
  split.set_drum_speed(4.0);
  for (int s = 0; s < 1500; ++s) split.step();
  const double arrived = domain.sum(static_cast<double>(domain.beads_arrived()));
  // Owned beads and ghosts alike hold their own bead's value.
  const Particles& p = split.particles();
  const std::vector<double>& moved = p.extra_fields.at(0).values;
  double wrong = 0;
  for (std::size_t i = 0; i < p.size(); ++i) wrong += moved[i] != tag_of(p.id[i]);
  wrong = domain.sum(wrong);
  const double ghosts = domain.sum(static_cast<double>(domain.ghosts()));
  INFO("beads that changed rank " << arrived << ", ghosts " << ghosts);
  CHECK(arrived > 10);
  CHECK(ghosts > 0);
  CHECK(wrong == 0);
  CHECK(split.bead_count() == 1500);
  // Checkpointed on these ranks and taken whole (a resume on another rank count): the field comes
  // back in bead-id order, every bead's own value.
  split.particles().extra_fields.at(0).sets |= checkpoint;
  const CheckpointRecords whole = gather_rank_records(domain, checkpoint_records(split, c.effective_toml, 0, 1.0));
  if (domain.rank() == 0) {
    Particles layout;
    layout.add_field("test_tag", checkpoint);
    const CheckpointRecords bed = whole_bed_records(whole, "memory", layout);
    const auto values = record_as<double>(bed, "test_tag", "memory");
    REQUIRE(values.size() == 1500);
    std::size_t misplaced = 0;
    for (std::uint32_t id = 0; id < values.size(); ++id) misplaced += values[id] != tag_of(id);
    CHECK(misplaced == 0);
    layout.add_field("test_absent", checkpoint); // registered now, not in the checkpoint: one line
    CHECK_THROWS_WITH(whole_bed_records(whole, "memory", layout), "memory: checkpoint record 'test_absent' is missing");
  }
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  // Only rank 0 reports; every rank runs every test (they are collective).
  const int rank = world_rank();
  Catch::Session session;
  if (const int rc = session.applyCommandLine(argc, argv); rc != 0) return rc;
  if (rank != 0 && !std::freopen("/dev/null", "w", stdout)) return 1; // quiet: rank 0 speaks
  int failed = session.run();
  MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return failed ? 1 : 0;
}
