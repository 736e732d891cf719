// The per-bead field registry (state/bead_fields.h): a field registered at run time rides along
// wherever the registry's sets say, bit for bit: through re-sorts of the beads and through a
// checkpoint into a fresh simulation; a field outside the checkpoint set is not stored; a field
// in the frame set reaches the log as a per-bead series of its own (and its XDMF sidecar), one
// outside it does not. (Its migration on 2 ranks: tests/mpi/test_decomposition.cpp.)
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <fstream>
#include <sstream>

#include "core/checkpoint.h"
#include "core/run_outputs.h"
#include "core/simulation.h"
#include "log/log_reader.h"
#include "log/log_writer.h"
#include "support/temp_dir.h"
#include "support/test_case.h"

using namespace tumble;
using namespace tumble::test;

namespace {
// A value no arithmetic would produce by accident: every bit of it depends on the bead.
double tag_of(std::uint32_t id) { return std::sqrt(2.0 + id) * 1e-3 + 1.0 / (3.0 + id); }

Case little_drum() {
  TestCaseSpec spec;
  spec.drum_diameter_m = 0.06;
  spec.depth_m = 0.012;
  spec.baffles = 4;
  spec.baffle_height_m = 0.006;
  spec.count = 400;
  spec.gravity = 9.81;
  spec.sort_interval_steps = 50;
  return test_case(spec);
}
} // namespace

TEST_CASE("a field registered at run time survives re-sorts and a checkpoint bit for bit", "[verification][fields]") {
  const Case c = little_drum();
  Simulation sim(resolve_run(c), 2);
  sim.insert_beads();
  using namespace bead_field;
  std::vector<double>& tag = sim.beads().add_field("test_tag", migrate | ghost_build | checkpoint);
  std::vector<double>& scratch = sim.beads().add_field("test_scratch", migrate); // not checkpointed
  for (std::size_t i = 0; i < tag.size(); ++i)
    tag[i] = tag_of(sim.beads().id[i]), scratch[i] = 1.0;
  // position, velocities, force, torque; temperature, species, id; the exposure; the walls' ξ (7
  // slots: the cylinder, two plates, four baffles); the tag.
  REQUIRE(doubles_in(sim.beads(), checkpoint) == 3 * 5 + 1 + 1 + 1 + 4 + 4 + 1 + 1 + 3 * 7 + 1);
  sim.set_drum_speed(30.0 * 2 * M_PI / 60);
  for (int s = 0; s < 600; ++s) sim.step();
  const BeadState& p = sim.beads();
  REQUIRE_FALSE(std::is_sorted(p.id.begin(), p.id.end())); // the beads were re-sorted
  REQUIRE(p.extra_fields.size() == 2);
  const std::vector<double>& moved = p.extra_fields[0].values;
  REQUIRE(moved.size() == p.size());
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < p.size(); ++i) wrong += moved[i] != tag_of(p.id[i]);
  CHECK(wrong == 0);

  // Through a checkpoint into a fresh simulation of the same case.
  const CheckpointRecords records =
      checkpoint_records(sim.checkpointed(), sim.counters(), c.effective_toml, 0, 1.0);
  CHECK(records.count("test_tag") == 1);
  CHECK(records.count("test_scratch") == 0);
  Simulation again(resolve_run(c), 1);
  {
    const auto species = record_as<std::int32_t>(records, "species", "memory");
    again.place_beads(std::vector<int>(species.begin(), species.end()), record_as<Vec3>(records, "position", "memory"));
  }
  again.beads().add_field("test_tag", migrate | ghost_build | checkpoint);
  again.restore(
      restore_checkpoint(again.checkpointed(), again.counters(), records, "memory", false));
  const BeadState& q = again.beads();
  REQUIRE(q.id == p.id);
  CHECK(q.extra_fields[0].values == p.extra_fields[0].values);
  CHECK(q.position == p.position);
  CHECK(q.wall_heat_received.values == p.wall_heat_received.values);
  // A checkpoint that lacks a registered field's record is refused by name.
  CheckpointRecords without = records;
  without.erase("test_tag");
  Simulation third(resolve_run(c), 1);
  third.place_beads(std::vector<int>(q.species.begin(), q.species.end()), q.position);
  third.beads().add_field("test_tag", checkpoint);
  CHECK_THROWS_WITH(
      restore_checkpoint(third.checkpointed(), third.counters(), without, "memory", false),
      "memory: checkpoint record 'test_tag' is missing");
}

TEST_CASE("a field registered at run time in the frame set reaches the log where it is flagged", "[verification][fields]") {
  TempDir dir;
  const std::string path = dir.file("tagged.h5");
  const Case c = little_drum();
  const RunParameters params = resolve_run(c);
  Simulation sim(params, 1);
  sim.insert_beads();
  using namespace bead_field;
  std::vector<double>& tag = sim.beads().add_field("test_tag", migrate | checkpoint | frame, "K s");
  sim.beads().add_field("test_scratch", migrate | checkpoint); // not in the frames
  for (std::size_t i = 0; i < tag.size(); ++i)
    tag[i] = tag_of(sim.beads().id[i]);
  sim.set_drum_speed(30.0 * 2 * M_PI / 60);
  for (int s = 0; s < 300; ++s) sim.step(); // re-sorted: the log must put them back in bead order
  REQUIRE_FALSE(std::is_sorted(sim.beads().id.begin(), sim.beads().id.end()));
  {
    RunOptions o;
    o.command_line = "test";
    LogWriter log = LogWriter::create(path, make_header(params, sim, o), false);
    FrameOutput frames(params.source, &log, false);
    frames.write(LogGroup::run, sim.beads(), sim.domain(), observe(sim, 0.0));
    frames.write(LogGroup::run, sim.beads(), sim.domain(), observe(sim, 0.1));
    log.close(true);
  }
  const LogReader r(path);
  const LogHeader& h = r.header();
  CHECK(h.series_index("test_scratch") < 0);
  const std::ptrdiff_t k = h.series_index("test_tag");
  REQUIRE(k >= 0);
  const BeadSeries& b = h.bead_series[static_cast<std::size_t>(k)];
  CHECK(b.unit == "K s");
  CHECK_FALSE(b.counts);
  CHECK(b.shape == SeriesShape::scalar);
  CHECK(b.precision == 0); // a unit the log has no precision for: float32 as it is
  // The registry's frame fields first, in its order, then the registered one.
  std::vector<std::string> names;
  for (const auto& s : h.bead_series) names.push_back(s.name);
  CHECK(names == std::vector<std::string>{"temperature", "wall_contact_time", "wall_contact_episodes", "wall_heat_received", "test_tag"});
  std::vector<float> logged;
  r.read_series(static_cast<std::size_t>(k), 1, logged);
  REQUIRE(logged.size() == sim.beads().size());
  std::size_t wrong = 0;
  for (std::uint32_t id = 0; id < logged.size(); ++id) wrong += logged[id] != static_cast<float>(tag_of(id));
  CHECK(wrong == 0);
  // The sidecar shows it beside the temperature.
  std::ifstream xmf(xdmf_path_of(path));
  std::stringstream text;
  text << xmf.rdbuf();
  CHECK(text.str().find("Name=\"test_tag_K s\"") != std::string::npos);
  CHECK(text.str().find("Name=\"temperature_K\"") != std::string::npos);
}
