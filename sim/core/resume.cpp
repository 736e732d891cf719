// Resuming a run: the newest good checkpoint beside a log, the log cut back to the frames at or
// before it, then the rotating, heated phase continued (core/run_phases.h).
#include <cstdio>
#include <filesystem>
#include <optional>

#include "case/case_keys.h"
#include "case/case_loader.h"
#include "common/error.h"
#include "common/machine.h"
#include "common/safe_files.h"
#include "core/checkpoint.h"
#include "core/run_parameters.h"
#include "core/run_phases.h"
#include "log/checkpoint_file.h"
#include "log/log_copy.h"
#include "log/log_reader.h"
#include "log/log_writer.h"

namespace tumble {
namespace {

// Cuts a log back to its first `frames` run frames by copying them (and the settling frames) into a
// new file (a name of its own, made exclusively) that then replaces it, and goes on writing: HDF5
// cannot shrink a file, and a log whose writer was killed cannot be reopened for writing in
// place. Its chunks are copied as stored (log/log_copy.h); the new file is synced before it
// replaces the log (LogWriter::publish). On any failure it is removed and the log is as it was.
LogWriter cut_log_back(const std::string& path, std::size_t frames, const std::string& command_line) {
  std::optional<LogWriter> cut;
  {
    LogReader old(path);
    LogHeader h = old.header(); // its per-bead series and heat variants too, whatever they are
    h.command_line += " ; resumed: " + command_line;
    cut.emplace(LogWriter::create_unpublished(path, h));
    copy_frames(old, *cut, frames);
  }
  cut->publish(true);
  return std::move(*cut);
}

// The .xmf beside a log is replaced when the resumed run ends: only when it is the log's sidecar
// (an XDMF file), never a file of the user's that took its name since.
void check_sidecar_is_the_logs(const std::string& path) {
  const std::string sidecar = xdmf_path_of(path);
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(sidecar, ec))) return;
  std::string head;
  try {
    head = read_regular_file(sidecar, "XDMF sidecar", 1u << 30).substr(0, 256);
  } catch (const InputError&) {
  }
  if (head.find("<Xdmf") == std::string::npos)
    throw InputError(path + ": " + sidecar + " is not this log's XDMF sidecar (the resumed run would replace it); move it away first");
}

// The newest checkpoint beside a log that is whole and of its run, and what it says.
struct FoundCheckpoint {
  CheckpointRecords records;
  std::string path;
  std::size_t keep_frames = 0; // the log's run frames at or before it
};

// Why a log has no checkpoint at all, in one line.
[[noreturn]] void no_checkpoint(const std::string& path, const LogReader& old) {
  const Case logged = load_case_text(old.header().case_text, path + " (its stored case)");
  if (logged.checkpoint.interval_s == 0 && logged.checkpoint.wall_interval_s == 0)
    throw InputError(path + ": no checkpoint beside this log: its case has " +
                     key_pattern(case_keys::checkpoint_interval) + " and " +
                     std::string(case_keys::checkpoint_wall_interval.name) +
                     " 0; it cannot be resumed");
  throw InputError(path + ": no checkpoint beside this log: the run stopped before its first one (written when "
                          "settling ends, at t = 0); it cannot be resumed, run it again");
}

// Newest first, the first that is whole and of this run (its run_id the log's); each read only
// when no larger than a checkpoint of this many beads can be.
FoundCheckpoint find_checkpoint(const std::string& path, bool say_skips, const DomainLink* domain) {
  const LogReader old(path);
  const auto entries = list_checkpoints(path);
  if (entries.empty()) no_checkpoint(path, old);
  FoundCheckpoint found;
  const std::uintmax_t bound = checkpoint_size_bound(old.particle_count(), old.header().heat_variants.size());
  for (const auto& e : entries) {
    if (!e.tumble_file) continue; // a file with a checkpoint's name, not one: not ours to read
    try {
      found.records = read_checkpoint(e.path, bound, checkpoint_part_filter()); // the top records: the run's, and "ranks"
    } catch (const InputError& err) {
      if (say_skips) std::fprintf(stderr, "tumble-sim: skipping %s\n", err.what());
      continue;
    }
    if (checkpoint_run_id(found.records) != old.header().run_id) {
      if (say_skips) std::fprintf(stderr, "tumble-sim: skipping %s: a checkpoint of another run\n", e.path.c_str());
      continue;
    }
    found.path = e.path;
    break;
  }
  if (found.path.empty()) throw InputError(path + ": every checkpoint beside this log is damaged or of another run; it cannot be resumed");
  // A decomposed run's checkpoint: on as many ranks, each reads its own part alone; on another
  // count, every part (the bed is split anew).
  const int ranks_then = checkpoint_ranks(found.records, found.path), ranks_now = domain ? domain->ranks() : 1;
  if (ranks_then > 1)
    found.records = read_checkpoint(found.path, bound, ranks_then == ranks_now ? checkpoint_part_filter(domain->rank())
                                                                               : std::function<bool(const std::string&)>());
  const CheckpointInfo info = checkpoint_info(found.records, found.path);
  if (info.case_text != old.header().case_text)
    throw InputError(found.path + ": this checkpoint was made by a different case than " + path + "; refusing to resume");
  found.keep_frames = info.log_frames;
  if (found.keep_frames > old.frame_count())
    throw InputError(found.path + ": the checkpoint is newer than the log's last frame; the log is damaged");
  return found;
}

// The checkpointed state into the simulation: a checkpoint of N ranks resumes on N ranks bit for
// bit (each takes its own part back); on another count (a lone run included) the bed is taken
// whole and split anew, not bit for bit.
void restore_state(Simulation& sim, CheckpointRecords records, const std::string& path, DomainLink* domain, int ranks_then) {
  const int ranks_now = domain ? domain->ranks() : 1;
  const bool own_part = ranks_then > 1 && ranks_then == ranks_now;
  if (ranks_then > 1 && !own_part)
    records = whole_bed_records(records, path, sim.beads());
  else if (own_part) records = rank_records(records, domain->rank(), path);
  const auto species = record_as<std::int32_t>(records, "species", path);
  sim.place_beads(std::vector<int>(species.begin(), species.end()), record_as<Vec3>(records, "position", path), {}, true);
  // Each record is freed as it is taken into the state (the domain's state kept for below).
  const std::uint64_t owned = own_part ? record_value<std::uint64_t>(records, "domain_owned", path) : 0;
  const std::vector<double> domain_state = own_part ? record_as<double>(records, "domain_state", path) : std::vector<double>();
  sim.restore(
      restore_checkpoint(sim.checkpointed(), sim.counters(), std::move(records), path, own_part));
  sim.set_drum_speed(sim.parameters().drum_speed_rad_s);
  sim.set_heat(sim.parameters().heat_enabled);
  if (own_part) {
    sim.beads().owned = static_cast<std::size_t>(owned);
    domain->restore_state(domain_state, sim.beads());
    sim.attach(domain, false);
  } else if (domain) {
    // Every rank holds the whole bed: the walls' heat so far is counted once, on rank 0.
    if (domain->rank() != 0)
      sim.restore(restarted(sim.counters(), sim.time(), sim.step_count(), sim.drum_angle()));
    sim.attach(domain, true);
  }
}

// The resume's line: from where, on what, and whether bit for bit.
void say_resuming(const std::string& path, const CheckpointInfo& info, std::size_t keep_frames, int threads, int ranks_then,
                  const DomainLink* domain) {
  const int ranks_now = domain ? domain->ranks() : 1;
  const std::string how = ranks_then == ranks_now ? (ranks_now > 1 ? " bit for bit" : "")
                                                  : " (checkpointed on " + std::to_string(ranks_then) + " rank" + (ranks_then > 1 ? "s" : "") +
                                                        ": the run goes on from the same state, not bit for bit)";
  const std::string on = domain ? std::to_string(ranks_now) + " ranks x " : "";
  std::fprintf(stderr, "tumble-sim: resuming %s from step %lld (t = %.4f s, %zu frames kept) on %s%d thread%s%s\n", path.c_str(),
               static_cast<long long>(info.step), info.time_s, keep_frames, on.c_str(), threads, threads == 1 ? "" : "s",
               how.c_str());
}

} // namespace

int resume_run(const RunOptions& o) {
  const std::string& path = o.log_path;
  require_regular_file(path, "log");
  // A log another process is writing (a run, a resume) is not resumed under it.
  DomainLink* const domain = o.domain;
  const bool writes = !domain || domain->rank() == 0;
  WriterLock lock;
  if (writes) {
    lock = WriterLock::lock(path, path);
    check_sidecar_is_the_logs(path);
  }
  FoundCheckpoint found = find_checkpoint(path, writes, domain);
  const CheckpointInfo info = checkpoint_info(found.records, found.path);
  const RunParameters params = resolve_run(load_case_text(info.case_text, path + " (its stored case)"));
  const double duration = o.duration_s >= 0 ? o.duration_s : info.duration_s;
  if (info.step >= total_steps_of(params.schedule, duration, params.time_step_s))
    throw InputError(path + ": the run is finished (t = " + std::to_string(info.time_s) +
                     " s); give a longer --duration to extend it");
  RunOptions resumed = o;
  // The checkpoint's thread count, unless given, and no more than this machine's CPUs.
  resumed.threads = o.threads > 0 ? o.threads : std::min(info.threads, usable_cpus());
  const int ranks_then = checkpoint_ranks(found.records, found.path);
  Simulation sim(params, resumed.threads);
  restore_state(sim, std::move(found.records), found.path, domain, ranks_then);
  if (domain) domain->barrier(); // every rank has read the log and its checkpoint before it is cut back
  if (!writes) {
    FrameOutput frames(params.source, nullptr, params.schedule.write_velocities);
    return tumble(sim, {params, frames, nullptr, resumed}, duration);
  }
  LogWriter log = cut_log_back(path, found.keep_frames, o.command_line);
  lock.release(); // the old file's; the new one is the writer's
  say_resuming(path, info, found.keep_frames, resumed.threads, ranks_then, domain);
  FrameOutput frames(params.source, &log, params.schedule.write_velocities);
  return tumble(sim, {params, frames, &log, resumed}, duration);
}

} // namespace tumble
