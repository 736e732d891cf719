#include "log/checkpoint_file.h"

#include "common/output_path.h"
#include "common/safe_files.h"

#include <algorithm>
#include <cerrno>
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

std::string take_checkpoint_payload(CheckpointRecords& records) {
  std::string payload;
  std::size_t bytes = 0;
  for (const auto& [name, value] : records) bytes += 12 + name.size() + value.size();
  payload.reserve(bytes);
  for (auto it = records.begin(); it != records.end(); it = records.erase(it)) {
    put(payload, static_cast<std::uint32_t>(it->first.size()));
    payload += it->first;
    put(payload, static_cast<std::uint64_t>(it->second.size()));
    payload.append(it->second.data(), it->second.size());
  }
  return payload;
}

namespace {
// Each record of a payload (checkpoint_payload's layout) to visit(name, value, value bytes), in
// order; throws at the first that does not fit in what is left (a layout cut short or broken).
template <class Visit> void for_each_payload_record(const char* data, std::size_t size, const std::string& where, Visit&& visit) {
  std::size_t at = 0;
  while (at < size) {
    std::uint32_t nl;
    std::uint64_t vl;
    if (size - at < 4) throw InputError(where + ": checkpoint layout is broken");
    std::memcpy(&nl, data + at, 4);
    at += 4;
    if (nl > size - at || size - at - nl < 8) throw InputError(where + ": checkpoint layout is broken");
    const std::string name(data + at, nl);
    at += nl;
    std::memcpy(&vl, data + at, 8);
    at += 8;
    if (vl > size - at) throw InputError(where + ": checkpoint layout is broken");
    visit(name, data + at, static_cast<std::size_t>(vl));
    at += static_cast<std::size_t>(vl);
  }
}
} // namespace

CheckpointRecords parse_checkpoint_payload(const char* data, std::size_t size, const std::string& where) {
  CheckpointRecords out;
  for_each_payload_record(data, size, where, [&](const std::string& name, const char* value, std::size_t bytes) {
    out[name] = std::vector<char>(value, value + bytes);
  });
  return out;
}

struct CheckpointWriter::File {
  File(const std::string& log_path, const std::string& run_id, std::int64_t step)
      : log_path(log_path), run_id(run_id), target(target_of(log_path, step)),
        out(target.string(), starts_with_magic(target.string()), "checkpoint") {
    buffer.append(magic, 8);
    put(buffer, format);
    put(buffer, std::uint64_t{0}); // the payload's length, written at commit
  }
  static fs::path target_of(const std::string& log_path, std::int64_t step) {
    char name[32];
    std::snprintf(name, sizeof name, "%012lld", static_cast<long long>(step));
    return dir_of(log_path) / (prefix_of(log_path) + name);
  }
  // Payload bytes: hashed, counted and buffered (written out a few MiB at a time).
  void payload(const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ static_cast<unsigned char>(p[i])) * 1099511628211ull;
    length += n;
    buffer.append(p, n);
    if (buffer.size() >= (std::size_t{4} << 20)) flush();
  }
  void flush() {
    out.write(buffer.data(), buffer.size(), "checkpoint");
    buffer.clear();
  }
  std::string log_path, run_id;
  fs::path target;
  AtomicOutput out;
  std::string buffer;
  std::uint64_t hash = 1469598103934665603ull, length = 0;
  bool has_run_id = false;
};

CheckpointWriter::CheckpointWriter(const std::string& log_path, const std::string& run_id, std::int64_t step)
    : file_(std::make_unique<File>(log_path, run_id, step)) {}
CheckpointWriter::~CheckpointWriter() = default;

void CheckpointWriter::add(const std::string& name, const char* value, std::size_t size) {
  File& f = *file_;
  if (name == run_id_record) f.has_run_id = true;
  const auto name_bytes = static_cast<std::uint32_t>(name.size());
  const auto value_bytes = static_cast<std::uint64_t>(size);
  f.payload(reinterpret_cast<const char*>(&name_bytes), 4);
  f.payload(name.data(), name.size());
  f.payload(reinterpret_cast<const char*>(&value_bytes), 8);
  f.payload(value, size);
}

void CheckpointWriter::take(CheckpointRecords& records, const std::string& prefix) {
  for (auto it = records.begin(); it != records.end(); it = records.erase(it)) add(prefix + it->first, it->second);
}

void CheckpointWriter::add_payload(const char* data, std::size_t size, const std::string& prefix, const std::string& where) {
  for_each_payload_record(data, size, where, [](const std::string&, const char*, std::size_t) {}); // whole, before any is added
  for_each_payload_record(data, size, where,
                          [&](const std::string& name, const char* value, std::size_t bytes) { add(prefix + name, value, bytes); });
}

void CheckpointWriter::commit(int keep) {
  File& f = *file_;
  if (!f.has_run_id) add(run_id_record, f.run_id.data(), f.run_id.size());
  put(f.buffer, f.hash);
  f.flush();
  // The payload's length into the header (the file was written front to back until now).
  const std::uint64_t length = f.length;
  if (::pwrite(f.out.fd(), &length, sizeof length, 12) != static_cast<ssize_t>(sizeof length))
    throw InputError(write_failure(f.target.string(), std::string("checkpoint, writing its length: ") + std::strerror(errno)));
  // Written whole under a name of its own (made exclusively) and synced, then renamed: over an
  // earlier checkpoint file of this step (a damaged one a resume passed over), never over a file
  // that is not a checkpoint.
  if (::fsync(f.out.fd()) != 0) throw InputError(write_failure(f.target.string(), "checkpoint, fsync"));
  f.out.commit();
  // The directory entry too, so the rename survives a power loss.
  if (const int dfd = ::open(dir_of(f.log_path).c_str(), O_RDONLY | O_CLOEXEC); dfd >= 0) ::fsync(dfd), ::close(dfd);
  // All but the newest `keep` of this run's checkpoints go; nothing else is touched (a file
  // with a checkpoint's name that is not one of this run's stays). Each is read in pieces for
  // its identity alone.
  int kept = 0;
  const std::uintmax_t bound = 4 * (f.length + 28) + (1u << 20);
  for (const auto& e : list_checkpoints(f.log_path)) {
    try {
      if (checkpoint_run_id(read_checkpoint(e.path, bound, [](const std::string& name) { return name == run_id_record; })) != f.run_id)
        continue;
    } catch (const InputError&) {
      continue;
    }
    if (++kept > keep) ::unlink(e.path.c_str());
  }
}

void write_checkpoint(const std::string& log_path, const std::string& run_id, std::int64_t step, CheckpointRecords records,
                      int keep) {
  CheckpointWriter w(log_path, run_id, step);
  records[run_id_record] = std::vector<char>(run_id.begin(), run_id.end());
  w.take(records); // each record freed once written
  w.commit(keep);
}

std::uintmax_t checkpoint_size_bound(std::size_t beads, std::size_t heat_variants) {
  return (std::uintmax_t{1} << 24) + (std::uintmax_t{16384} + std::uintmax_t{64} * heat_variants) * beads;
}

namespace {
// A checkpoint file read front to back in pieces, every payload byte hashed.
class PieceReader {
public:
  PieceReader(const std::string& path, int fd) : path_(path), fd_(fd) {}
  ~PieceReader() { ::close(fd_); }
  // n bytes into `to` (null: read and dropped); false at the end of the file.
  bool read(char* to, std::size_t n, bool hashed = true) {
    while (n > 0) {
      if (at_ == end_) {
        ssize_t r;
        do r = ::read(fd_, buffer_, sizeof buffer_);
        while (r < 0 && errno == EINTR);
        if (r < 0) throw InputError(path_ + ": cannot read (" + std::strerror(errno) + ")");
        if (r == 0) return false;
        at_ = 0, end_ = static_cast<std::size_t>(r);
      }
      const std::size_t k = std::min(n, end_ - at_);
      if (hashed)
        for (std::size_t i = 0; i < k; ++i) hash = (hash ^ static_cast<unsigned char>(buffer_[at_ + i])) * 1099511628211ull;
      if (to) std::memcpy(to, buffer_ + at_, k), to += k;
      at_ += k, n -= k;
    }
    return true;
  }
  std::uint64_t hash = 1469598103934665603ull;

private:
  std::string path_;
  int fd_;
  char buffer_[1 << 16];
  std::size_t at_ = 0, end_ = 0;
};
} // namespace

CheckpointRecords read_checkpoint(const std::string& path, std::uintmax_t max_bytes,
                                  const std::function<bool(const std::string&)>& keep) {
  // A regular file no larger than a checkpoint of its log can be: a FIFO, a device or a sparse
  // giant with a checkpoint's name is refused before it is read.
  const OpenedInput in = open_regular_file(path, "tumble checkpoint", max_bytes);
  PieceReader file(path, in.fd);
  char head[20];
  if (in.size < 28 || !file.read(head, 20, false) || std::memcmp(head, magic, 8) != 0) throw InputError(path + ": not a tumble checkpoint");
  std::uint32_t fmt;
  std::uint64_t len;
  std::memcpy(&fmt, head + 8, 4);
  std::memcpy(&len, head + 12, 8);
  if (fmt != format) throw InputError(path + ": checkpoint format " + std::to_string(fmt) + " is not one this tumble reads");
  if (len > in.size || in.size != 20 + len + 8) throw InputError(path + ": checkpoint is truncated (torn write)");
  CheckpointRecords out;
  std::uint64_t at = 0;
  auto broken = [&] { return InputError(path + ": checkpoint layout is broken"); };
  auto take = [&](char* to, std::uint64_t n) {
    if (n > len - at || !file.read(to, static_cast<std::size_t>(n))) throw broken();
    at += n;
  };
  while (at < len) {
    std::uint32_t nl;
    std::uint64_t vl;
    take(reinterpret_cast<char*>(&nl), 4);
    if (nl > len - at) throw broken();
    std::string name(nl, '\0');
    take(name.data(), nl);
    take(reinterpret_cast<char*>(&vl), 8);
    if (vl > len - at) throw broken();
    if (!keep || keep(name)) {
      std::vector<char>& v = out[name];
      v.resize(static_cast<std::size_t>(vl));
      take(v.data(), vl);
    } else {
      take(nullptr, vl);
    }
  }
  std::uint64_t sum;
  if (!file.read(reinterpret_cast<char*>(&sum), 8, false)) throw InputError(path + ": checkpoint is truncated (torn write)");
  if (sum != file.hash) throw InputError(path + ": checkpoint checksum does not match (corrupted)");
  return out;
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
