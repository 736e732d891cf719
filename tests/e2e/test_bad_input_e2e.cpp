// Bad input, table-driven: each row a command line (or case mutation), the exit code, and a
// substring of the one line the program must print; after every row no file in the working
// folder has changed or appeared. (Issue "no input can destroy data or crash a program".)
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>

#include "support/bad_input_rows.h"
#include "support/paths.h"
#include "support/run_command.h"
#include "support/synthetic_log.h"

using namespace tumble;
using namespace tumble::test;

namespace {
const std::string sim = bin_path("tumble-sim");
const std::string analyze = "env -u DISPLAY " + bin_path("tumble-analyze");
const std::string render = "env -u DISPLAY " + bin_path("tumble-render");

} // namespace

TEST_CASE("tumble-sim: bad case values, time arithmetic and outputs are refused with one line, nothing written",
          "[e2e][sim][bad-input]") {
  TempDir dir;
  const std::string demo = dir.file("demo.toml");
  std::filesystem::copy_file(source_path("cases/demo.toml"), demo);
  { std::ofstream(dir.file("mine.xmf")) << "someone else's file"; }
  std::filesystem::create_directory(dir.file("adir"));
  const std::string run = sim + " " + demo + " --quiet ";
  check_rows(dir, {
      // Outputs never overwrite inputs, and the sidecar never clobbers what it was not asked to.
      {run + "--out run.xmf", 1, "a log cannot be named .xmf"},
      {run + "--out " + demo + " --force", 1, "is an input of this command"},
      {run + "--out mine.hdf5", 1, "mine.xmf: exists already (use --force to replace it)"},
      {run + "--out adir --force", 1, "adir: is a directory"},
      {run + "--out no/such/folder/x.h5", 1, "the folder no/such/folder does not exist"},
      {run + "--out " + std::string(260, 'l') + ".h5", 1, "the file name is longer than 255 characters"},
      // Time arithmetic: every interval at least a step, no overflowing step counts.
      {run + "--out x.h5 --set time.frame_interval_s=1e-6", 1, "time.frame_interval_s: 1e-06 s is shorter than the time step"},
      {run + "--out x.h5 --set time.frame_interval_s=1e300", 1, "time.frame_interval_s: must be at most 1e+07 s"},
      {run + "--out x.h5 --set settling.frame_interval_s=1e300", 1, "settling.frame_interval_s: must be at most"},
      {run + "--out x.h5 --set checkpoint.interval_s=1e300", 1, "checkpoint.interval_s: must be at most"},
      {run + "--out x.h5 --set checkpoint.interval_s=1e-7", 1, "checkpoint.interval_s: 1e-07 s is shorter than the time step"},
      {run + "--check --set time.duration_s=1e300", 1, "time.duration_s: must be at most 1e+07 s"},
      {run + "--check --set time.duration_s=9e6 --set time.rayleigh_fraction=0.0001", 1, "more than the 1e+12 a run may take"},
      {run + "--out x.h5 --duration nan", 1, "--duration nan: expected a finite number"},
      {run + "--out x.h5 --duration abc", 1, "--duration abc: expected a number"},
      {run + "--out x.h5 --duration 1e300", 1, "--duration 1e300: must lie in 0..1e+07"},
      // Nonsense values pass no more.
      {run + "--check --set materials.CA.density_kg_m3=1e308", 1, "materials.CA.density_kg_m3: must lie in 1..100000 kg/m3"},
      {run + "--check --set drum.speed_rpm=1e300", 1, "drum.speed_rpm: must be at most"},
      {run + "--check --set case.gravity_m_s2=1e300", 1, "case.gravity_m_s2: must be at most"},
      {run + "--check --set drum.inner_diameter_m=1000", 1, "drum.inner_diameter_m: must be at most 100 m"},
      {run + "--check --set populations.99999999999999999999.count=1", 1, "no element '99999999999999999999'"},
      {run + "--check --set time.duration_s=1e999", 1, "--set time.duration_s=1e999: 1e999 is not a finite number"},
      {run + "--check --set populations.CA-3.count=20000000", 1, "GB of memory; this machine has"},
      // Case files that are not case files.
      {sim + " /dev/zero --check", 1, "/dev/zero: is a device, not a case file"},
      {sim + " adir --check", 1, "adir: is a directory, not a case file"},
  });
}

TEST_CASE("tumble-analyze and tumble-render: outputs never replace inputs or existing files, nonsense options refused",
          "[e2e][analyze][render][bad-input]") {
  TempDir dir;
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 60, 3);
  { std::ofstream(dir.file("old.csv")) << "an earlier table"; }
  { std::ofstream(dir.file("old.png")) << "an earlier image"; }
  std::filesystem::create_directory(dir.file("adir"));
  const std::string a = analyze + " " + log + " --quiet --min-beads 2 ";
  const std::string r = render + " " + log + " --quiet ";
  check_rows(dir, {
      {a + "--csv " + log, 1, "--csv " + log + ": is an input of this command"},
      {a + "--csv ./s.h5 --force", 1, "is an input of this command"},
      {a + "--csv adir --force", 1, "--csv adir: is a directory"},
      {a + "--csv old.csv", 1, "--csv old.csv: exists already (use --force to replace it)"},
      {a + "--csv new.csv --plot missing_dir/p", 1, "--plot missing_dir/p-indices.png: the folder missing_dir does not exist"},
      {a + "--csv new.csv --min-beads 0", 2, "--min-beads"},
      {a + "--csv new.csv --min-beads -1", 2, "--min-beads"},
      {a + "--csv new.csv --every 0", 2, "--every"},
      {a + "--csv new.csv --every -1", 2, "--every"},
      {a + "--csv " + std::string(260, 'c') + ".csv", 1, "the file name is longer than 255 characters"},
      {a + "--csv new.csv --grid cartesian:1e-12m", 1, "makes more than 100000 cells along an axis"},
      {a + "--csv new.csv --grid cartesian:5x", 1, "a value between the 'x's is missing"},
      {a + "--csv new.csv --grid-box -1e300:1e300,-1e300:1e300", 1, "reaches far beyond the drum"},
      {a + "--csv new.csv --population a=", 1, "--population a=: the rule is empty"},
      {a + "--csv new.csv --population 'a=diameter<2mm&'", 1, "a condition between the '&'s is missing"},
      // The per-bead analyses (wall exposure, radial profiles, field maps).
      {analyze + " " + source_path("tests/fixtures/log-format-1.h5") + " --quiet --bead-stats bs", 1,
       "--bead-stats: " + source_path("tests/fixtures/log-format-1.h5") + " has no wall exposure (a log of format 1.0"},
      {a + "--bead-stats bs " + log + " " + log, 1, "take one log (got 3)"},
      {a + "--bead-stats old", 1, "--bead-stats old.csv: exists already (use --force to replace it)"},
      {a + "--bead-stats adir/x --radial-profile adir/x", 1, "--radial-profile: adir/x.csv is also written by --bead-stats"},
      {a + "--csv rp.csv --radial-profile rp", 1, "--radial-profile: rp.csv is also written by --csv"},
      {a + "--radial-profile rp --radial-bin 0mm", 1, "--radial-bin 0mm: expected a positive length"},
      {a + "--radial-profile rp --radial-bin wide", 1, "--radial-bin wide: expected a positive length"},
      {a + "--radial-profile rp --radial-bin 1e-12m", 1, "more than 100000 bins across the drum"},
      {a + "--csv new.csv --per-frame", 1, "--per-frame: only with --radial-profile"},
      {a + "--field-map fm --grid cartesian:10x10x3", 1, "--field-map: the grid cartesian:10x10x3 has cells in depth"},
      {a + "--report-image old.png", 1, "--report-image and --report-movie: only with --report DIR"},
      {a + "--report old.csv", 1, "--report old.csv: is a file, not a folder"},
      {a + "--report no/such/dir", 1, "--report no/such/dir: the folder no/such does not exist"},
      {a + "--field-map " + std::string(260, 'm'), 1, "the file name is longer than 255 characters"},
      {r + "--out " + log + " --force", 1, "is an input of this command"},
      {r + "--out x.png --colormap jet", 1, "--colormap jet: unknown map (choose one of: inferno, viridis, magma, cividis, rainbow)"},
      {r + "--out x.png --range hot", 1, "--range hot: expected T0:T1"},
      {r + "--out x_%d.png --frame all --movie m.mp4 --fps 0", 2, "--fps"},
      {r + "--out old.png", 1, "--out old.png: exists already (use --force to replace it)"},
      {r + "--out x.png --size 100x100junk", 1, "--size (height) 100junk: expected a whole number"},
      {r + "--out x.png --size 100x100x100", 1, "--size (height) 100x100: expected a whole number"},
      {r + "--out x.png --range -300:-280", 1, "--range -300:-280: T0 lies below absolute zero"},
      {r + "--out x.png --slab 0:1mm --view front", 1, "--slab 0:1mm: only with --view slice"},
      {r + "--frame all --out 'x%%.png'", 1, "exactly one frame-number field"},
      {r + "--frame all --out 'x%s.png'", 1, "exactly one frame-number field"},
      {r + "--out " + std::string(300, 'n') + ".png", 1, "the file name is longer than 255 characters"},
  });
  // With --force an earlier output is replaced (and only then).
  const auto ok = run_command(a + "--csv " + dir.file("old.csv") + " --force");
  INFO(ok.err);
  CHECK(ok.status == 0);
  std::ifstream in(dir.file("old.csv"));
  std::string first;
  std::getline(in, first);
  CHECK(first.rfind("# tumble-analyze", 0) == 0);
}

TEST_CASE("damaged logs: one line from tumble-analyze, never HDF5's error stack (from any thread)", "[e2e][analyze][bad-input]") {
  TempDir dir;
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 400, 12);
  const auto bytes = std::filesystem::file_size(log);
  int refused = 0;
  for (int k = 0; k < 24; ++k) {
    const std::string bad = dir.file("bad" + std::to_string(k) + ".h5");
    std::filesystem::copy_file(log, bad);
    {
      std::fstream io(bad, std::ios::in | std::ios::out | std::ios::binary);
      const auto at = static_cast<std::streamoff>(bytes * static_cast<std::uintmax_t>(k + 1) / 25);
      io.seekg(at);
      char c = 0;
      io.get(c);
      io.seekp(at);
      io.put(static_cast<char>(c ^ 0x5a));
    }
    const auto r = run_command(analyze + " " + bad + " --min-beads 2 --quiet --csv " + dir.file("out" + std::to_string(k) + ".csv"));
    INFO("byte " << bytes * static_cast<std::uintmax_t>(k + 1) / 25 << " of " << bytes << ": status " << r.status << ": " << r.err);
    CHECK(r.err.find("HDF5-DIAG") == std::string::npos);
    CHECK(line_count(r.err) <= 1);
    CHECK(r.status != 3); // never an "internal error"
    if (r.status != 0) {
      ++refused;
      CHECK(r.err.find(bad) != std::string::npos);
      CHECK_FALSE(std::filesystem::exists(dir.file("out" + std::to_string(k) + ".csv")));
    }
  }
  CHECK(refused > 12); // most of a log is checksummed data
}

namespace {
// A 600 kB tmpfs (needs root, as CI runs here); unmounted when it goes.
struct TinyDisk {
  std::string path;
  bool mounted = false;
  explicit TinyDisk(const TempDir& dir) : path(dir.file("tiny")) {
    std::filesystem::create_directory(path);
    mounted = run_command("mount -t tmpfs -o size=600k tmpfs " + path).status == 0;
  }
  ~TinyDisk() {
    if (mounted) run_command("umount " + path);
  }
};
} // namespace

TEST_CASE("a full disk is named as such, and leaves no temporary behind", "[e2e][sim][bad-input]") {
  TempDir dir;
  const TinyDisk disk(dir);
  if (!disk.mounted) {
    WARN("cannot mount a tmpfs here (not root?): the full-disk check did not run");
    return;
  }
  // The t = 0 checkpoint of 1 400 beads (~600 kB) does not fit beside the log.
  const auto r = run_command(sim + " " + source_path("cases/demo.toml") + " --quiet --duration 0.2 --out " + disk.path + "/d.h5");
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(line_count(r.err) == 1);
  CHECK(r.err.find("the disk is full") != std::string::npos);
  for (const auto& e : std::filesystem::directory_iterator(disk.path)) {
    INFO(e.path());
    CHECK(e.path().string().find(".tmp") == std::string::npos);
  }
  // The render and the analysis say the same of their outputs.
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 4000, 3);
  { std::ofstream(disk.path + "/filler") << std::string(560 * 1024, 'x'); }
  const auto a = run_command(analyze + " " + log + " --min-beads 2 --quiet --plot " + disk.path + "/p");
  INFO(a.err);
  CHECK(a.status == 1);
  CHECK(line_count(a.err) == 1);
  for (const auto& e : std::filesystem::directory_iterator(disk.path)) CHECK(e.path().string().find(".tmp") == std::string::npos);
}
