#include "core/checkpoint.h"

#include "common/error.h"

namespace tumble {

CheckpointRecords checkpoint_records(Simulation& sim, const std::string& case_text, std::size_t log_frames,
                                     double duration_s) {
  const Particles& p = sim.particles();
  CheckpointRecords r;
  r["case_text"] = std::vector<char>(case_text.begin(), case_text.end());
  r["step"] = record_of_value(sim.step_count());
  r["time"] = record_of_value(sim.time());
  r["drum_angle"] = record_of_value(sim.drum_angle());
  r["wall_heat"] = record_of_value(sim.wall_heat());
  r["log_frames"] = record_of_value(static_cast<std::uint64_t>(log_frames));
  r["threads"] = record_of_value(sim.threads());
  r["duration"] = record_of_value(duration_s);
  r["contacts"] = record_of_value(static_cast<std::uint64_t>(sim.contact_count()));
  r["species"] = record_of(p.species);
  r["bead_id"] = record_of(p.id);
  r["next_sort_step"] = record_of_value(sim.next_sort_step());
  r["position"] = record_of(p.position);
  r["velocity"] = record_of(p.velocity);
  r["angular_velocity"] = record_of(p.angular_velocity);
  r["force"] = record_of(p.force);
  r["torque"] = record_of(p.torque);
  r["temperature"] = record_of(p.temperature);
  r["wall_history"] = record_of(sim.wall_history());
  r["wall_contact_time"] = record_of(p.wall_contact_time);
  r["wall_contact_episodes"] = record_of(p.wall_contact_episodes);
  r["wall_heat_received"] = record_of(p.wall_heat_received);
  r["wall_parts_touching"] = record_of(p.wall_parts_touching);
  const NeighborList& nl = sim.neighbors();
  r["nl_row_offset"] = record_of(nl.row_offset);
  r["nl_neighbor"] = record_of(nl.neighbor);
  r["nl_history"] = record_of(nl.tangential_overlap);
  r["nl_build_positions"] = record_of(nl.build_positions());
  r["nl_builds"] = record_of_value(static_cast<std::uint64_t>(nl.builds()));
  r["nl_allowance"] = record_of(nl.allowances());
  r["nl_block_row"] = record_of(nl.block_row);
  return r;
}

CheckpointInfo checkpoint_info(const CheckpointRecords& r, const std::string& path) {
  return {record_value<std::int64_t>(r, "step", path), record_value<double>(r, "time", path),
          static_cast<std::size_t>(record_value<std::uint64_t>(r, "log_frames", path)), record_value<int>(r, "threads", path),
          record_value<double>(r, "duration", path), record_string(r, "case_text", path)};
}

void restore_checkpoint(Simulation& sim, const CheckpointRecords& r, const std::string& path) {
  Particles& p = sim.particles();
  const std::size_t n = p.size();
  auto vec3s = [&](const char* name) {
    auto v = record_as<Vec3>(r, name, path);
    if (v.size() != n) throw InputError(path + ": checkpoint record '" + std::string(name) + "' holds " + std::to_string(v.size()) + " beads, the case " + std::to_string(n));
    return v;
  };
  if (record_as<std::int32_t>(r, "species", path) != p.species)
    throw InputError(path + ": the checkpoint's beads are not the case's (species differ)");
  if (r.count("bead_id")) { // absent in checkpoints from before the beads were sorted: id order
    auto id = record_as<std::uint32_t>(r, "bead_id", path);
    std::vector<bool> seen(n, false);
    for (auto b : id) {
      if (b >= n || seen[b]) throw InputError(path + ": checkpoint bead ids are not a permutation of the beads");
      seen[b] = true;
    }
    if (id.size() != n) throw InputError(path + ": checkpoint bead ids do not match the beads");
    p.id = std::move(id);
  }
  p.position = vec3s("position");
  p.velocity = vec3s("velocity");
  p.angular_velocity = vec3s("angular_velocity");
  p.force = vec3s("force");
  p.torque = vec3s("torque");
  p.temperature = record_as<double>(r, "temperature", path);
  if (p.temperature.size() != n) throw InputError(path + ": checkpoint temperatures do not match the beads");
  auto wall = record_as<Vec3>(r, "wall_history", path);
  if (wall.size() != sim.wall_history().size()) throw InputError(path + ": checkpoint wall contacts do not match the drum");
  sim.wall_history() = std::move(wall);
  sim.refresh_wall_touch();
  if (r.count("wall_contact_time")) { // absent in checkpoints from before the wall exposure (1.0 logs)
    auto time = record_as<std::array<double, wall_part_count>>(r, "wall_contact_time", path);
    auto episodes = record_as<std::array<std::uint32_t, wall_part_count>>(r, "wall_contact_episodes", path);
    auto heat = record_as<double>(r, "wall_heat_received", path);
    auto touching = record_as<std::uint8_t>(r, "wall_parts_touching", path);
    if (time.size() != n || episodes.size() != n || heat.size() != n || touching.size() != n)
      throw InputError(path + ": checkpoint wall exposure does not match the beads");
    p.wall_contact_time = std::move(time);
    p.wall_contact_episodes = std::move(episodes);
    p.wall_heat_received = std::move(heat);
    p.wall_parts_touching = std::move(touching);
  }
  auto offsets = record_as<std::size_t>(r, "nl_row_offset", path);
  auto neighbors = record_as<std::uint32_t>(r, "nl_neighbor", path);
  auto history = record_as<Vec3>(r, "nl_history", path);
  if (offsets.size() != n + 1 || offsets.back() != neighbors.size() || history.size() != neighbors.size())
    throw InputError(path + ": checkpoint neighbour list is inconsistent");
  // Absent (older checkpoints) or empty: skin/2 for every bead.
  auto allowances = r.count("nl_allowance") ? record_as<double>(r, "nl_allowance", path) : std::vector<double>{};
  if (!allowances.empty() && allowances.size() != n)
    throw InputError(path + ": checkpoint neighbour allowances do not match the beads");
  sim.neighbors().restore(std::move(offsets), std::move(neighbors), std::move(history), vec3s("nl_build_positions"),
                          record_value<std::uint64_t>(r, "nl_builds", path),
                          std::move(allowances),
                          r.count("nl_block_row") ? record_as<std::size_t>(r, "nl_block_row", path) : std::vector<std::size_t>{});
  const auto heat = record_value<std::array<double, wall_part_count>>(r, "wall_heat", path);
  sim.restore_counters(record_value<double>(r, "time", path), record_value<std::int64_t>(r, "step", path),
                       record_value<double>(r, "drum_angle", path), heat);
  sim.restore_contacts(record_value<std::uint64_t>(r, "contacts", path));
  if (r.count("next_sort_step")) sim.restore_next_sort_step(record_value<std::int64_t>(r, "next_sort_step", path));
}

} // namespace tumble
