#pragma once
// Every file our programs write goes through these rules (one helper for all three programs):
//   - no output is an input of the same command (the log, the case, a cells file),
//   - an existing file is replaced only with --force, and never a directory,
//   - the folder must exist,
//   - all outputs are checked before any is written,
//   - a whole file is written to a temporary beside its target and renamed over it, and the
//     temporary is removed on every failure path (AtomicOutput); standard output is a stream.
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "common/error.h"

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
  if (fs::exists(p, ec) && !force) throw InputError(option + " " + path + ": exists already (use --force to replace it)");
}

// Why a write failed, in one line: the disk full (said so), or the reason the system gives.
inline std::string write_failure(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  const fs::space_info space = fs::space(dir, ec);
  if (!ec && space.available < (1u << 20)) return path + ": the disk is full (" + what + ")";
  return path + ": cannot write (" + what + ")";
}

// A file written whole: to PATH.tmp beside it, renamed over PATH by commit(); removed otherwise.
class AtomicOutput {
public:
  explicit AtomicOutput(std::string path) : path_(std::move(path)), temp_(path_ + ".tmp") {}
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  ~AtomicOutput() {
    if (!committed_) {
      std::error_code ec;
      std::filesystem::remove(temp_, ec);
    }
  }
  const std::string& temp_path() const { return temp_; }
  const std::string& path() const { return path_; }
  void commit() {
    std::error_code ec;
    std::filesystem::rename(temp_, path_, ec);
    if (ec) throw InputError(path_ + ": cannot be written (" + ec.message() + ")");
    committed_ = true;
  }

private:
  std::string path_, temp_;
  bool committed_ = false;
};

// A working folder, made (empty) now and removed with all it holds when this goes out of scope;
// `failure` starts the error's line when it cannot be made.
class ScratchFolder {
public:
  ScratchFolder(std::filesystem::path path, const std::string& failure) : path_(std::move(path)) {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
    std::filesystem::create_directories(path_, ec);
    if (ec) throw InputError(failure + " (" + ec.message() + ")");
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

// A whole text file written through body(std::ostream&) by AtomicOutput: nothing is left behind
// on any failure, and the error names the disk when it is full. `what` says what the file is.
template <class Body> void write_text_file(const std::string& path, const std::string& what, Body body) {
  AtomicOutput file(path);
  {
    std::ofstream out(file.temp_path());
    if (!out) throw InputError(write_failure(path, "cannot open the " + what));
    body(out);
    out.flush();
    if (!out) throw InputError(write_failure(path, "writing the " + what));
  }
  file.commit();
}

} // namespace tumble
