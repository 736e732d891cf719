#pragma once
// Every file our programs write goes through these rules (one helper for all three programs):
//   - no output is an input of the same command (the log, the case, a cells file),
//   - an existing file is replaced only with --force, and never a directory, nor a file of a log
//     another process is writing (the log, its sidecar, its checkpoints), --force or not,
//   - the folder must exist,
//   - all outputs are checked before any is written,
//   - a whole file is written to a temporary of its own beside its target (common/safe_files.h:
//     created exclusively, a random name) and renamed over it, replacing nothing without --force;
//     the temporary is removed on every failure path (AtomicOutput); standard output is a stream;
//   - all outputs of a command are one set (OutputSet): no two may be the same file.
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <unistd.h>
#include <system_error>
#include <vector>

#include "common/error.h"
#include "common/safe_files.h"

namespace tumble {

// Two names for one file (a link, "./x" and "x", …), or for one file to be.
inline bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool same = fs::equivalent(a, b, ec);
    if (!ec) return same;
  }
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  if (!ea && !eb) return ca == cb;
  // A name the system cannot resolve (too long, say): compare the names themselves.
  return fs::absolute(a, ea).lexically_normal() == fs::absolute(b, eb).lexically_normal();
}

// Refuses what the rules above refuse, as one line naming the option and the file.
inline void check_output_path(const std::string& option, const std::string& path, const std::vector<std::string>& inputs,
                              bool force) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError(option + ": an empty file name");
  for (const auto& in : inputs)
    if (!in.empty() && same_file(path, in))
      throw InputError(option + " " + path + ": is an input of this command (" + in + "); refusing to overwrite it");
  std::error_code ec;
  const fs::path p(path);
  if (p.filename().string().size() > 255) throw InputError(option + " " + path + ": the file name is longer than 255 characters");
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  if (!fs::is_directory(dir, ec)) throw InputError(option + " " + path + ": the folder " + dir.string() + " does not exist");
  if (fs::is_directory(p, ec)) throw InputError(option + " " + path + ": is a directory");
  // A running log's files are no one else's output, --force or not (the lock binds every writer).
  refuse_running_log_file(path, option + " " + path);
  // Anything at the name counts, a link to nowhere too (it would be written through).
  const fs::file_status link = fs::symlink_status(p, ec);
  if (fs::exists(link) && !force) throw InputError(option + " " + path + ": exists already (use --force to replace it)");
  // --force replaces files: never a device, a FIFO or a socket (/dev/null as root), nor a link to one.
  const fs::file_status named = fs::status(p, ec);
  auto special = [](const fs::file_status& st) {
    return st.type() == fs::file_type::character || st.type() == fs::file_type::block || st.type() == fs::file_type::fifo ||
           st.type() == fs::file_type::socket;
  };
  if (fs::exists(link) && (special(link) || (fs::is_symlink(link) && special(named))))
    throw InputError(option + " " + path + ": is a device, FIFO or socket, not a file; refusing to replace it, --force or not");
}

// Why a write failed, in one line: the disk full (said so), or the reason the system gives.
inline std::string write_failure(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  const fs::space_info space = fs::space(dir, ec);
  // (A file system with no capacity, /proc or /sys, is not a full disk.)
  if (!ec && space.capacity > 0 && space.available < (1u << 20)) return path + ": the disk is full (" + what + ")";
  return path + ": cannot write (" + what + ")";
}

// A file written whole: to a temporary of its own beside PATH (created exclusively, a random
// name), published over PATH by commit() (replacing an existing file only when `replace`, the
// --force of the command); the temporary is removed on every other path.
class AtomicOutput {
public:
  explicit AtomicOutput(std::string path, bool replace, std::string option = "", const std::string& suffix = ".tmp")
      : path_(std::move(path)), option_(std::move(option)), replace_(replace) {
    ExclusiveFile f = create_exclusive_beside(path_, suffix);
    temp_ = f.path, fd_ = f.fd;
  }
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput() {
    close_fd();
    if (!committed_) ::unlink(temp_.c_str());
  }
  const std::string& temp_path() const { return temp_; }
  const std::string& path() const { return path_; }
  // The temporary's descriptor, open for writing until commit().
  int fd() const { return fd_; }
  // Writes bytes to the temporary; a failed write (a full disk) is one line naming PATH.
  void write(const char* data, std::size_t size, const std::string& what) {
    if (!write_all(fd_, data, size)) throw InputError(write_failure(path_, "writing the " + what + ": " + std::strerror(errno)));
  }
  // Done writing: the descriptor closed (a file kept for a later commit holds none).
  void close_file() {
    if (fd_ >= 0 && ::close(fd_) != 0) {
      fd_ = -1;
      throw InputError(write_failure(path_, std::string("closing: ") + std::strerror(errno)));
    }
    fd_ = -1;
  }
  void commit() {
    close_file();
    publish_file(temp_, path_, replace_, option_);
    committed_ = true;
  }

private:
  void close_fd() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  std::string path_, option_, temp_;
  bool replace_ = false;
  int fd_ = -1;
  bool committed_ = false;
};

// A working folder of our own (mkdtemp: a fresh name, mode 0700) under `parent`, removed with all
// it holds when this goes out of scope; `failure` starts the error's line when it cannot be made.
class ScratchFolder {
public:
  ScratchFolder(const std::filesystem::path& parent, const std::string& stem, const std::string& failure) {
    try {
      path_ = create_private_folder(parent, stem);
    } catch (const InputError& e) {
      throw InputError(failure + " (" + e.what() + ")");
    }
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  ~ScratchFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

// Whether the command's outputs may replace existing files: its --force, said once in main()
// (tumble-analyze and tumble-render; the simulator passes its own rule to each output).
inline bool& replace_existing_outputs() {
  static bool replace = false;
  return replace;
}

// A whole text file written through body(std::ostream&) by AtomicOutput: nothing is left behind
// on any failure, and the error names the disk when it is full. `what` says what the file is;
// an existing PATH is replaced only when `replace`.
template <class Body> void write_text_file(const std::string& path, bool replace, const std::string& what, Body body) {
  std::ostringstream text;
  body(static_cast<std::ostream&>(text));
  if (!text) throw InputError(path + ": cannot compose the " + what);
  AtomicOutput file(path, replace);
  const std::string s = text.str();
  file.write(s.data(), s.size(), what);
  file.commit();
}
// The same under the command's --force (replace_existing_outputs()).
template <class Body> void write_text_file(const std::string& path, const std::string& what, Body body) {
  write_text_file(path, replace_existing_outputs(), what, body);
}

// Every output of one command, derived names included, checked before anything is written: each
// by the rules above (check_output_path), and no two the same file however they are spelt
// ("./f.csv" and "f.csv", a folder's link, a movie named like one of the frames).
class OutputSet {
public:
  OutputSet(std::vector<std::string> inputs, bool force) : inputs_(std::move(inputs)), force_(force) {}
  // `folder_made_later`: the folder is made by the command itself (a new report folder), so the
  // file rules do not apply yet; the name still may not collide with another output.
  void add(const std::string& option, const std::string& path, bool folder_made_later = false) {
    if (folder_made_later) {
      if (path.empty()) throw InputError(option + ": an empty file name");
    } else {
      check_output_path(option, path, inputs_, force_);
    }
    const std::string key = normalised(path);
    for (const auto& [o, p, k] : outputs_)
      if (k == key) throw InputError(option + ": " + path + " is also written by " + o + (p == path ? "" : " (as " + p + ")"));
    outputs_.push_back({option, path, key});
  }
  // One spelling for each directory entry: the folder resolved, the name as given.
  static std::string normalised(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path p(path);
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    fs::path real = fs::canonical(dir, ec);
    if (ec) real = fs::absolute(dir, ec).lexically_normal();
    return (real / p.filename()).string();
  }

private:
  struct Entry {
    std::string option, path, key;
  };
  std::vector<std::string> inputs_;
  bool force_;
  std::vector<Entry> outputs_;
};

} // namespace tumble
