#include "core/checkpoint.h"

#include <memory>

#include "common/error.h"
#include "log/log_types.h"

#include <cstring>
#include <numeric>

namespace tumble {

namespace {
// Heat channel c's wall heat: "wall_heat" for the run's own, "wall_heat@<variant>" for a variant's.
std::string wall_heat_record(const std::string& channel) {
  return channel_name("wall_heat", channel);
}
bool is_wall_heat_record(const std::string& name) { return quantity_of(name) == "wall_heat"; }

// The clock, the drum's angle, every heat channel's walls' ledger (the channels `expected`
// names), the contacts and the next re-sort (absent in older checkpoints: at the step).
RunCounters counters_of(const CheckpointRecords& r, const RunCounters& expected,
                        const std::string& path) {
  RunCounters c = expected;
  c.time = record_value<double>(r, "time", path);
  c.step = record_value<std::int64_t>(r, "step", path);
  c.drum_angle = record_value<double>(r, "drum_angle", path);
  c.wall_heat.assign(c.channels.size(), {});
  for (std::size_t k = 0; k < c.channels.size(); ++k) {
    const std::string name = wall_heat_record(c.channels[k]);
    if (k > 0 && !r.count(name))
      throw InputError(path + ": checkpoint record '" + name +
                       "' is missing (a heat variant the checkpointed run did not have)");
    c.wall_heat[k] = record_value<std::array<double, wall_part_count>>(r, name, path);
  }
  c.contacts = static_cast<std::size_t>(record_value<std::uint64_t>(r, "contacts", path));
  c.next_sort_step =
      r.count("next_sort_step") ? record_value<std::int64_t>(r, "next_sort_step", path) : c.step;
  return c;
}
} // namespace

CheckpointRecords checkpoint_records(const CheckpointedRun& run, const RunCounters& counters,
                                     const std::string& case_text, std::size_t log_frames,
                                     double duration_s) {
  const BeadState& p = run.beads;
  CheckpointRecords r;
  r["case_text"] = std::vector<char>(case_text.begin(), case_text.end());
  r["step"] = record_of_value(counters.step);
  r["time"] = record_of_value(counters.time);
  r["drum_angle"] = record_of_value(counters.drum_angle);
  for (std::size_t c = 0; c < counters.channels.size(); ++c)
    r[wall_heat_record(counters.channels[c])] = record_of_value(counters.wall_heat[c]);
  r["log_frames"] = record_of_value(static_cast<std::uint64_t>(log_frames));
  r["threads"] = record_of_value(counters.threads);
  r["duration"] = record_of_value(duration_s);
  r["contacts"] = record_of_value(static_cast<std::uint64_t>(counters.contacts));
  r["next_sort_step"] = record_of_value(counters.next_sort_step);
  // Every checkpointed field of the store (state/bead_fields.h), the walls' ξ with them as
  // "wall_history"; then the listed pairs' (record names kept from before "ξ").
  // A field of heat channels as one record per channel, "<field>@<variant>" for a variant's.
  bead_field::for_each(p, [&](const char* name, const auto& v, unsigned sets) {
    if (!(sets & bead_field::checkpoint))
      return;
    if constexpr (bead_field::is_channels<std::decay_t<decltype(v)>>)
      for (std::size_t c = 0; c < v.width; ++c)
        r[channel_name(name, v.channel_names[c])] = record_of(v.channel(c));
    else
      r[name] = record_of(bead_field::elements_of(v));
  });
  const NeighborList& nl = run.pairs;
  r["nl_row_offset"] = record_of(nl.offset_array());
  r["nl_neighbor"] = record_of(nl.partner_array());
  r["nl_history"] = record_of(nl.tangential_overlap_array());
  r["nl_build_positions"] = record_of(nl.build_positions());
  r["nl_builds"] = record_of_value(static_cast<std::uint64_t>(nl.builds()));
  r["nl_allowance"] = record_of(nl.allowances());
  r["nl_block_row"] = record_of(run.contact_loop.block_rows());
  if (run.domain) {
    r["domain_owned"] = record_of_value(static_cast<std::uint64_t>(p.owned));
    r["domain_state"] = record_of(run.domain->state());
  }
  return r;
}

CheckpointInfo checkpoint_info(const CheckpointRecords& r, const std::string& path) {
  return {record_value<std::int64_t>(r, "step", path), record_value<double>(r, "time", path),
          static_cast<std::size_t>(record_value<std::uint64_t>(r, "log_frames", path)), record_value<int>(r, "threads", path),
          record_value<double>(r, "duration", path), record_string(r, "case_text", path)};
}

namespace {
// The neighbour list as it was at the checkpoint, and the contact loop's blocks for it; the
// list's records freed once taken.
void restore_neighbor_list(const CheckpointedRun& run, CheckpointRecords& r,
                           const std::string& path) {
  const std::size_t n = run.beads.size();
  auto offsets = record_as<std::size_t>(r, "nl_row_offset", path);
  auto partners = record_as<std::uint32_t>(r, "nl_neighbor", path);
  auto xi = record_as<Vec3>(r, "nl_history", path);
  r.erase("nl_row_offset"), r.erase("nl_neighbor"), r.erase("nl_history");
  if (offsets.size() != n + 1 || offsets.back() != partners.size() || xi.size() != partners.size())
    throw InputError(path + ": checkpoint neighbour list is inconsistent");
  // Absent (older checkpoints) or empty: skin/2 for every bead.
  auto allowances = r.count("nl_allowance") ? record_as<double>(r, "nl_allowance", path) : std::vector<double>{};
  if (!allowances.empty() && allowances.size() != n)
    throw InputError(path + ": checkpoint neighbour allowances do not match the beads");
  // Empty build positions (a decomposed run's checkpoint taken whole): rebuilt at the next step.
  auto built = record_as<Vec3>(r, "nl_build_positions", path);
  if (!built.empty() && built.size() != n) throw InputError(path + ": checkpoint neighbour build positions do not match the beads");
  run.pairs.restore(std::move(offsets), std::move(partners), std::move(xi), std::move(built),
                    record_value<std::uint64_t>(r, "nl_builds", path), std::move(allowances));
  // The contact loop's blocks were balanced by the contacts live at the build, which have
  // changed since: the saved blocks come back, or the sums would be added in another order.
  run.contact_loop.restore_blocks(run.pairs, r.count("nl_block_row")
                                                 ? record_as<std::size_t>(r, "nl_block_row", path)
                                                 : std::vector<std::size_t>{});
}

// A checkpoint's record of a field of `per_bead` values a bead into `out`, checked against the n
// beads and taken out of r; false, `out` untouched, when it is absent and may be (a field of the
// wall exposure, absent from checkpoints before it: it then starts at zero).
template <class T>
bool take_record(CheckpointRecords& r, const std::string& record, unsigned sets, std::size_t n,
                 std::size_t per_bead, const std::string& path, std::vector<T>& out) {
  if (!r.count(record)) {
    if (sets & bead_field::since_exposure)
      return false;
    throw InputError(path + ": checkpoint record '" + record + "' is missing");
  }
  auto values = record_as<T>(r, record, path);
  if (values.size() != n * per_bead)
    throw InputError(path + ": checkpoint record '" + record + "' holds " +
                     std::to_string(values.size()) + " values, the case's " + std::to_string(n) +
                     " beads " + std::to_string(n * per_bead) +
                     (per_bead > 1 ? " (its drum's wall slots differ)" : ""));
  out = std::move(values);
  r.erase(record);
  return true;
}
} // namespace

RunCounters restore_checkpoint(const CheckpointedRun& run, const RunCounters& expected,
                               CheckpointRecords r, const std::string& path, bool part_of_bed) {
  BeadState& p = run.beads;
  const std::size_t n = p.size();
  if (record_as<std::int32_t>(r, "species", path) != p.species)
    throw InputError(path + ": the checkpoint's beads are not the case's (species differ)");
  if (r.count("bead_id")) { // absent in checkpoints from before the beads were sorted: id order
    auto id = record_as<std::uint32_t>(r, "bead_id", path);
    std::vector<bool> seen(n, false);
    for (auto b : id) {
      if (part_of_bed) break; // a rank's part: checked against the whole bed by the decomposition
      if (b >= n || seen[b]) throw InputError(path + ": checkpoint bead ids are not a permutation of the beads");
      seen[b] = true;
    }
    if (id.size() != n) throw InputError(path + ": checkpoint bead ids do not match the beads");
    p.id = std::move(id);
  }
  // Every checkpointed field (state/bead_fields.h) but the two checked above; the wall exposure's
  // are absent in checkpoints from before it (1.0 logs) and then start at zero.
  bead_field::for_each(p, [&](const char* name, auto& v, unsigned sets) {
    const std::string record(name);
    if (!(sets & bead_field::checkpoint) || record == "species" || record == "bead_id") return;
    using V = std::decay_t<decltype(v)>;
    if constexpr (bead_field::is_channels<V>) { // one record per heat channel
      std::vector<double> values;
      for (std::size_t c = 0; c < v.width; ++c)
        if (take_record(r, channel_name(name, v.channel_names[c]), sets, n, 1, path, values))
          v.set_channel(c, values);
    } else {
      take_record(r, record, sets, n, bead_field::per_bead(v), path, bead_field::elements_of(v));
    }
  });
  p.refresh_wall_touching();
  restore_neighbor_list(run, r, path);
  return counters_of(r, expected, path);
}

} // namespace tumble

namespace tumble {
namespace {

std::string rank_prefix(int k) { return "rank" + std::to_string(k) + "/"; }

// The records every rank holds alike, kept at the top of a decomposed run's checkpoint.
const char* const shared_records[] = {"case_text", "step", "time", "drum_angle", "log_frames", "threads", "duration"};

} // namespace

void write_rank_checkpoint(DomainLink& domain, const std::string& log_path, const std::string& run_id, std::int64_t step,
                           CheckpointRecords local) {
  std::unique_ptr<CheckpointWriter> file;
  if (domain.rank() == 0) {
    file = std::make_unique<CheckpointWriter>(log_path, run_id, step);
    for (const char* name : shared_records) file->add(name, local.at(name));
    file->take(local, rank_prefix(0));
  }
  // The other ranks' records one at a time, each freed once sent.
  domain.pieces_to_rank0(
      [&](std::string& piece) {
        if (local.empty()) return false;
        CheckpointRecords one;
        one.insert(local.extract(local.begin()));
        piece = take_checkpoint_payload(one);
        return true;
      },
      [&](int k, const std::string& arrived) {
        file->add_payload(arrived.data(), arrived.size(), rank_prefix(k), "rank " + std::to_string(k) + "'s checkpoint records");
      });
  if (!file) return;
  file->add("ranks", record_of_value(static_cast<std::int32_t>(domain.ranks())));
  file->commit();
}

std::function<bool(const std::string&)> checkpoint_part_filter(int rank) {
  const std::string mine = rank >= 0 ? rank_prefix(rank) : std::string();
  return [mine](const std::string& name) {
    return name.find('/') == std::string::npos || (!mine.empty() && name.compare(0, mine.size(), mine) == 0);
  };
}

int checkpoint_ranks(const CheckpointRecords& r, const std::string& path) {
  if (!r.count("ranks")) return 1;
  const int ranks = record_value<std::int32_t>(r, "ranks", path);
  if (ranks < 1) throw InputError(path + ": checkpoint record 'ranks' is " + std::to_string(ranks));
  return ranks;
}

CheckpointRecords rank_records(const CheckpointRecords& r, int rank, const std::string& path) {
  const std::string prefix = rank_prefix(rank);
  CheckpointRecords out;
  for (auto it = r.lower_bound(prefix); it != r.end() && it->first.compare(0, prefix.size(), prefix) == 0; ++it)
    out[it->first.substr(prefix.size())] = it->second;
  if (out.empty()) throw InputError(path + ": checkpoint has no records of rank " + std::to_string(rank));
  return out;
}

namespace {

// A decomposed run's checkpoint as its ranks' parts, with each rank's owned beads.
struct RankParts {
  std::vector<CheckpointRecords> part;
  std::vector<std::size_t> owned;
  std::size_t beads = 0; // the whole bed
};

RankParts rank_parts(const CheckpointRecords& r, const std::string& path) {
  RankParts p;
  const int ranks = checkpoint_ranks(r, path);
  for (int k = 0; k < ranks; ++k) {
    p.part.push_back(rank_records(r, k, path));
    p.owned.push_back(static_cast<std::size_t>(record_value<std::uint64_t>(p.part.back(), "domain_owned", path)));
    p.beads += p.owned.back();
  }
  std::vector<int> seen(p.beads, 0); // each bead on exactly one rank
  for (std::size_t k = 0; k < p.part.size(); ++k) {
    const auto id = record_as<std::uint32_t>(p.part[k], "bead_id", path);
    for (std::size_t i = 0; i < p.owned[k] && i < id.size(); ++i)
      if (id[i] < p.beads && seen[id[i]]++) throw InputError(path + ": bead " + std::to_string(id[i]) + " is owned by two ranks");
  }
  return p;
}

// A per-bead record of `bytes` bytes per bead, from the ranks' owned beads into id order.
std::vector<char> in_id_order(const RankParts& p, const std::string& name, std::size_t bytes, const std::string& path) {
  std::vector<char> whole(p.beads * bytes);
  for (std::size_t k = 0; k < p.part.size(); ++k) {
    const auto id = record_as<std::uint32_t>(p.part[k], "bead_id", path);
    const auto record = p.part[k].find(name);
    if (record == p.part[k].end()) throw InputError(path + ": checkpoint record '" + name + "' is missing");
    const std::vector<char>& v = record->second;
    if (id.size() < p.owned[k] || v.size() < p.owned[k] * bytes)
      throw InputError(path + ": rank " + std::to_string(k) + "'s record '" + name + "' is shorter than its beads");
    for (std::size_t i = 0; i < p.owned[k]; ++i) {
      if (id[i] >= p.beads)
        throw InputError(path + ": rank " + std::to_string(k) + " holds bead " + std::to_string(id[i]) + " of a bed of " + std::to_string(p.beads));
      std::memcpy(whole.data() + id[i] * bytes, v.data() + i * bytes, bytes);
    }
  }
  return whole;
}

// The live contacts of every rank, each in the row of its lower bead id, ξ oriented from it.
std::vector<NeighborList::Carried> live_contacts(const RankParts& p, const std::string& path) {
  std::vector<NeighborList::Carried> contacts;
  for (std::size_t k = 0; k < p.part.size(); ++k) {
    const auto id = record_as<std::uint32_t>(p.part[k], "bead_id", path);
    const auto offsets = record_as<std::size_t>(p.part[k], "nl_row_offset", path);
    const auto partner = record_as<std::uint32_t>(p.part[k], "nl_neighbor", path);
    const auto xi = record_as<Vec3>(p.part[k], "nl_history", path);
    if (offsets.size() != id.size() + 1 || offsets.back() != partner.size() || xi.size() != partner.size())
      throw InputError(path + ": rank " + std::to_string(k) + "'s neighbour list is inconsistent");
    for (std::size_t i = 0; i < p.owned[k]; ++i)
      for (std::size_t e = offsets[i]; e < offsets[i + 1]; ++e) {
        if (xi[e].isZero(0)) continue;
        if (partner[e] >= id.size()) throw InputError(path + ": rank " + std::to_string(k) + "'s neighbour list names a bead it lacks");
        const std::uint32_t a = id[i], b = id[partner[e]];
        contacts.push_back({std::min(a, b), std::max(a, b), a < b ? xi[e] : Vec3(-xi[e])});
      }
  }
  return contacts;
}

} // namespace

CheckpointRecords whole_bed_records(const CheckpointRecords& r, const std::string& path,
                                    const BeadState& layout) {
  const RankParts p = rank_parts(r, path);
  const std::size_t n = p.beads;
  CheckpointRecords out;
  for (const char* name : shared_records) out[name] = r.at(name);
  const auto wall = p.part[0].find("wall_history");
  if (wall == p.part[0].end()) throw InputError(path + ": checkpoint record 'wall_history' is missing");
  const std::size_t slots = wall->second.size() / sizeof(Vec3) /
                            std::max<std::size_t>(1, record_as<std::uint32_t>(p.part[0], "bead_id", path).size());
  // Every checkpointed field of the registry (state/bead_fields.h) but the log numbers, made anew.
  // (a field of heat channels: one record per channel, one double a bead)
  bead_field::for_each(layout, [&](const char* name, const auto& v, unsigned sets) {
    if (!(sets & bead_field::checkpoint) || std::string(name) == "bead_id")
      return;
    using V = std::decay_t<decltype(v)>;
    auto merge = [&](const std::string& record, std::size_t bytes) {
      if (!(sets & bead_field::since_exposure) || p.part[0].count(record))
        out[record] = in_id_order(p, record, bytes, path);
    };
    if constexpr (bead_field::is_channels<V>)
      for (std::size_t c = 0; c < v.width; ++c)
        merge(channel_name(name, v.channel_names[c]), sizeof(double));
    else
      merge(name, bead_field::is_slots<V> ? slots * sizeof(bead_field::element_of<V>)
                                          : sizeof(bead_field::element_of<V>));
  });
  std::vector<std::uint32_t> identity(n);
  std::iota(identity.begin(), identity.end(), 0u);
  out["bead_id"] = record_of(identity);
  NeighborList list;
  list.carry(n, live_contacts(p, path));
  out["nl_row_offset"] = record_of(list.offset_array());
  out["nl_neighbor"] = record_of(list.partner_array());
  out["nl_history"] = record_of(list.tangential_overlap_array());
  out["nl_build_positions"] = {};
  out["nl_builds"] = p.part[0].at("nl_builds");
  out["nl_allowance"] = {};
  // Each heat channel's wall heat, summed over the ranks.
  for (const auto& [name, record] : p.part[0]) {
    if (!is_wall_heat_record(name)) continue;
    std::array<double, wall_part_count> wall_heat{};
    for (const auto& part : p.part) {
      const auto q = record_value<std::array<double, wall_part_count>>(part, name, path);
      for (std::size_t w = 0; w < wall_part_count; ++w) wall_heat[w] += q[w];
    }
    out[name] = record_of_value(wall_heat);
  }
  std::uint64_t touching = 0;
  for (const auto& part : p.part) touching += record_value<std::uint64_t>(part, "contacts", path);
  out["contacts"] = record_of_value(touching);
  out["next_sort_step"] = r.at("step");
  return out;
}

} // namespace tumble
