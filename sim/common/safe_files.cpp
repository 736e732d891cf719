// The file system primitives of common/safe_files.h.
#include "common/safe_files.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <mutex>
#include <vector>
#include <cstring>
#include <fcntl.h>
#include <random>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/error.h"

namespace tumble {
namespace fs = std::filesystem;
namespace {

std::string random_letters(std::size_t count) {
  static const char alphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  unsigned char bytes[32];
  if (count > sizeof bytes) count = sizeof bytes;
  if (::getrandom(bytes, count, 0) != static_cast<ssize_t>(count)) {
    std::random_device rd;
    for (std::size_t i = 0; i < count; ++i) bytes[i] = static_cast<unsigned char>(rd());
  }
  std::string s;
  for (std::size_t i = 0; i < count; ++i) s += alphabet[bytes[i] % 36];
  return s;
}

// The one line for a log another process holds the lock of.
InputError being_written(const std::string& what) {
  return InputError(what + ": is being written by another tumble-sim now (it holds the log's lock); let it end, or stop it, first");
}

// The locks this process holds (their descriptors): a file under one of them is ours to replace
// (a run publishing its own log or checkpoints), a file under another process's lock is not.
std::mutex& held_locks_mutex() {
  static std::mutex m;
  return m;
}
std::vector<int>& held_locks() {
  static std::vector<int> fds;
  return fds;
}
void note_held(int fd) {
  const std::lock_guard<std::mutex> guard(held_locks_mutex());
  held_locks().push_back(fd);
}
void forget_held(int fd) {
  const std::lock_guard<std::mutex> guard(held_locks_mutex());
  auto& fds = held_locks();
  fds.erase(std::remove(fds.begin(), fds.end(), fd), fds.end());
}
bool held_by_this_process(const struct stat& file) {
  const std::lock_guard<std::mutex> guard(held_locks_mutex());
  for (int fd : held_locks()) {
    struct stat st {};
    if (::fstat(fd, &st) == 0 && st.st_dev == file.st_dev && st.st_ino == file.st_ino) return true;
  }
  return false;
}

// Whether another process holds a writer's lock on the file `path` names now (not following a
// link: a link is replaced, never written through).
bool locked_by_another(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  struct flock l {};
  l.l_type = F_RDLCK; // conflicts with any writer's lock
  l.l_whence = SEEK_SET;
  bool held = ::fcntl(fd, F_OFD_GETLK, &l) == 0 && l.l_type != F_UNLCK;
  if (held) {
    struct stat st {};
    if (::fstat(fd, &st) == 0 && held_by_this_process(st)) held = false;
  }
  ::close(fd);
  return held;
}

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "is a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device";
  return "is not a regular file";
}

} // namespace

std::string unique_name_beside(const std::string& target, const std::string& suffix) {
  const fs::path p(target);
  // A hidden name of at most 255 bytes: the target's name cut to fit, a random part, the suffix.
  std::string base = p.filename().string();
  if (base.size() > 180) base.resize(180);
  const std::string name = "." + base + "." + random_letters(12) + suffix;
  return (p.parent_path() / name).string();
}

ExclusiveFile create_exclusive_beside(const std::string& target, const std::string& suffix) {
  ExclusiveFile f;
  f.path = create_unique_beside(target, suffix, [&](const std::string& name) {
    f.fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (f.fd >= 0) return true;
    if (errno == EEXIST) return false;
    throw InputError(target + ": cannot write (" + std::strerror(errno) + ")");
  });
  if (f.path.empty()) throw InputError(target + ": cannot make a temporary file beside it");
  return f;
}

void publish_file(const std::string& temp, const std::string& target, bool replace, const std::string& option) {
  const std::string who = option.empty() ? target : option + " " + target;
  if (replace) {
    try {
      refuse_running_log_file(target, who); // checked again at the moment of replacing
    } catch (...) {
      ::unlink(temp.c_str());
      throw;
    }
    if (::rename(temp.c_str(), target.c_str()) != 0) {
      const int e = errno;
      ::unlink(temp.c_str());
      throw InputError(who + ": cannot be written (" + std::strerror(e) + ")");
    }
    return;
  }
  if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) == 0) return;
  int e = errno;
  if (e == EINVAL || e == ENOSYS) { // a file system without RENAME_NOREPLACE: link() never replaces
    if (::link(temp.c_str(), target.c_str()) == 0) {
      ::unlink(temp.c_str());
      return;
    }
    e = errno;
  }
  ::unlink(temp.c_str());
  if (e == EEXIST) throw InputError(who + ": exists already (use --force to replace it)");
  throw InputError(who + ": cannot be written (" + std::strerror(e) + ")");
}

std::string create_private_folder(const fs::path& parent, const std::string& stem) {
  std::string pattern = (parent / (stem + ".XXXXXX")).string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw InputError(parent.string() + ": cannot make a temporary folder (" + std::strerror(errno) + ")");
  return pattern;
}

WriterLock& WriterLock::operator=(WriterLock&& o) noexcept {
  if (this != &o) {
    release();
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

void WriterLock::release() {
  if (fd_ >= 0) forget_held(fd_), ::close(fd_); // closing the open file description drops its lock
  fd_ = -1;
}

WriterLock WriterLock::lock(const std::string& path, const std::string& what) {
  for (int attempt = 0; attempt < 16; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
      // No file, a link (it is replaced, never written through) or none of ours to write: no lock.
      if (errno == ENOENT || errno == ELOOP || errno == EACCES || errno == EROFS || errno == EISDIR) return {};
      throw InputError(what + ": cannot open (" + std::strerror(errno) + ")");
    }
    struct flock l {};
    l.l_type = F_WRLCK;
    l.l_whence = SEEK_SET;
    if (::fcntl(fd, F_OFD_SETLK, &l) != 0) {
      const int e = errno;
      ::close(fd);
      if (e == EAGAIN || e == EACCES) throw being_written(what);
      throw InputError(what + ": cannot lock (" + std::strerror(e) + ")");
    }
    // The name may have moved to another file between open and lock: lock what it names now.
    struct stat held {}, named {};
    if (::fstat(fd, &held) == 0 && ::lstat(path.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino) {
      WriterLock w;
      w.fd_ = fd;
      note_held(fd);
      return w;
    }
    ::close(fd);
  }
  throw InputError(what + ": the file keeps changing under us; is another program replacing it?");
}

// The files of a log (LOG): LOG itself, its sidecar (LOG with .xmf for its extension), its
// checkpoints (LOG.ckpt.<step>). `path` is one of a running log's when another process holds
// the lock of the log it belongs to.
void refuse_running_log_file(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  if (locked_by_another(path)) throw being_written(what);
  const fs::path p(path);
  const std::string name = p.filename().string();
  const fs::path dir = p.parent_path();
  auto log_of = [&](const std::string& log_name) { return (dir / log_name).string(); };
  // A checkpoint: LOG.ckpt.<digits> (and its temporaries, which start with '.').
  if (const auto at = name.rfind(".ckpt."); at != std::string::npos && at > 0 &&
      name.find_first_not_of("0123456789", at + 6) == std::string::npos && name.size() > at + 6) {
    const std::string log = log_of(name.substr(0, at));
    if (locked_by_another(log))
      throw InputError(what + ": is a checkpoint of " + log + ", which another tumble-sim is writing now (it holds the log's lock)");
  }
  // A sidecar: STEM.xmf, of the log STEM or STEM.EXT beside it.
  if (name.size() > 4 && name.compare(name.size() - 4, 4, ".xmf") == 0) {
    const std::string stem = name.substr(0, name.size() - 4);
    std::error_code ec;
    std::vector<std::string> candidates{stem};
    for (fs::directory_iterator it(dir.empty() ? fs::path(".") : dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string other = it->path().filename().string();
      if (other.size() > stem.size() + 1 && other.compare(0, stem.size() + 1, stem + ".") == 0 &&
          other.find('.', stem.size() + 1) == std::string::npos && other != name)
        candidates.push_back(other);
    }
    for (const auto& c : candidates)
      if (locked_by_another(log_of(c)))
        throw InputError(what + ": is the XDMF sidecar of " + log_of(c) + ", which another tumble-sim is writing now (it holds the log's lock)");
  }
}

std::uintmax_t require_regular_file(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) throw InputError(path + ": no such file");
    throw InputError(path + ": cannot read (" + std::strerror(errno) + ")");
  }
  if (!S_ISREG(st.st_mode)) throw InputError(path + ": " + kind_of(st.st_mode) + ", not a " + what);
  return static_cast<std::uintmax_t>(st.st_size);
}

OpenedInput open_regular_file(const std::string& path, const std::string& what, std::uintmax_t max_bytes) {
  require_regular_file(path, what);
  // O_NONBLOCK: were the name swapped for a FIFO since, opening it does not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot read (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path + ": " + kind_of(st.st_mode) + ", not a " + what);
  }
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    ::close(fd);
    char limit[32];
    if (max_bytes >= (1u << 20)) std::snprintf(limit, sizeof limit, "%g MiB", static_cast<double>(max_bytes) / (1 << 20));
    else std::snprintf(limit, sizeof limit, "%g kB", static_cast<double>(max_bytes) / 1000);
    throw InputError(path + ": larger than " + std::string(limit) + ": not a " + what);
  }
  return {fd, static_cast<std::uintmax_t>(st.st_size)};
}

std::string read_regular_file(const std::string& path, const std::string& what, std::uintmax_t max_bytes) {
  const OpenedInput in = open_regular_file(path, what, max_bytes);
  const int fd = in.fd;
  std::string data(static_cast<std::size_t>(in.size), '\0');
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t r = ::read(fd, data.data() + done, data.size() - done);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      const int e = errno;
      ::close(fd);
      throw InputError(path + ": cannot read (" + std::strerror(e) + ")");
    }
    if (r == 0) break; // shrank while read: take what is there
    done += static_cast<std::size_t>(r);
  }
  ::close(fd);
  data.resize(done);
  return data;
}

bool write_all(int fd, const char* data, std::size_t size) {
  std::size_t done = 0;
  while (done < size) {
    const ssize_t w = ::write(fd, data + done, size - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = ENOSPC;
      return false;
    }
    done += static_cast<std::size_t>(w);
  }
  return true;
}

} // namespace tumble
