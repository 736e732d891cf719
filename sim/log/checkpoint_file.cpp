#include "log/checkpoint_file.h"

#include "common/output_path.h"

#include <algorithm>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <fcntl.h>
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

// Writes the file whole and syncs it; on any failure the partial file is removed.
void write_all_and_sync(const std::string& path, const std::string& data) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw InputError(write_failure(path, "checkpoint"));
  auto fail = [&](const char* what) {
    ::close(fd);
    ::unlink(path.c_str());
    throw InputError(write_failure(path, what));
  };
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t w = ::write(fd, data.data() + done, data.size() - done);
    if (w <= 0) fail("checkpoint");
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) fail("checkpoint, fsync");
  if (::close(fd) != 0) {
    ::unlink(path.c_str());
    throw InputError(write_failure(path, "checkpoint, close"));
  }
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

void write_checkpoint(const std::string& log_path, std::int64_t step, const CheckpointRecords& records, int keep) {
  const std::string payload = checkpoint_payload(records);
  std::string file(magic, 8);
  put(file, format);
  put(file, static_cast<std::uint64_t>(payload.size()));
  file += payload;
  put(file, fnv1a(payload.data(), payload.size()));
  char name[32];
  std::snprintf(name, sizeof name, "%012lld", static_cast<long long>(step));
  const fs::path target = dir_of(log_path) / (prefix_of(log_path) + name);
  const std::string tmp = target.string() + ".tmp";
  write_all_and_sync(tmp, file);
  fs::rename(tmp, target);
  // The directory entry too, so the rename survives a power loss.
  if (const int dfd = ::open(dir_of(log_path).c_str(), O_RDONLY); dfd >= 0) ::fsync(dfd), ::close(dfd);
  const auto all = list_checkpoints(log_path);
  for (std::size_t i = static_cast<std::size_t>(keep); i < all.size(); ++i) fs::remove(all[i].path);
}

CheckpointRecords read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open checkpoint");
  std::ostringstream s;
  s << in.rdbuf();
  const std::string data = s.str();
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

std::vector<CheckpointEntry> list_checkpoints(const std::string& log_path) {
  std::vector<CheckpointEntry> out;
  const std::string prefix = prefix_of(log_path);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_of(log_path), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || name.size() != prefix.size() + 12) continue;
    const std::string digits = name.substr(prefix.size());
    if (!std::all_of(digits.begin(), digits.end(), ::isdigit)) continue;
    CheckpointEntry c{e.path().string(), std::stoll(digits), true, ""};
    try {
      read_checkpoint(c.path);
    } catch (const InputError& err) {
      c.valid = false;
      c.problem = err.what();
    }
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.step > b.step; });
  return out;
}

void remove_checkpoints(const std::string& log_path) {
  for (const auto& c : list_checkpoints(log_path)) fs::remove(c.path);
}

std::string record_string(const CheckpointRecords& r, const std::string& name, const std::string& path) {
  const auto v = record_as<char>(r, name, path);
  return std::string(v.begin(), v.end());
}

} // namespace tumble
