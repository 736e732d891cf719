#pragma once
// Bad input, table-driven: each row a command line, the exit code, and a substring of the one
// line the program must print; after every row no entry in the working folder has changed,
// appeared or gone (links and FIFOs included, regular files by their bytes).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "support/run_command.h"
#include "support/temp_dir.h"

namespace tumble::test {

// Every entry under the folder (not following links): its kind, size, modification time and,
// for regular files up to 4 MiB, its bytes; a link, where it points.
inline std::map<std::string, std::string> snapshot(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    struct stat st {};
    const std::string p = e.path().string();
    if (::lstat(p.c_str(), &st) != 0) continue;
    std::ostringstream s;
    s << st.st_mode << " " << st.st_size << " " << st.st_mtim.tv_sec << "." << st.st_mtim.tv_nsec;
    if (S_ISLNK(st.st_mode)) s << " -> " << std::filesystem::read_symlink(e.path()).string();
    if (S_ISREG(st.st_mode) && st.st_size <= (4 << 20)) {
      std::ifstream in(p, std::ios::binary);
      s << " " << std::string(std::istreambuf_iterator<char>(in), {});
    }
    out[p] = s.str();
  }
  return out;
}

struct Row {
  std::string command;
  int status;
  std::string expected; // a substring of the one line on stderr
};

inline void check_rows(const TempDir& dir, const std::vector<Row>& rows) {
  for (const auto& row : rows) {
    const auto before = snapshot(dir.path());
    const auto r = run_command("cd " + dir.path().string() + " && " + row.command);
    INFO(row.command << "\n  -> status " << r.status << ": " << r.err);
    CHECK(r.status == row.status);
    CHECK(line_count(r.err) == 1);
    CHECK(r.err.find(row.expected) != std::string::npos);
    CHECK(snapshot(dir.path()) == before);
  }
}

} // namespace tumble::test
