// Bad input, table-driven: each row a command line (or case mutation), the exit code, and a
// substring of the one line the program must print; after every row no file in the working
// folder has changed or appeared. (Issue "no input can destroy data or crash a program".)
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>

#include <hdf5.h>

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

namespace {
// A finished log's one dataset cut to `frames` frames (a crafted or damaged log).
void cut_dataset(const std::string& log, const std::string& dataset, hsize_t frames) {
  const hid_t f = H5Fopen(log.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t space = H5Dget_space(d);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  H5Sclose(space);
  REQUIRE(rank >= 1);
  dims[0] = frames;
  CHECK(H5Dset_extent(d, dims) >= 0);
  H5Dclose(d);
  H5Fclose(f);
}
} // namespace

// Issue 45's rows: the one header check every reader shares (8, 9), the one number parser for
// every numeric option (10), the report's one line and no half-made folder (11), a variant's
// series never cutting the table (13), a refusal that echoes no control character (13), --help
// into a full stream (13), a command line bounded before MPI starts (5).
TEST_CASE("every reader refuses a crafted header, every numeric option a NaN, every refusal is one clean line",
          "[e2e][analyze][render][sim][bad-input]") {
  TempDir dir;
  write_synthetic_log_with(dir.file("nan-t0.h5"), 40, 3, [](LogHeader& h) { h.initial_temperature_k = NAN; });
  write_synthetic_log_with(dir.file("inf-wall.h5"), 40, 3, [](LogHeader& h) { h.wall_temperature_k = INFINITY; });
  write_synthetic_log_with(dir.file("inf-drum.h5"), 40, 3, [](LogHeader& h) { h.drum.inner_radius_m = INFINITY; });
  write_synthetic_log_with(dir.file("cold.h5"), 40, 3, [](LogHeader& h) { h.initial_temperature_k = -5; });
  write_synthetic_log_with(dir.file("fast.h5"), 40, 3, [](LogHeader& h) { h.drum.speed_rad_s = 1e9; });
  write_synthetic_log_with(dir.file("twins.h5"), 40, 3, [](LogHeader& h) { h.species[1].name = h.species[0].name; });
  write_synthetic_log_with(dir.file("walls.h5"), 40, 3, [](LogHeader& h) { h.wall_names[1] = h.wall_names[0]; });
  write_synthetic_variant_log(dir.file("short-variant.h5"), 40, 4);
  cut_dataset(dir.file("short-variant.h5"), "particles/beads/temperature@warm/value", 2);
  write_synthetic_log(dir.file("s.h5"), 60, 3);
  { std::ofstream(dir.file("not.png")) << "not a picture"; }
  { std::ofstream(dir.file("notes.txt")) << "words"; }
  const std::string a = analyze + " --quiet --min-beads 2 ", r = render + " --quiet ";
  std::vector<Row> rows;
  for (const auto& [log, expected] : std::vector<std::pair<std::string, std::string>>{
           {"nan-t0.h5", "the initial temperature is not a finite number"},
           {"inf-wall.h5", "the wall temperature is not a finite number"},
           {"inf-drum.h5", "the drum radius is not a finite number"},
           {"cold.h5", "the initial temperature -5 K lies outside"},
           {"fast.h5", "the drum speed 1e+09 rad/s lies outside"},
           {"twins.h5", "the species name 'A' is given twice"},
           {"walls.h5", "the wall name 'cylinder' is given twice"},
           {"short-variant.h5", "temperature@warm holds 2 frames, fewer than the finished log's 4"}}) {
    rows.push_back({a + log + " --csv out.csv", 1, log + ": " + expected});
    rows.push_back({r + log + " --frame 0 --out out.png", 1, log + ": " + expected});
  }
  rows.push_back({a + "s.h5 --penetration p --steady-from nan", 2, "--steady-from: nan: expected a finite number"});
  if (run_command(sim + " --help").out.find("--rebalance-threshold") != std::string::npos) // an MPI build
    rows.push_back({sim + " " + source_path("cases/demo.toml") + " --check --rebalance-threshold nan", 2,
                    "--rebalance-threshold: nan: expected a finite number"});
  rows.push_back({a + "s.h5 --penetration p --steady-from inf", 2, "--steady-from: inf: expected a finite number"});
  rows.push_back({a + "s.h5 --report rep --report-image not.png", 1, "--report-image not.png: is not a png file"});
  rows.push_back({a + "s.h5 --report rep --report-image notes.txt", 1, "--report-image notes.txt: only .png, .gif and .mp4"});
  rows.push_back({a + "s.h5 --report rep --report-movie not.png", 1, "--report-movie not.png: is not a png file"});
  rows.push_back({a + "\"$(printf 's\\033[31m\\n.h5')\" --csv out.csv", 1, "s\\x1b[31m\\x0a.h5: no such file"});
  rows.push_back({"(" + sim + " --help > /dev/full)", 1, "tumble-sim: standard output: cannot write the help"});
  rows.push_back({"(" + analyze + " --version > /dev/full)", 1, "tumble-analyze: standard output: cannot write the version"});
  rows.push_back({"(" + render + " --help > /dev/full)", 1, "tumble-render: standard output: cannot write the help"});
  // (Two 35 000-character overrides: the shell's own limit is 128 KiB for the one string it runs.)
  const std::string big(35000, 'x');
  rows.push_back({sim + " " + source_path("cases/demo.toml") + " --check --set case.name=" + big + " --set case.name=" + big, 2,
                  "bytes, more than the 65536 it may be"});
  check_rows(dir, rows);
  // The report's line, when it fails, is its one refusal (not "wrote" before it), and no folder is left.
  const auto bad = run_command("cd " + dir.path().string() + " && " + a + "s.h5 --report rep --report-image not.png");
  CHECK(bad.err.find("wrote") == std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.file("rep")));
}

TEST_CASE("tumble-sim --variants-file: its lines are --variant's, each checked where it stands, at most 64 variants",
          "[e2e][sim][bad-input]") {
  TempDir dir;
  { std::ofstream(dir.file("ok.txt")) << "# readings\n\nedem:heat.conductance_model=edem\n  warm:heat.initial_temperature_c=30  \n"; }
  { std::ofstream(dir.file("bad.txt")) << "edem:heat.conductance_model=edem\nwarm\n"; }
  {
    std::ofstream many(dir.file("many.txt"));
    for (int k = 0; k < 65; ++k) many << "t" << k << ":heat.initial_temperature_c=" << 20 + k * 0.1 << "\n";
  }
  const std::string demo = source_path("cases/demo.toml");
  const auto ok = run_command(sim + " " + demo + " --check --variants-file " + dir.file("ok.txt"));
  INFO(ok.err);
  CHECK(ok.status == 0);
  CHECK(ok.out.find("heat variant edem: heat.conductance_model=edem") != std::string::npos);
  CHECK(ok.out.find("heat variant warm: heat.initial_temperature_c=30") != std::string::npos);
  check_rows(dir, {
      {sim + " " + demo + " --check --variants-file bad.txt", 1, "--variants-file bad.txt: line 2: --variant warm: expected NAME:KEY=VALUE"},
      {sim + " " + demo + " --check --variants-file many.txt", 1, "65 heat variants with --variant's; at most 64"},
      {sim + " " + demo + " --check --variants-file nope.txt", 1, "nope.txt: no such file"},
      {sim + " --resume x.h5 --variants-file ok.txt", 1, "--resume LOG.h5 takes only"},
  });
}
