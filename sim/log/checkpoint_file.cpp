#include "log/checkpoint_file.h"

#include "common/output_path.h"
#include "common/safe_files.h"

#include <algorithm>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tumble {
namespace fs = std::filesystem;
namespace {

constexpr char magic[8] = {'T', 'U', 'M', 'B', 'L', 'E', 'C', 'K'};
constexpr std::uint32_t format = 1;

std::uint64_t fnv1a(const char* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(p[i])) * 1099511628211ull;
  return h;
}

template <class T> void put(std::string& s, const T& v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); }

std::string prefix_of(const std::string& log_path) { return fs::path(log_path).filename().string() + ".ckpt."; }
fs::path dir_of(const std::string& log_path) {
  const fs::path d = fs::path(log_path).parent_path();
  return d.empty() ? fs::path(".") : d;
}

// The bytes a checkpoint file starts with.
bool starts_with_magic(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return false;
  struct stat st {};
  char head[8] = {};
  const bool ok = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::read(fd, head, 8) == 8 && std::memcmp(head, magic, 8) == 0;
  ::close(fd);
  return ok;
}

} // namespace

std::string checkpoint_payload(const CheckpointRecords& records) {
  std::string payload;
  for (const auto& [name, value] : records) {
    put(payload, static_cast<std::uint32_t>(name.size()));
    payload += name;
    put(payload, static_cast<std::uint64_t>(value.size()));
    payload.append(value.data(), value.size());
  }
  return payload;
}

CheckpointRecords parse_checkpoint_payload(const char* data, std::size_t size, const std::string& where) {
  CheckpointRecords out;
  std::size_t at = 0;
  while (at < size) {
    std::uint32_t nl;
    std::uint64_t vl;
    if (at + 4 > size) throw InputError(where + ": checkpoint layout is broken");
    std::memcpy(&nl, data + at, 4);
    at += 4;
    if (at + nl + 8 > size) throw InputError(where + ": checkpoint layout is broken");
    std::string name(data + at, nl);
    at += nl;
    std::memcpy(&vl, data + at, 8);
    at += 8;
    if (at + vl > size) throw InputError(where + ": checkpoint layout is broken");
    out[name] = std::vector<char>(data + at, data + at + vl);
    at += vl;
  }
  return out;
}

void write_checkpoint(const std::string& log_path, const std::string& run_id, std::int64_t step, CheckpointRecords records,
                      int keep) {
  records[run_id_record] = std::vector<char>(run_id.begin(), run_id.end());
  const std::string payload = checkpoint_payload(records);
  std::string file(magic, 8);
  put(file, format);
  put(file, static_cast<std::uint64_t>(payload.size()));
  file += payload;
  put(file, fnv1a(payload.data(), payload.size()));
  char name[32];
  std::snprintf(name, sizeof name, "%012lld", static_cast<long long>(step));
  const fs::path target = dir_of(log_path) / (prefix_of(log_path) + name);
  // Written whole under a name of its own (made exclusively) and synced, then renamed: over an
  // earlier checkpoint file of this step (a damaged one a resume passed over), never over a file
  // that is not a checkpoint.
  AtomicOutput out(target.string(), starts_with_magic(target.string()), "checkpoint");
  out.write(file.data(), file.size(), "checkpoint");
  if (::fsync(out.fd()) != 0) throw InputError(write_failure(target.string(), "checkpoint, fsync"));
  out.commit();
  // The directory entry too, so the rename survives a power loss.
  if (const int dfd = ::open(dir_of(log_path).c_str(), O_RDONLY | O_CLOEXEC); dfd >= 0) ::fsync(dfd), ::close(dfd);
  // All but the newest `keep` of this run's checkpoints go; nothing else is touched (a file
  // with a checkpoint's name that is not one of this run's stays).
  int kept = 0;
  const std::uintmax_t bound = 4 * file.size() + (1u << 20);
  for (const auto& e : list_checkpoints(log_path)) {
    try {
      if (checkpoint_run_id(read_checkpoint(e.path, bound)) != run_id) continue;
    } catch (const InputError&) {
      continue;
    }
    if (++kept > keep) ::unlink(e.path.c_str());
  }
}

std::uintmax_t checkpoint_size_bound(std::size_t beads, std::size_t heat_variants) {
  return (std::uintmax_t{1} << 24) + (std::uintmax_t{16384} + std::uintmax_t{64} * heat_variants) * beads;
}

CheckpointRecords read_checkpoint(const std::string& path, std::uintmax_t max_bytes) {
  // A regular file no larger than a checkpoint of its log can be: a FIFO, a device or a sparse
  // giant with a checkpoint's name is refused before it is read.
  const std::string data = read_regular_file(path, "tumble checkpoint", max_bytes);
  if (data.size() < 28 || data.compare(0, 8, std::string(magic, 8)) != 0) throw InputError(path + ": not a tumble checkpoint");
  std::uint32_t fmt;
  std::uint64_t len;
  std::memcpy(&fmt, data.data() + 8, 4);
  std::memcpy(&len, data.data() + 12, 8);
  if (fmt != format) throw InputError(path + ": checkpoint format " + std::to_string(fmt) + " is not one this tumble reads");
  if (len > data.size() || data.size() != 20 + len + 8) throw InputError(path + ": checkpoint is truncated (torn write)");
  std::uint64_t sum;
  std::memcpy(&sum, data.data() + 20 + len, 8);
  if (sum != fnv1a(data.data() + 20, len)) throw InputError(path + ": checkpoint checksum does not match (corrupted)");
  return parse_checkpoint_payload(data.data() + 20, len, path);
}

std::string checkpoint_run_id(const CheckpointRecords& records) {
  const auto it = records.find(run_id_record);
  return it == records.end() ? std::string() : std::string(it->second.begin(), it->second.end());
}

std::vector<CheckpointEntry> list_checkpoints(const std::string& log_path) {
  std::vector<CheckpointEntry> out;
  const std::string prefix = prefix_of(log_path);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_of(log_path), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || name.size() != prefix.size() + 12) continue;
    const std::string digits = name.substr(prefix.size());
    if (!std::all_of(digits.begin(), digits.end(), ::isdigit)) continue;
    out.push_back({e.path().string(), std::stoll(digits), starts_with_magic(e.path().string())});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.step > b.step; });
  return out;
}

void check_checkpoints_replaceable(const std::string& log_path, bool force, const std::string& option) {
  for (const auto& c : list_checkpoints(log_path)) {
    if (!c.tumble_file)
      throw InputError(option + " " + log_path + ": " + c.path + " has a checkpoint's name but is not a tumble checkpoint; "
                       "move it away first");
    if (!force)
      throw InputError(option + " " + log_path + ": " + c.path + " (a checkpoint of an earlier run) lies beside it; use "
                       "--force to replace that run, checkpoints included");
  }
}

void remove_checkpoints(const std::string& log_path) {
  for (const auto& c : list_checkpoints(log_path))
    if (c.tumble_file) ::unlink(c.path.c_str());
}

std::string record_string(const CheckpointRecords& r, const std::string& name, const std::string& path) {
  const auto v = record_as<char>(r, name, path);
  return std::string(v.begin(), v.end());
}

} // namespace tumble
