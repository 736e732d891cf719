#pragma once
// The file system primitives every output and input of the three programs goes through, so that
// no program loses or overwrites a file it did not create (issue: "no file is ever lost or
// overwritten unasked"):
//   - a temporary is created exclusively (O_CREAT | O_EXCL | O_NOFOLLOW, a random name beside its
//     target, as mkstemp does), never a fixed name that an input or a planted link could have;
//   - a finished file is published by rename: without --force it may not replace anything
//     (renameat2's RENAME_NOREPLACE, or link() where the file system lacks it), and a symbolic link
//     at the target is replaced, never written through;
//   - a log being written holds a lock (an open-file-description lock, which HDF5's own flock
//     calls do not touch), so a second writer is refused, and every writer of every program
//     refuses to replace it, its sidecar or its checkpoints (refuse_running_log_file);
//   - an input is opened only when it is a regular file, with its size bounded, and without
//     blocking on a FIFO.
#include <cstdint>
#include <filesystem>
#include <string>

namespace tumble {

// A file name beside `target` that no one has: created (empty, mode 0666 less the umask) and
// returned with its descriptor open. `suffix` ends the name (ffmpeg picks its format by it).
// Throws InputError (naming `target`) when none can be made.
struct ExclusiveFile {
  std::string path;
  int fd = -1;
};
ExclusiveFile create_exclusive_beside(const std::string& target, const std::string& suffix = ".tmp");

// A random name beside `target` for a file that `create(path)` makes exclusively: it returns false
// when the name was taken (another is tried), true when made; it throws for any other failure.
template <class Create> std::string create_unique_beside(const std::string& target, const std::string& suffix, Create create);
std::string unique_name_beside(const std::string& target, const std::string& suffix);

// Renames `temp` to `target`. Without `replace`, an existing target (a file, a link, anything)
// is left alone and InputError says it exists; with it, the name is replaced (a link itself, not
// what it points to). `option` starts the error line.
void publish_file(const std::string& temp, const std::string& target, bool replace, const std::string& option);

// A folder of our own (mkdtemp) under `parent`; its name starts with `stem`.
std::string create_private_folder(const std::filesystem::path& parent, const std::string& stem);

// An exclusive lock on a log while it is written. lock() takes it on the file at `path` now
// (refusing, in one line, while another process holds it); the lock lasts until release() or
// destruction. A name that is no file yet needs no lock.
class WriterLock {
public:
  WriterLock() = default;
  WriterLock(WriterLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  WriterLock& operator=(WriterLock&& o) noexcept;
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;
  ~WriterLock() { release(); }
  // Locks the file `path` names (following no link); `what` starts the error line.
  static WriterLock lock(const std::string& path, const std::string& what);
  void release();
  bool held() const { return fd_ >= 0; }

private:
  int fd_ = -1;
};

// Refuses (one line starting with `what`) to replace a file of a log another process is writing
// now: the log itself (it holds the writer's lock), its XDMF sidecar or one of its checkpoints.
// The invariant: no program replaces, --force or not, a running log's own files. A lock this
// process holds itself does not count (a run replaces its own files).
void refuse_running_log_file(const std::string& path, const std::string& what);

// An input file opened for reading: a regular file (as read_regular_file checks it) of at most
// `max_bytes`; its descriptor (the caller closes it) and size.
struct OpenedInput {
  int fd = -1;
  std::uintmax_t size = 0;
};
OpenedInput open_regular_file(const std::string& path, const std::string& what, std::uintmax_t max_bytes);

// An input file read whole: a regular file (a FIFO, device or folder is refused without opening
// it for reading), at most `max_bytes`. `what` names the file in the error ("PATH: what: ...").
std::string read_regular_file(const std::string& path, const std::string& what, std::uintmax_t max_bytes);
// Refuses (one line) a path that is not a regular file; returns its size.
std::uintmax_t require_regular_file(const std::string& path, const std::string& what);

// Writes all of `data` to `fd`; false with errno set on failure.
bool write_all(int fd, const char* data, std::size_t size);

template <class Create> std::string create_unique_beside(const std::string& target, const std::string& suffix, Create create) {
  for (int attempt = 0; attempt < 64; ++attempt) {
    std::string name = unique_name_beside(target, suffix);
    if (create(name)) return name;
  }
  return {};
}

} // namespace tumble
