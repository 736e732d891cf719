// No file is ever lost or overwritten unasked, no input takes the machine down, no NaN passes
// silently: the hostile classes of the issue of that name, each as table rows (exit code, one
// line, nothing in the folder changed) or, where the program must succeed without harm, as a
// run followed by the check that nothing it did not create was touched. CI runs as root, so the
// planted links below point where a root process could write anything.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include <hdf5.h>

#include "common/machine.h"
#include "log/checkpoint_file.h"
#include "log/log_reader.h"
#include "support/bad_input_rows.h"
#include "support/paths.h"
#include "support/run_command.h"
#include "support/synthetic_log.h"

using namespace tumble;
using namespace tumble::test;
namespace fs = std::filesystem;

namespace {
const std::string sim = bin_path("tumble-sim");
const std::string analyze = "env -u DISPLAY " + bin_path("tumble-analyze");
const std::string render = "env -u DISPLAY " + bin_path("tumble-render");
const std::string demo = source_path("cases/demo.toml");
const std::string quick = " --quiet --duration 0.1 --set checkpoint.interval_s=0.1 ";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void write_file(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A synthetic log whose frame values `mutate` changes (k: the frame), and whose header `edit` changes.
template <class Mutate, class Edit>
void write_mutated_log(const std::string& path, std::size_t n, std::size_t frames, Mutate mutate, Edit edit) {
  LogHeader h = synthetic_header(n);
  edit(h);
  LogWriter w = LogWriter::create(path, h, true);
  for (std::size_t k = 0; k < frames; ++k) {
    OwnedFrame f = synthetic_frame(n, k);
    mutate(f, k);
    f.bind();
    w.append(LogGroup::run, f.view);
  }
  w.close(true, false); // no sidecar: writing it reads the log back, and some of these are refused
}
void no_header_edit(LogHeader&) {}

// No hidden temporary of ours (".NAME.xxxxxxxxxxxx.tmp" and the like) is left in the folder.
void check_no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    INFO(name);
    CHECK_FALSE((name.size() > 1 && name[0] == '.' && name.find(".tmp") != std::string::npos));
    CHECK(name.find(".tmp") == std::string::npos);
  }
}
} // namespace

TEST_CASE("class 1: temporaries have names of their own: inputs named like them are never touched", "[e2e][bad-input][files]") {
  TempDir dir;
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 60, 3);
  // The log itself named like the CSV's temporary once was.
  fs::copy_file(log, dir.file("x.csv.tmp"));
  const std::string log_bytes = slurp(dir.file("x.csv.tmp"));
  auto r = run_command("cd " + dir.path().string() + " && " + analyze + " x.csv.tmp --min-beads 2 --quiet --csv x.csv");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(slurp(dir.file("x.csv.tmp")) == log_bytes);
  CHECK(slurp(dir.file("x.csv")).rfind("# tumble-analyze", 0) == 0);
  // A case file named like the sidecar's temporary once was.
  fs::copy_file(demo, dir.file("run.xmf.tmp"));
  const std::string case_bytes = slurp(dir.file("run.xmf.tmp"));
  r = run_command("cd " + dir.path().string() + " && " + sim + " run.xmf.tmp --out run.h5" + quick);
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(slurp(dir.file("run.xmf.tmp")) == case_bytes);
  CHECK(fs::exists(dir.file("run.xmf")));
  // An image's and a resume's old temporary names.
  write_file(dir.file("i.png.tmp.png"), "mine");
  write_file(dir.file("run.h5.resume.tmp"), "mine too");
  r = run_command("cd " + dir.path().string() + " && " + render + " s.h5 --quiet --out i.png");
  CHECK(r.status == 0);
  r = run_command("cd " + dir.path().string() + " && " + sim + " --resume run.h5 --duration 0.2 --quiet");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(slurp(dir.file("i.png.tmp.png")) == "mine");
  CHECK(slurp(dir.file("run.h5.resume.tmp")) == "mine too");
  CHECK(LogReader(dir.file("run.h5")).frame_count() == 3);
}

TEST_CASE("class 1: a planted link never redirects a write, as root too", "[e2e][bad-input][files]") {
  if (::geteuid() != 0) WARN("not root: the links below are tested, but a non-root write through them would fail anyway");
  TempDir dir;
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 60, 3);
  fs::create_directory(dir.file("victims"));
  const std::string victim = dir.file("victims/precious"), absent = dir.file("victims/absent");
  write_file(victim, "precious data");
  // Links at every temporary name the programs ever used, and at the outputs themselves.
  for (const char* name : {"out.csv.tmp", "p-indices.png.tmp.png", "img.png.tmp.png", "run.xmf.tmp", "run.h5.resume.tmp",
                           "run.h5.ckpt.000000000000.tmp", "bs.csv.tmp"})
    fs::create_symlink(victim, dir.file(name));
  fs::create_symlink(absent, dir.file("dangling.csv"));
  const std::string in = "cd " + dir.path().string() + " && ";
  CHECK(run_command(in + analyze + " s.h5 --min-beads 2 --quiet --csv out.csv --plot p --bead-stats bs").status == 0);
  CHECK(run_command(in + render + " s.h5 --quiet --out img.png").status == 0);
  auto r = run_command(in + sim + " " + demo + " --out run.h5" + quick);
  INFO(r.err);
  CHECK(r.status == 0);
  r = run_command(in + sim + " --resume run.h5 --duration 0.2 --quiet");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(slurp(victim) == "precious data");
  // A link at an output's own name: refused without --force (a link to nowhere too), replaced
  // (the link itself, not what it names) with it.
  check_rows(dir, {{analyze + " s.h5 --min-beads 2 --quiet --csv dangling.csv", 1, "--csv dangling.csv: exists already"}});
  CHECK(run_command(in + analyze + " s.h5 --min-beads 2 --quiet --csv dangling.csv --force").status == 0);
  CHECK_FALSE(fs::exists(absent));
  CHECK_FALSE(fs::is_symlink(dir.file("dangling.csv")));
  fs::create_symlink(victim, dir.file("linked.h5"));
  r = run_command(in + sim + " " + demo + " --out linked.h5 --force" + quick);
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(slurp(victim) == "precious data");
  CHECK_FALSE(fs::is_symlink(dir.file("linked.h5")));
  CHECK(LogReader(dir.file("linked.h5")).frame_count() == 2);
}

TEST_CASE("class 1: files with a checkpoint's name are never overwritten or deleted unasked", "[e2e][bad-input][files]") {
  TempDir dir;
  const std::string in = "cd " + dir.path().string() + " && ";
  REQUIRE(run_command(in + sim + " " + demo + " --out old.h5" + quick).status == 0);
  fs::remove(dir.file("old.h5"));
  fs::remove(dir.file("old.xmf"));
  write_file(dir.file("mine.h5.ckpt.000000000000"), "[case]\nname = \"a case of mine\"\n");
  fs::copy_file(demo, dir.file("run.h5.ckpt.000000000000"));
  check_rows(dir, {
      // The checkpoints of an earlier run go only with --force.
      {sim + " " + demo + " --out old.h5" + quick, 1, "(a checkpoint of an earlier run) lies beside it; use --force"},
      // A file with a checkpoint's name that is not one: never, --force or not.
      {sim + " " + demo + " --out mine.h5 --force" + quick, 1, "has a checkpoint's name but is not a tumble checkpoint"},
      // The case itself named like one of the log's checkpoints.
      {sim + " run.h5.ckpt.000000000000 --out run.h5 --force" + quick, 1, "has the name of one of its checkpoints"},
  });
  // With --force the earlier run's checkpoints are replaced by the new run's.
  const auto r = run_command(in + sim + " " + demo + " --out old.h5 --force" + quick);
  INFO(r.err);
  CHECK(r.status == 0);
  const auto kept = list_checkpoints(dir.file("old.h5"));
  CHECK(kept.size() == 2);
  CHECK(slurp(dir.file("mine.h5.ckpt.000000000000")) == "[case]\nname = \"a case of mine\"\n");
}

TEST_CASE("class 2: outputs that would land on one file are refused before anything is written", "[e2e][bad-input][files]") {
  TempDir dir;
  write_synthetic_log(dir.file("s.h5"), 60, 3);
  const std::string a = analyze + " s.h5 --quiet --min-beads 2 ";
  ::mkfifo(dir.file("pipe.csv").c_str(), 0644);
  fs::create_symlink("/dev/null", dir.file("null.png"));
  check_rows(dir, {
      // --force replaces files, never a device (as root, /dev/null itself), a FIFO, or a link to one.
      {a + "--csv /dev/null --force", 1, "--csv /dev/null: is a device, FIFO or socket, not a file; refusing to replace it"},
      {a + "--csv pipe.csv --force", 1, "--csv pipe.csv: is a device, FIFO or socket"},
      {render + " s.h5 --quiet --out null.png --force", 1, "--out null.png: is a device, FIFO or socket"},
      {sim + " " + demo + " --out /dev/null --force --quiet --duration 0.01", 1, "--out /dev/null: is a device, FIFO or socket"},
      {a + "--csv p-indices.png --plot p", 1, "--plot: p-indices.png is also written by --csv"},
      {a + "--csv ./f.csv --field-map f", 1, "--field-map: f.csv is also written by --csv (as ./f.csv)"},
      {a + "--report . --csv indices.csv", 1, "--report: ./indices.csv is also written by --csv (as indices.csv)"},
      {a + "--bead-stats x --radial-profile x-last", 1, "--radial-profile: x-last.png is also written by --bead-stats"},
      {render + " s.h5 --quiet --frame 0:1 --out 'f%d.gif' --movie f1.gif", 1, "--movie: f1.gif is also written by --out"},
      {render + " s.h5 --quiet --frame 0:1 --out 'g%d.png' --movie ./g0.png", 1, "--movie ./g0.png: the file must end in .mp4 or .gif"},
  });
}

TEST_CASE("class 3: a log being written is locked: a second writer or a resume is refused, the log survives",
          "[e2e][bad-input][files]") {
  TempDir dir;
  const std::string log = dir.file("run.h5");
  const pid_t first = fork();
  if (first == 0) {
    if (!freopen("/dev/null", "w", stderr)) _exit(126);
    execl(sim.c_str(), sim.c_str(), demo.c_str(), "--out", log.c_str(), "--duration", "30", "--quiet", "--set",
          "checkpoint.interval_s=0.1", static_cast<char*>(nullptr));
    _exit(127);
  }
  REQUIRE(first > 0);
  for (int i = 0; i < 60000 && list_checkpoints(log).size() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  REQUIRE(list_checkpoints(log).size() >= 2);
  // The lock binds every writer (issue 45): no program replaces the running log, its sidecar or
  // a checkpoint of it, --force or not.
  const std::string other = dir.file("other.h5");
  write_synthetic_log(other, 60, 3);
  const std::string checkpoint = list_checkpoints(log).front().path, sidecar = dir.file("run.xmf");
  const std::string a = analyze + " " + other + " --quiet --min-beads 2 --force ", rd = render + " " + other + " --quiet --force ";
  // (The folder changes under the running writer: each refusal is checked by its line alone.)
  for (const auto& [command, expected] : std::vector<std::pair<std::string, std::string>>{
           {sim + " " + demo + " --out " + log + " --force --quiet --duration 0.1", "is being written by another tumble-sim now"},
           {sim + " --resume " + log + " --quiet", "run.h5: is being written by another tumble-sim now"},
           {a + "--csv " + log, "--csv " + log + ": is being written by another tumble-sim now"},
           {a + "--csv " + checkpoint, "is a checkpoint of " + log + ", which another tumble-sim is writing now"},
           {a + "--csv " + sidecar, "is the XDMF sidecar of " + log + ", which another tumble-sim is writing now"},
           {rd + "--frame 0 --out " + sidecar, "is the XDMF sidecar of " + log},
           {rd + "--frame 0 --out " + log, "--out " + log + ": is being written by another tumble-sim now"},
           {rd + "--frame 0 --out " + checkpoint, "is a checkpoint of " + log}}) {

    const auto r = run_command(command);
    INFO(command << " -> " << r.status << ": " << r.err);
    CHECK(r.status == 1);
    CHECK(line_count(r.err) == 1);
    CHECK(r.err.find(expected) != std::string::npos);
  }
  ::kill(first, SIGINT);
  int status = 0;
  ::waitpid(first, &status, 0);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const auto r = run_command(sim + " --resume " + log + " --duration 0.6 --quiet");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(LogReader(log).frame_count() == 7);
}

TEST_CASE("class 4: case files that took the parser down are refused before it runs", "[e2e][bad-input][fuzz-corpus]") {
  TempDir dir;
  std::string deep_header = "[a";
  for (int i = 0; i < 50000; ++i) deep_header += ".a";
  write_file(dir.file("segments.toml"), deep_header + "]\nx = 1\n");
  write_file(dir.file("nested.toml"), "x = " + std::string(200, '[') + std::string(200, ']') + "\n");
  std::string inline_tables = "x = ";
  for (int i = 0; i < 100; ++i) inline_tables += "{a = ";
  write_file(dir.file("inline.toml"), inline_tables + "1" + std::string(100, '}') + "\n");
  write_file(dir.file("long-key.toml"), std::string(5000, 'k') + " = 1\n");
  write_file(dir.file("dotted.toml"), "a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q.r.s.t.u.v.w.x.y.z.aa.bb.cc.dd.ee.ff.gg = 1\n");
  std::string text = slurp(demo);
  write_file(dir.file("nul-name.toml"), text.replace(text.find("name = \"CA-3\""), 13, "name = \"CA-\\u0000x\""));
  text = slurp(demo);
  write_file(dir.file("newline-name.toml"), text.replace(text.find("name = \"CA-3\""), 13, "name = \"CA\\n\\u001b[31m\""));
  text = slurp(demo);
  write_file(dir.file("quote-name.toml"), text.replace(text.find("name = \"CA-3\""), 13, "name = \"CA\\\"3\""));
  write_file(dir.file("raw-nul.toml"), std::string("[case]\nname = \"a") + '\0' + "b\"\n");
  // (30 000 parts: a command line within tumble-sim's 64 KiB bound, which a longer one meets first.)
  std::string many = "--set " + std::string("a");
  for (int i = 0; i < 30000; ++i) many += ".a";
  check_rows(dir, {
      {sim + " segments.toml --check", 1, "segments.toml:1: a key of more than 32 dotted parts"},
      {sim + " nested.toml --check", 1, "nested.toml:1: arrays or tables nested more than 32 deep"},
      {sim + " inline.toml --check", 1, "inline.toml:1: arrays or tables nested more than 32 deep"},
      {sim + " long-key.toml --check", 1, "long-key.toml:1: a key longer than 1024 characters"},
      {sim + " dotted.toml --check", 1, "a key of more than 32 dotted parts"},
      {sim + " nul-name.toml --check", 1, "populations[0].name: a control character (code 0) in the name"},
      {sim + " newline-name.toml --check", 1, "populations[0].name: a control character (code 10) in the name"},
      {sim + " quote-name.toml --check", 1, "populations[0].name: the name may not hold '\"'"},
      {sim + " raw-nul.toml --check", 1, "holds NUL bytes"},
      {sim + " " + demo + " --check " + many + "=1", 1, "a key of more than 32 dotted parts"},
  });
  // Under mpirun too (mpirun adds its own lines on a non-zero exit: ours is the first).
  const auto r = run_command("cd " + dir.path().string() + " && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun "
                             "--oversubscribe -np 2 " + sim + " segments.toml --check");
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(r.err.rfind("tumble-sim: segments.toml:1: a key of more than 32 dotted parts", 0) == 0);
}

TEST_CASE("class 4 and 6: logs with impossible values are refused in one line by every reader, nothing written",
          "[e2e][bad-input][files]") {
  TempDir dir;
  const float nan = std::nanf("");
  write_mutated_log(dir.file("nan-contact.h5"), 60, 3, [&](OwnedFrame& f, std::size_t k) { if (k == 2) f.wall_contact_time[8] = nan; }, no_header_edit);
  write_mutated_log(dir.file("nan-t.h5"), 60, 3, [&](OwnedFrame& f, std::size_t k) { if (k == 1) f.temperature[5] = nan; }, no_header_edit);
  write_mutated_log(dir.file("cold.h5"), 60, 3, [&](OwnedFrame& f, std::size_t k) { if (k == 1) f.temperature[5] = -3; }, no_header_edit);
  write_mutated_log(dir.file("inf-x.h5"), 60, 3, [&](OwnedFrame& f, std::size_t k) { if (k == 0) f.position[4] = HUGE_VAL; }, no_header_edit);
  write_mutated_log(dir.file("far.h5"), 60, 3, [&](OwnedFrame& f, std::size_t k) { if (k == 2) f.position[0] = 3.0; }, no_header_edit);
  write_mutated_log(dir.file("names.h5"), 60, 3, [](OwnedFrame&, std::size_t) {},
                    [](LogHeader& h) { h.species[0].name = "A\nB\x1b[31m"; });
  write_mutated_log(dir.file("slash.h5"), 60, 3, [](OwnedFrame&, std::size_t) {}, [](LogHeader& h) { h.species[0].name = "../x"; });
  write_synthetic_log(dir.file("one.h5"), 60, 1);
  const std::string a = " --quiet --min-beads 2 ";
  check_rows(dir, {
      {analyze + " nan-contact.h5" + a + "--bead-stats bs", 1, "wall_contact_time of frame 2: bead 2 holds nan, not a contact time"},
      {analyze + " nan-t.h5" + a + "--csv x.csv", 1, "nan-t.h5: temperature of frame 1: bead 5 holds nan"},
      {analyze + " cold.h5" + a + "--csv x.csv", 1, "temperature of frame 1: bead 5 holds -3, not a temperature above 0 K"},
      {analyze + " inf-x.h5" + a + "--csv x.csv", 1, "inf-x.h5: position of frame 0: bead 1 is at ("},
      {analyze + " far.h5" + a + "--csv x.csv", 1, "position of frame 2: bead 0 is at (3, "},
      {render + " nan-t.h5 --quiet --frame all --out 'r%d.png'", 1, "temperature of frame 1: bead 5 holds nan"},
      {render + " far.h5 --quiet --frame 2 --out r.png", 1, "outside the drum"},
      {analyze + " names.h5" + a + "--csv x.csv", 1, "a species name is empty or holds a control character or '/'"},
      {analyze + " slash.h5" + a + "--field-map fm", 1, "a species name is empty or holds a control character or '/'"},
      {analyze + " one.h5" + a + "--plot p", 1, "--plot: one.h5 gives 1 frame; the figures over time need at least two"},
      {analyze + " one.h5" + a + "--report rep", 1, "--report: one.h5 gives 1 frame"},
      {analyze + " one.h5" + a + "--csv x.csv --grid cartesian:5.5x5", 1, "'5.5' is neither a whole cell count nor a cell size with its unit"},
      {analyze + " one.h5" + a + "--csv x.csv --grid cartesian:0.5mmx0.5mmx0.5mm", 1, "cells; at most 10 million"},
      {analyze + " one.h5" + a + "--csv x.csv --grid cartesian:5mx5", 1, "is larger than the grid's extent"},
  });
  // A render sequence that meets a damaged frame part-way leaves none of its images.
  CHECK_FALSE(fs::exists(dir.file("r0.png")));
}

TEST_CASE("class 5: inputs that exhausted the machine are refused by what their headers imply", "[e2e][bad-input][files]") {
  TempDir dir;
  // A log that declares 2^28 beads and holds none of them.
  const std::string crafted = dir.file("crafted.h5");
  write_synthetic_log(crafted, 60, 2);
  {
    const hid_t f = H5Fopen(crafted.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(f >= 0);
    REQUIRE(H5Ldelete(f, "/particles/beads/radius", H5P_DEFAULT) >= 0);
    hsize_t n = hsize_t{1} << 28, chunk = 1 << 16;
    const hid_t space = H5Screate_simple(1, &n, nullptr), dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, &chunk);
    const hid_t d = H5Dcreate2(f, "/particles/beads/radius", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    REQUIRE(d >= 0);
    H5Dclose(d), H5Pclose(dcpl), H5Sclose(space), H5Fclose(f);
  }
  REQUIRE(fs::file_size(crafted) < (1u << 20));
  ::mkfifo(dir.file("fifo.toml").c_str(), 0644);
  ::mkfifo(dir.file("fifo.h5").c_str(), 0644);
  ::mkfifo(dir.file("cells.fifo").c_str(), 0644);
  write_synthetic_log(dir.file("s.h5"), 60, 3);
  check_rows(dir, {
      {analyze + " crafted.h5 --quiet --csv x.csv", 1, "crafted.h5: declares 268435456 beads but holds the radii of fewer"},
      {render + " crafted.h5 --quiet --out x.png", 1, "declares 268435456 beads"},
      {sim + " fifo.toml --check", 1, "fifo.toml: is a FIFO (named pipe), not a case file"},
      {analyze + " fifo.h5 --quiet --csv x.csv", 1, "fifo.h5: is a FIFO (named pipe), not a log"},
      {sim + " --resume fifo.h5", 1, "fifo.h5: is a FIFO (named pipe), not a log"},
      {analyze + " s.h5 --quiet --csv x.csv --grid cells:cells.fifo", 1, "cells.fifo: is a FIFO (named pipe), not a cell file"},
      {sim + " " + demo + " --check --set contact.neighbor_skin_m=1e300", 1, "contact.neighbor_skin_m: must be at most 0.003"},
      {render + " s.h5 --quiet --out x.png --size 16384x16384", 1, "--size (width) 16384: must lie in 16..8192"},
      {render + " s.h5 --quiet --out x.png --size 8192x8192", 1, "more than 40 million pixels"},
      {sim + " " + demo + " --out x.h5 --threads 1024", 1, "--threads 1024: this machine lets tumble-sim use"},
  });
  // 65 populations: more than the 64 a case may have (each pair of species has its tables).
  std::string many = slurp(demo);
  for (int i = 0; i < 65; ++i)
    many += "\n[[populations]]\nname = \"p" + std::to_string(i) + "\"\nmaterial = \"CA\"\ndiameter_m = 0.003\ncount = 1\n";
  write_file(dir.file("many.toml"), many);
  std::vector<std::string> rules;
  std::string pops;
  for (int i = 0; i < 65; ++i) pops += " --population p" + std::to_string(i) + "=id=" + std::to_string(i);
  std::string pops64;
  for (int i = 0; i < 64; ++i) pops64 += " --population p" + std::to_string(i) + "=id=0..59";
  check_rows(dir, {
      {sim + " many.toml --check", 1, "populations: 67 populations; at most 64"},
      {analyze + " s.h5 --quiet --csv x.csv" + pops, 1, "--population: 65 populations given; at most 64"},
  });
  // 10 million cells x 64 populations: about 21 GB, refused before it is allocated (on a machine
  // of at most 26 GB, as ours; elsewhere the row would allocate it, so it is left out).
  if (physical_memory_bytes() < 26e9)
    check_rows(dir, {{analyze + " s.h5 --quiet --csv x.csv --grid cartesian:1000x1000x10" + pops64, 1,
                      "--grid cartesian:1000x1000x10: 10000000 cells x 64 populations need about 20.8 GB of memory"}});
}

TEST_CASE("class 5: a giant file with a checkpoint's name, or a FIFO, is passed over unread on resume", "[e2e][bad-input][files]") {
  TempDir dir;
  const std::string log = dir.file("run.h5");
  REQUIRE(run_command(sim + " " + demo + " --out " + log + quick).status == 0);
  const auto good = list_checkpoints(log);
  REQUIRE(good.size() == 2);
  {
    // 20 GB, sparse, starting as a checkpoint does and claiming all of it as payload.
    std::ofstream out(dir.file("run.h5.ckpt.999999999999"), std::ios::binary);
    const std::uint32_t format = 1;
    const std::uint64_t payload = 20'000'000'000ull - 28;
    out.write("TUMBLECK", 8);
    out.write(reinterpret_cast<const char*>(&format), 4);
    out.write(reinterpret_cast<const char*>(&payload), 8);
  }
  fs::resize_file(dir.file("run.h5.ckpt.999999999999"), 20'000'000'000ull);
  ::mkfifo(dir.file("run.h5.ckpt.999999999998").c_str(), 0644);
  const auto r = run_command(sim + " --resume " + log + " --duration 0.2 --quiet");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(r.err.find("run.h5.ckpt.999999999999: larger than") != std::string::npos);
  CHECK(LogReader(log).frame_count() == 3);
  // Neither was ours: both are still there.
  CHECK(fs::file_size(dir.file("run.h5.ckpt.999999999999")) == 20'000'000'000ull);
  CHECK(fs::is_fifo(dir.file("run.h5.ckpt.999999999998")));
}

TEST_CASE("class 6: nonsense materials and geometry are refused; a state that goes non-finite stops the run at once",
          "[e2e][bad-input][files]") {
  TempDir dir;
  const std::string run = sim + " " + demo + " --check ";
  check_rows(dir, {
      {run + "--set materials.CA.thermal_conductivity_w_mk=1e300", 1, "materials.CA.thermal_conductivity_w_mk: must lie in 0.001..10000"},
      {run + "--set materials.CA.heat_capacity_j_kgk=1e-300", 1, "materials.CA.heat_capacity_j_kgk: must lie in 10..100000"},
      {run + "--set drum.baffle_thickness_m=1e300", 1, "drum.baffle_thickness_m: must be at most 100 m"},
      {run + "--set drum.baffle_thickness_m=0.2", 1, "take more than half the drum's circumference"},
      {run + "--set heat.initial_temperature_c=1e6", 1, "heat.initial_temperature_c: must be at most 3000 C"},
      {run + "--set populations.CA-3.diameter_m=5", 1, "populations[0].diameter_m: must be at most 1 m"},
      {run + "--set materials.CA.shear_modulus_pa=3.5", 1, "materials.CA.shear_modulus_pa: must lie in 10000..1e+13 Pa"},
      {run + "--set materials.CA.density_kg_m3=1e-300", 1, "materials.CA.density_kg_m3: must lie in 1..100000 kg/m3"},
  });
  // Physically allowed values whose explicit heat step is unstable at this time step: the run
  // stops at the first temperature at or below 0 K, naming the bead; no frame or checkpoint holds it.
  const std::string log = dir.file("blow.h5");
  const auto r = run_command(sim + " " + demo + " --out " + log + " --quiet --duration 0.5 --set materials.CA.heat_capacity_j_kgk=10 "
                             "--set materials.CA.thermal_conductivity_w_mk=10000");
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(line_count(r.err) == 1);
  CHECK(r.err.find("the state is not finite at step") != std::string::npos);
  CHECK(r.err.find(": bead ") != std::string::npos);
  const LogReader after(log);
  std::vector<float> t;
  for (std::size_t f = 0; f < after.frame_count(); ++f) CHECK_NOTHROW(after.read_temperature(f, t));
  const auto ck = list_checkpoints(log);
  REQUIRE(ck.size() == 1);
  CHECK_NOTHROW(read_checkpoint(ck[0].path, checkpoint_size_bound(1400)));
}

TEST_CASE("class 7: names are escaped where they go: XML, CSV, ffmpeg's command line", "[e2e][bad-input][files]") {
  TempDir dir;
  const std::string in = "cd " + dir.path().string() + " && ";
  auto r = run_command(in + sim + " " + demo + " --out 'x&y<z>.h5'" + quick);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string xmf = slurp(dir.file("x&y<z>.xmf"));
  CHECK(xmf.find("x&amp;y&lt;z&gt;.h5:") != std::string::npos);
  CHECK(xmf.find("x&y") == std::string::npos);
  // A species name with a quote and a comma (a log from elsewhere): its CSV columns quoted.
  write_mutated_log(dir.file("q.h5"), 60, 3, [](OwnedFrame&, std::size_t) {}, [](LogHeader& h) { h.species[0].name = "A\"1,x"; });
  r = run_command(in + analyze + " q.h5 --quiet --min-beads 2 --csv q.csv");
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(slurp(dir.file("q.csv")).find(",\"count_A\"\"1,x\",\"fraction_A\"\"1,x\",") != std::string::npos);
  // A movie named like an option.
  write_synthetic_log(dir.file("s.h5"), 60, 3);
  r = run_command(in + render + " s.h5 --quiet --frame all --out 'f%d.png' --movie -y.gif");
  INFO(r.err);
  CHECK(r.status == 0);
  CHECK(fs::file_size(dir.file("-y.gif")) > 100);
  check_no_temporaries(dir.path());
}

TEST_CASE("class 8: standard output that fails, a closed pipe, a full disk on resume", "[e2e][bad-input][files]") {
  TempDir dir;
  write_synthetic_log(dir.file("s.h5"), 60, 3);
  check_rows(dir, {
      {"sh -c '" + analyze + " info s.h5 >/dev/full'", 1, "standard output: cannot write"},
      {"sh -c '" + sim + " " + demo + " --check >/dev/full'", 1, "standard output: cannot write the case report"},
  });
  // A closed pipe stops the run as a signal does: a checkpoint, and the run resumes to its end.
  // The reader goes once settling is done (a stop during settling, by any signal, leaves nothing
  // to resume); the next line the run writes (its progress, every 10 s on a pipe) meets the
  // closed pipe, unless the run was done by then.
  const std::string log = dir.file("piped.h5");
  const auto piped = run_command("bash -c '" + sim + " " + demo + " --out " + log +
                                 " --duration 3 2>&1 | grep -m1 \"settled in\" >/dev/null; exit ${PIPESTATUS[0]}'");
  INFO(piped.err);
  const std::size_t frames = LogReader(log).frame_count();
  if (frames < 31) {
    CHECK(piped.status == 128 + SIGPIPE);
    const auto resumed = run_command(sim + " --resume " + log + " --quiet");
    INFO(resumed.err);
    CHECK(resumed.status == 0);
  } else {
    WARN("the run ended before its first progress line: the closed pipe was not met");
  }
  CHECK(LogReader(log).frame_count() == 31);
}

namespace {
// A small tmpfs (needs root, as CI runs here); unmounted when it goes.
struct SmallDisk {
  std::string path;
  bool mounted = false;
  SmallDisk(const TempDir& dir, const std::string& size) : path(dir.file("small")) {
    fs::create_directory(path);
    mounted = run_command("mount -t tmpfs -o size=" + size + " tmpfs " + path).status == 0;
  }
  ~SmallDisk() {
    if (mounted) run_command("umount " + path);
  }
};
} // namespace

TEST_CASE("class 4: --resume on a nearly full disk: one line, the log as it was, no temporary left", "[e2e][bad-input][files]") {
  TempDir dir;
  const std::string log = dir.file("run.h5");
  REQUIRE(run_command(sim + " " + demo + " --out " + log + quick).status == 0);
  const auto bytes = fs::file_size(log) + fs::file_size(list_checkpoints(log)[0].path) + fs::file_size(list_checkpoints(log)[1].path);
  const SmallDisk disk(dir, std::to_string(bytes + 40 * 1024));
  if (!disk.mounted) {
    WARN("cannot mount a tmpfs here (not root?): the full-disk resume did not run");
    return;
  }
  for (const auto& e : fs::directory_iterator(dir.path()))
    if (e.is_regular_file()) fs::copy_file(e.path(), disk.path + "/" + e.path().filename().string());
  const std::string moved = disk.path + "/run.h5", before = slurp(moved);
  const auto r = run_command(sim + " --resume " + moved + " --duration 0.3 --quiet");
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(line_count(r.err) == 1);
  CHECK(r.err.find("the disk is full") != std::string::npos);
  CHECK(r.err.find("internal error") == std::string::npos);
  CHECK(slurp(moved) == before);
  check_no_temporaries(disk.path);
  // A disk with no byte left (issue 45: HDF5's failed create left its empty file each time, and
  // 64 tries left 64 temporaries, without a word of the disk).
  {
    std::ofstream filler(disk.path + "/filler", std::ios::binary);
    const std::string block(64 * 1024, 'x');
    while (filler.write(block.data(), static_cast<std::streamsize>(block.size()))) {
    }
  }
  const auto full = run_command(sim + " --resume " + moved + " --duration 0.3 --quiet");
  INFO(full.err);
  CHECK(full.status == 1);
  CHECK(line_count(full.err) == 1);
  CHECK(full.err.find("the disk is full") != std::string::npos);
  CHECK(slurp(moved) == before);
  check_no_temporaries(disk.path);
}
