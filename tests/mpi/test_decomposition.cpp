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

#include <hdf5.h>

#include <algorithm>
#include <optional>
#include <tuple>

#include "core/bed_observables.h"
#include "core/checkpoint.h"
#include "core/random.h"
#include "core/run_outputs.h"
#include "core/simulation.h"
#include "log/log_reader.h"
#include "parallel/mpi_domain.h"
#include "support/temp_dir.h"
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
  BeadState& p = sim.beads();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = Vec3(rng.uniform(-0.2, 0.2), rng.uniform(-0.5, 0.1), rng.uniform(-0.2, 0.2));
    p.angular_velocity[i] = Vec3(rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-50, 50));
    p.temperature.at(i) = 298.15 + rng.uniform(0, 20);
  }
  sim.set_heat(true);
  sim.refresh();
}

template <class T> std::vector<T> whole(const Simulation& sim, const std::vector<T>& field) {
  std::vector<T> out;
  in_id_order(sim.beads(), sim.domain(), field, out);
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
  REQUIRE(bead_count(split) == bead_count(alone));
  REQUIRE(domain.ghosts() > 0);
  // The stirred temperatures are heat content the walls did not give: the balance from here.
  const double residual_at_start = energy_residual(split), alone_at_start = energy_residual(alone);

  alone.step(), split.step();
  const auto force = whole(split, split.beads().force), torque = whole(split, split.beads().torque);
  const std::size_t contacts = total_contacts(split);
  if (world_rank() == 0) {
    std::vector<Vec3> f0, t0;
    alone.beads().in_id_order(alone.beads().force, f0);
    alone.beads().in_id_order(alone.beads().torque, t0);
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
  const auto x = whole(split, split.beads().position), v = whole(split, split.beads().velocity);
  const auto temperature = whole(split, split.beads().temperature.channel(0));
  const double residual = energy_residual(split) - residual_at_start, given = [&] {
    double q = 0;
    for (double w : total_wall_heat(split))
      q += std::abs(w);
    return q;
  }();
  const double arrived = domain.sum(static_cast<double>(domain.contacts_arrived()));
  const double beads_arrived = domain.sum(static_cast<double>(domain.beads_arrived()));
  if (world_rank() == 0) {
    std::vector<Vec3> x0, v0;
    std::vector<double> t0;
    alone.beads().in_id_order(alone.beads().position, x0);
    alone.beads().in_id_order(alone.beads().velocity, v0);
    alone.beads().in_id_order(alone.beads().temperature, t0);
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
    CHECK(std::abs(residual - (energy_residual(alone) - alone_at_start)) <= 1e-9 * given);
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
  const std::size_t share = split.beads().size();
  CHECK(share <= 1.1 * static_cast<double>(species.size()) / domain.ranks());
  CHECK(domain.sum(static_cast<std::uint64_t>(share)) == species.size());
  split.attach_share(&domain);
  CHECK(domain.sum(static_cast<double>(domain.beads_arrived())) == 0); // each bead was placed on its owner
  REQUIRE(bead_count(split) == bead_count(alone));
  REQUIRE(domain.ghosts() > 0);
  const auto x = whole(split, split.beads().position);
  const auto s = whole(split, split.beads().species);
  const auto f = whole(split, split.beads().force);
  if (world_rank() == 0) {
    std::vector<Vec3> x0, f0;
    std::vector<std::int32_t> s0;
    alone.beads().in_id_order(alone.beads().position, x0);
    alone.beads().in_id_order(alone.beads().species, s0);
    alone.beads().in_id_order(alone.beads().force, f0);
    CHECK(largest_difference(x, x0) == 0); // the same positions, bit for bit
    CHECK(s == s0);
    CHECK(s0 == species);
    double scale = 0;
    for (const Vec3& v : f0) scale = std::max(scale, v.norm());
    CHECK(largest_difference(f, f0) <= 1e-10 * scale); // the forces at rest, with the ghosts' share
  }
  // Falling together: the same beds 300 steps on (round-off apart, as in the case above).
  for (int step = 0; step < 300; ++step) alone.step(), split.step();
  const auto x1 = whole(split, split.beads().position);
  if (world_rank() == 0) {
    std::vector<Vec3> x0;
    alone.beads().in_id_order(alone.beads().position, x0);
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
    most = std::max(most,
                    static_cast<std::size_t>(domain.max(static_cast<double>(split.beads().owned))));
  }
  INFO("start imbalance " << start << ", rebalances " << domain.rebalances() << ", now " << domain.imbalance());
  CHECK(domain.rebalances() >= 1);
  CHECK(domain.imbalance() <= 1.1 + 0.05); // rebalanced at a build; beads drift until the next
  CHECK(bead_count(split) == 1500);        // none lost
  CHECK(static_cast<double>(most) <= 1.25 * 1500.0 / domain.ranks());
}

TEST_CASE("a decomposed run puts each rank's beads in cell order at every build, the arrivals among them", "[mpi]") {
  const Case c = test_case(bed_spec());
  Simulation split(resolve_run(c), 1);
  split.insert_beads();
  split.set_drum_speed(4.0);
  MpiDomain domain(MPI_COMM_WORLD, 1.1);
  split.attach(&domain);
  std::size_t builds = 0, out_of_order = 0;
  for (int s = 0; s < 600; ++s) {
    const std::size_t generation = split.checkpointed().pairs.generation();
    split.step();
    if (split.checkpointed().pairs.generation() == generation)
      continue; // no build this step
    ++builds;
    const BeadState& p = split.beads();
    const std::vector<Vec3> x(
        p.position.begin(), p.position.begin() + static_cast<std::ptrdiff_t>(split.beads().owned));
    const std::vector<std::uint32_t> order = split.checkpointed().pairs.spatial_order(x);
    for (std::size_t i = 0; i < order.size(); ++i) out_of_order += order[i] != i;
  }
  const double arrived = domain.sum(static_cast<double>(domain.beads_arrived()));
  INFO(builds << " builds; " << arrived << " beads arrived from another rank");
  CHECK(builds >= 10);
  CHECK(arrived > 0);
  CHECK(out_of_order == 0);
  CHECK(bead_count(split) == 1500);
}

TEST_CASE("a field registered at run time migrates with its beads and reaches their ghosts, bit for bit", "[mpi]") {
  const Case c = test_case(bed_spec());
  Simulation split(resolve_run(c), 1);
  split.insert_beads();
  using namespace bead_field;
  auto tag_of = [](std::uint32_t id) { return std::sqrt(2.0 + id) * 1e-3 + 1.0 / (3.0 + id); };
  std::vector<double>& tag = split.beads().add_field("test_tag", migrate | ghost_build);
  for (std::size_t i = 0; i < tag.size(); ++i)
    tag[i] = tag_of(split.beads().id[i]);
  MpiDomain domain(MPI_COMM_WORLD, 1.1);
  split.attach(&domain);
  split.set_drum_speed(4.0);
  for (int s = 0; s < 1500; ++s) split.step();
  const double arrived = domain.sum(static_cast<double>(domain.beads_arrived()));
  // Owned beads and ghosts alike hold their own bead's value.
  const BeadState& p = split.beads();
  const std::vector<double>& moved = p.extra_fields.at(0).values;
  double wrong = 0;
  for (std::size_t i = 0; i < p.size(); ++i) wrong += moved[i] != tag_of(p.id[i]);
  wrong = domain.sum(wrong);
  const double ghosts = domain.sum(static_cast<double>(domain.ghosts()));
  INFO("beads that changed rank " << arrived << ", ghosts " << ghosts);
  CHECK(arrived > 10);
  CHECK(ghosts > 0);
  CHECK(wrong == 0);
  CHECK(bead_count(split) == 1500);
  // Checkpointed on these ranks and taken whole (a resume on another rank count): the field comes
  // back in bead-id order, every bead's own value.
  split.beads().extra_fields.at(0).sets |= checkpoint;
  std::optional<TempDir> dir;
  if (domain.rank() == 0) dir.emplace();
  const std::string log = dir ? dir->file("memory.h5") : std::string();
  write_rank_checkpoint(
      domain, log, "test-run", 0,
      checkpoint_records(split.checkpointed(), split.counters(), c.effective_toml, 0, 1.0));
  if (domain.rank() == 0) {
    const std::vector<CheckpointEntry> written = list_checkpoints(log);
    REQUIRE(written.size() == 1);
    const CheckpointRecords whole = read_checkpoint(written.front().path, checkpoint_size_bound(1500));
    BeadState layout;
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

namespace {
// Every per-bead dataset's chunks of frame `frame` in a log: (dataset, mask, bytes), in order.
std::vector<std::tuple<std::string, std::uint32_t, std::string>> frame_chunks(const std::string& log, LogGroup g, hsize_t frame) {
  const hid_t f = H5Fopen(log.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  std::vector<std::string> paths{g == LogGroup::run ? "/particles/beads/position/value" : "/particles/settling/position/value"};
  if (g == LogGroup::run)
    for (const char* name : {"temperature", "velocity", "angular_velocity", "wall_contact_time", "wall_contact_episodes", "wall_heat_received"})
      paths.push_back(std::string("/particles/beads/") + name + "/value");
  std::vector<std::tuple<std::string, std::uint32_t, std::string>> out;
  for (const std::string& path : paths) {
    const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
    REQUIRE(d >= 0);
    const hid_t space = H5Dget_space(d), dcpl = H5Dget_create_plist(d);
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(rank), chunk(rank);
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    H5Pget_chunk(dcpl, rank, chunk.data());
    for (hsize_t b = 0; b < dims[1]; b += chunk[1])
      for (hsize_t c = 0; c < (rank > 2 ? dims[2] : 1); c += rank > 2 ? chunk[2] : 1) {
        std::vector<hsize_t> at{frame, b};
        if (rank > 2) at.push_back(c);
        hsize_t size = 0;
        REQUIRE(H5Dget_chunk_storage_size(d, at.data(), &size) >= 0);
        std::tuple<std::string, std::uint32_t, std::string> one{path, 0, std::string(size, '\0')};
        REQUIRE(H5Dread_chunk(d, H5P_DEFAULT, at.data(), &std::get<1>(one), std::get<2>(one).data()) >= 0);
        out.push_back(std::move(one));
      }
    H5Pclose(dcpl), H5Sclose(space), H5Dclose(d);
  }
  H5Fclose(f);
  return out;
}
} // namespace

TEST_CASE("a decomposed run's frames, written by bead-id slabs with no rank gathering them, are the lone run's, chunk for chunk",
          "[mpi][frames]") {
  const Case c = test_case(bed_spec());
  const RunParameters run = resolve_run(c);
  Simulation alone(run, 1), split(run, 1);
  alone.insert_beads();
  MpiDomain domain(MPI_COMM_WORLD, 1.1);
  const std::vector<std::int32_t> species = split.insert_beads(&domain);
  split.attach_share(&domain);
  // Chunks of 400 beads: the 1 500 beads in four slabs, the last an edge slab of 300, so every
  // rank (of 2 or 4) encodes slabs and sends them.
  LogHeader h = make_header(run, alone, RunOptions{});
  h.write_velocities = true;
  h.bead_series = logged_series(alone.beads(), h);
  h.frame_chunk_beads = 400;
  // The logs on rank 0, in a directory only it makes (and removes).
  std::optional<TempDir> dir;
  std::optional<LogWriter> lone_log, split_log;
  if (domain.rank() == 0) {
    dir.emplace();
    lone_log.emplace(LogWriter::create(dir->file("lone.h5"), h, false));
    split_log.emplace(LogWriter::create(dir->file("split.h5"), h, false));
  }
  FrameOutput lone_frames("bed", lone_log ? &*lone_log : nullptr, true), split_frames("bed", split_log ? &*split_log : nullptr, true);
  if (domain.rank() == 0)
    lone_frames.write(LogGroup::settling, alone.beads(), alone.domain(), observe(alone, 0.0)),
        lone_frames.write(LogGroup::run, alone.beads(), alone.domain(), observe(alone, 0.0));
  split_frames.write(LogGroup::settling, split.beads(), split.domain(), observe(split, 0.0)),
      split_frames.write(LogGroup::run, split.beads(), split.domain(), observe(split, 0.0));
  // Falling together, each rank's beads in cell order, not bead-id order; then a frame of the moved beds.
  alone.set_drum_speed(4.0), split.set_drum_speed(4.0);
  for (int step = 0; step < 300; ++step) alone.step(), split.step();
  const std::vector<std::uint32_t>& ids = split.beads().id;
  const bool out_of_order =
      !std::is_sorted(ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(split.beads().owned));
  CHECK(domain.any(out_of_order));
  if (domain.rank() == 0)
    lone_frames.write(LogGroup::run, alone.beads(), alone.domain(), observe(alone, 1.0));
  split_frames.write(LogGroup::run, split.beads(), split.domain(), observe(split, 1.0));
  if (domain.rank() != 0) return;
  lone_log->close(true), split_log->close(true);
  // At rest the two beds are one bed bit for bit: so is every chunk of both frames.
  for (const LogGroup g : {LogGroup::settling, LogGroup::run}) {
    const auto a = frame_chunks(dir->file("lone.h5"), g, 0), b = frame_chunks(dir->file("split.h5"), g, 0);
    REQUIRE(a.size() == b.size());
    CHECK(a.size() >= 4 * 3);
    for (std::size_t k = 0; k < a.size(); ++k) {
      INFO(std::get<0>(a[k]) << " chunk " << k);
      CHECK(std::get<1>(a[k]) == std::get<1>(b[k]));
      CHECK(std::get<2>(a[k]) == std::get<2>(b[k]));
    }
  }
  // 300 steps on they are round-off apart (1e-9 m, the case above): every bead where the lone
  // run has it, to float32's step, far below a bead put in another's place (3 mm).
  const LogReader la(dir->file("lone.h5")), lb(dir->file("split.h5"));
  REQUIRE(lb.frame_count() == 2);
  std::vector<float> xa, xb;
  la.read_position(1, xa), lb.read_position(1, xb);
  REQUIRE(xa.size() == xb.size());
  double worst = 0;
  for (std::size_t i = 0; i < xa.size(); ++i) worst = std::max(worst, std::abs(static_cast<double>(xa[i]) - xb[i]));
  CHECK(worst <= 1e-7);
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
