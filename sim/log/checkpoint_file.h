#pragma once
// Checkpoint files: named binary records with a checksum, written atomically (temporary name,
// fsync, rename) beside a log as LOG.ckpt.<step>, the last two kept. A torn or corrupted file fails
// its checksum and is passed over for the previous one. What the records hold is the simulator's
// business (sim/core/checkpoint.cpp); this layer only stores and checks them.
//
//   "TUMBLECK" | u32 format | u64 payload bytes | payload | u64 FNV-1a of the payload
//   payload: records of [u32 name bytes][name][u64 value bytes][value]
#include <cstdint>
#include <functional>
#include <map>
#include <memory>

#include "common/error.h"
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tumble {

using CheckpointRecords = std::map<std::string, std::vector<char>>;

// Writes LOG.ckpt.<step> atomically, with the run's identity (the log's run_id) among its records,
// and removes all but the newest `keep` checkpoints of that run (no other file).
void write_checkpoint(const std::string& log_path, const std::string& run_id, std::int64_t step, CheckpointRecords records,
                      int keep = 2);
inline constexpr const char* run_id_record = "run_id";
// The run a checkpoint belongs to ("" for one written before runs had an identity).
std::string checkpoint_run_id(const CheckpointRecords& records);

struct CheckpointEntry {
  std::string path;
  std::int64_t step;
  bool tumble_file; // a regular file that starts as a checkpoint does (not yet checked whole)
};
// Every file with a checkpoint's name beside a log, newest first; none is read.
std::vector<CheckpointEntry> list_checkpoints(const std::string& log_path);
// The most bytes a checkpoint of `beads` beads can hold (every rank's part included).
std::uintmax_t checkpoint_size_bound(std::size_t beads, std::size_t heat_variants = 0);
// Reads one, refusing a file larger than `max_bytes` unread (throws InputError when it is not a
// valid checkpoint). The file is read in pieces: every byte is checked, but only the records that
// `keep` takes (all, without it) are held, so that a rank of a decomposed run holds its own part.
CheckpointRecords read_checkpoint(const std::string& path, std::uintmax_t max_bytes,
                                  const std::function<bool(const std::string&)>& keep = {});

// A checkpoint written record by record, as write_checkpoint writes one (its layout, the run's
// identity, the temporary, fsync and rename, the older ones removed): a decomposed run's rank 0
// adds each rank's part as it arrives, never holding the whole bed's.
class CheckpointWriter {
public:
  CheckpointWriter(const std::string& log_path, const std::string& run_id, std::int64_t step);
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  void add(const std::string& name, const char* value, std::size_t size);
  void add(const std::string& name, const std::vector<char>& value) { add(name, value.data(), value.size()); }
  // Every record, each named `prefix` + its name and erased once written.
  void take(CheckpointRecords& records, const std::string& prefix = "");
  // Every record of a payload (checkpoint_payload's layout), each named `prefix` + its name.
  void add_payload(const char* data, std::size_t size, const std::string& prefix, const std::string& where);
  // The file finished and in place; all but the newest `keep` checkpoints of the run removed.
  void commit(int keep = 2);

private:
  struct File;
  std::unique_ptr<File> file_;
};
// A new run at `log_path` may replace the checkpoints beside it only with --force, and never a
// file with a checkpoint's name that is not one: refused in one line starting with `option`.
void check_checkpoints_replaceable(const std::string& log_path, bool force, const std::string& option);
// The payload alone, records as bytes and back (`where` names the source in an error): what a
// file holds between its header and checksum, and how a decomposed run's ranks send theirs.
std::string checkpoint_payload(const CheckpointRecords& records);
// The same, each record erased from `records` once it is in the payload: the two are never both
// whole in memory (a rank's part of a checkpoint on its way to rank 0).
std::string take_checkpoint_payload(CheckpointRecords& records);
CheckpointRecords parse_checkpoint_payload(const char* data, std::size_t size, const std::string& where);
// Removes every checkpoint file beside a log (files that are not checkpoints stay).
void remove_checkpoints(const std::string& log_path);

// Typed access to records.
template <class T> std::vector<char> record_of(const std::vector<T>& v) {
  const char* p = reinterpret_cast<const char*>(v.data());
  return std::vector<char>(p, p + v.size() * sizeof(T));
}
template <class T> std::vector<char> record_of_value(const T& v) {
  const char* p = reinterpret_cast<const char*>(&v);
  return std::vector<char>(p, p + sizeof(T));
}
template <class T> std::vector<T> record_as(const CheckpointRecords& r, const std::string& name, const std::string& path);
template <class T> T record_value(const CheckpointRecords& r, const std::string& name, const std::string& path) {
  const auto v = record_as<T>(r, name, path);
  if (v.size() != 1) throw InputError(path + ": checkpoint record " + name + " has the wrong size");
  return v[0];
}
std::string record_string(const CheckpointRecords& r, const std::string& name, const std::string& path);

} // namespace tumble

#include "log/checkpoint_file_impl.h"
