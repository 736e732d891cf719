// The particle log: round trips in both storage modes, append after reopen, a writer killed in a
// child process, and every kind of bad file giving its own clear error.
#include <catch2/catch.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

#include "common/error.h"
#include "log/h5_handle.h"
#include "log/log_reader.h"
#include "log/log_writer.h"
#include "support/paths.h"
#include "support/synthetic_log.h"
#include "support/temp_dir.h"

using namespace tumble;
using namespace tumble::test;

namespace {
void check_frame_matches(const LogReader& r, std::size_t frame, double pos_tol, double temp_tol) {
  const std::size_t n = r.particle_count();
  const OwnedFrame expect = synthetic_frame(n, frame);
  std::vector<float> pos, temp;
  r.read_position(frame, pos);
  r.read_temperature(frame, temp);
  REQUIRE(pos.size() == 3 * n);
  REQUIRE(temp.size() == n);
  double worst_p = 0, worst_t = 0;
  for (std::size_t i = 0; i < 3 * n; ++i) worst_p = std::max(worst_p, std::abs(pos[i] - expect.position[i]));
  for (std::size_t i = 0; i < n; ++i) worst_t = std::max(worst_t, std::abs(temp[i] - expect.temperature[i]));
  CHECK(worst_p <= pos_tol);
  CHECK(worst_t <= temp_tol);
}
} // namespace

TEST_CASE("lossless log round trip: values, shapes, names, case text", "[log]") {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  const std::size_t n = 257, frames = 5;
  write_synthetic_log(path, n, frames, LogStorage::lossless);
  const LogReader r(path);
  CHECK(r.particle_count() == n);
  CHECK(r.frame_count() == frames);
  CHECK(r.finished());
  CHECK(r.format_version() == 1);
  CHECK(r.header().case_text == synthetic_header(n).case_text);
  CHECK(r.header().species.size() == 2);
  CHECK(r.header().species[1].name == "B");
  CHECK(r.header().species[1].material == "PP");
  CHECK(r.header().wall_names.size() == 4);
  CHECK(r.header().drum.baffle_count == 4);
  CHECK(r.header().radius_m[1] == 0.0015);
  CHECK(r.header().species_of[3] == 1);
  CHECK(r.times()[4] == Approx(0.4));
  CHECK(r.steps()[2] == 200);
  CHECK(r.drum_angle()[3] == Approx(0.0942477));
  CHECK(r.wall_heat()[4][1] == Approx(2.0));
  CHECK(r.contacts()[2] == 6);
  for (std::size_t f = 0; f < frames; ++f) check_frame_matches(r, f, 1e-8, 2e-5); // float32 rounding
  // The XDMF file is written beside the log.
  CHECK(std::filesystem::exists(dir.file("run.xmf")));
}

TEST_CASE("quantized log: values within the stated precision", "[log]") {
  TempDir dir;
  const std::string path = dir.file("q.h5");
  write_synthetic_log(path, 1000, 3, LogStorage::quantized);
  const LogReader r(path);
  CHECK(r.header().storage == LogStorage::quantized);
  // 1 um and 1 mK: rounding to the precision gives half of it, plus HDF5's float32 arithmetic in
  // the scale-offset filter (a few hundredths of the precision); within the stated precision.
  for (std::size_t f = 0; f < 3; ++f) check_frame_matches(r, f, 0.52e-6, 0.52e-3);
}

TEST_CASE("wall exposure round trip: lossless exact to float32, quantized within its precision", "[log]") {
  TempDir dir;
  for (LogStorage storage : {LogStorage::lossless, LogStorage::quantized}) {
    const std::string path = dir.file(storage == LogStorage::lossless ? "l.h5" : "q.h5");
    const std::size_t n = 300, frames = 4;
    write_synthetic_log(path, n, frames, storage);
    const LogReader r(path);
    REQUIRE(r.has_wall_exposure());
    CHECK(r.header().format_minor_version == 3); // the writer writes the current minor version (1.3: heat models)
    const double t_tol = storage == LogStorage::lossless ? 1e-7 : 0.52 * r.header().wall_contact_time_precision_s;
    const double q_tol = storage == LogStorage::lossless ? 1e-9 : 0.52 * r.header().wall_heat_precision_j;
    std::vector<float> time, heat;
    std::vector<std::uint32_t> episodes;
    for (std::size_t f = 0; f < frames; ++f) {
      const OwnedFrame expect = synthetic_frame(n, f);
      r.read_wall_contact_time(f, time);
      r.read_wall_contact_episodes(f, episodes);
      r.read_wall_heat_received(f, heat);
      REQUIRE(time.size() == 4 * n);
      REQUIRE(heat.size() == n);
      double worst_t = 0, worst_q = 0;
      for (std::size_t i = 0; i < 4 * n; ++i) worst_t = std::max(worst_t, std::abs(time[i] - expect.wall_contact_time[i]));
      for (std::size_t i = 0; i < n; ++i) worst_q = std::max(worst_q, std::abs(heat[i] - expect.wall_heat_received[i]));
      CHECK(worst_t <= t_tol);
      CHECK(worst_q <= q_tol);
      CHECK(episodes == expect.wall_contact_episodes);
    }
  }
}

TEST_CASE("velocities are logged when asked", "[log]") {
  TempDir dir;
  const std::string path = dir.file("v.h5");
  LogHeader h = synthetic_header(10);
  h.write_velocities = true;
  set_standard_series(h);
  {
    LogWriter w = LogWriter::create(path, h, false);
    OwnedFrame f = synthetic_frame(10, 0, true);
    w.append(LogGroup::run, f.view);
    w.close(true);
  }
  const LogReader r(path);
  REQUIRE(r.has_velocities());
  std::vector<float> v;
  r.read_angular_velocity(0, v);
  CHECK(v[1] == 2.0f);
}

TEST_CASE("append after reopen continues the same series", "[log]") {
  TempDir dir;
  const std::string path = dir.file("a.h5");
  const std::size_t n = 50;
  {
    LogWriter w = LogWriter::create(path, synthetic_header(n), false);
    for (std::size_t k = 0; k < 2; ++k) {
      OwnedFrame f = synthetic_frame(n, k);
      w.append(LogGroup::run, f.view);
    }
    OwnedFrame s = synthetic_frame(n, 7);
    w.append(LogGroup::settling, s.view);
    w.close(false);
  }
  CHECK_FALSE(LogReader(path).finished());
  {
    LogWriter w = LogWriter::reopen(path);
    CHECK(w.frame_count(LogGroup::run) == 2);
    for (std::size_t k = 2; k < 4; ++k) {
      OwnedFrame f = synthetic_frame(n, k);
      w.append(LogGroup::run, f.view);
    }
    w.close(true);
  }
  const LogReader r(path);
  CHECK(r.frame_count() == 4);
  CHECK(r.frame_count(LogGroup::settling) == 1);
  CHECK(r.finished());
  for (std::size_t f = 0; f < 4; ++f) check_frame_matches(r, f, 1e-8, 2e-5);
}

TEST_CASE("the writer refuses to overwrite unless asked", "[log]") {
  TempDir dir;
  const std::string path = dir.file("x.h5");
  write_synthetic_log(path, 10, 1);
  CHECK_THROWS_WITH(LogWriter::create(path, synthetic_header(10), false),
                    path + ": exists already (use --force to replace it)");
  CHECK_NOTHROW(LogWriter::create(path, synthetic_header(10), true));
}

TEST_CASE("a writer killed with SIGKILL leaves a readable log with every flushed frame", "[log]") {
  TempDir dir;
  const std::string path = dir.file("killed.h5");
  const std::size_t n = 300;
  int ready[2];
  REQUIRE(pipe(ready) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    close(ready[0]);
    LogWriter w = LogWriter::create(path, synthetic_header(n), false);
    for (std::size_t k = 0;; ++k) {
      OwnedFrame f = synthetic_frame(n, k % 50);
      f.view.step = static_cast<std::int64_t>(k);
      f.view.time_s = 0.1 * static_cast<double>(k);
      w.append(LogGroup::run, f.view);
      const char c = 1;
      if (k < 8 && write(ready[1], &c, 1) != 1) _exit(1); // tell the parent frame k is flushed
    }
  }
  close(ready[1]);
  char c;
  for (int k = 0; k < 8; ++k) REQUIRE(read(ready[0], &c, 1) == 1);
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  close(ready[0]);
  REQUIRE(WIFSIGNALED(status));

  const LogReader r(path);
  CHECK(r.frame_count() >= 8);
  CHECK_FALSE(r.finished());
  for (std::size_t f = 0; f < 8; ++f) {
    CHECK(r.steps()[f] == static_cast<std::int64_t>(f));
    check_frame_matches(r, f, 1e-8, 2e-5);
  }
  // Every frame the reader reports is whole.
  std::vector<float> pos;
  CHECK_NOTHROW(r.read_position(r.frame_count() - 1, pos));
}

TEST_CASE("bad files each get one clear error naming the file", "[log]") {
  TempDir dir;
  CHECK_THROWS_WITH(LogReader(dir.file("none.h5")), dir.file("none.h5") + ": no such file");
  {
    std::ofstream(dir.file("text.h5")) << "this is not hdf5\n";
    CHECK_THROWS_WITH(LogReader(dir.file("text.h5")),
                      dir.file("text.h5") + ": not an HDF5 file (or truncated before its superblock)");
  }
  const std::string good = dir.file("good.h5");
  write_synthetic_log(good, 200, 4, LogStorage::quantized);
  const auto size = std::filesystem::file_size(good);
  // Truncated at several points: each is an InputError, never a crash.
  for (double frac : {0.002, 0.3, 0.6, 0.9, 0.99}) {
    const std::string cut = dir.file("cut.h5");
    std::filesystem::copy_file(good, cut, std::filesystem::copy_options::overwrite_existing);
    std::filesystem::resize_file(cut, static_cast<std::uintmax_t>(size * frac));
    INFO("truncated to " << frac);
    try {
      LogReader r(cut);
      std::vector<float> v;
      for (std::size_t f = 0; f < r.frame_count(); ++f) r.read_position(f, v), r.read_temperature(f, v);
      r.wall_heat();
    } catch (const InputError& e) {
      CHECK_THAT(e.what(), Catch::Matchers::StartsWith(cut + ": "));
    }
  }
  // A frame beyond the end.
  const LogReader r(good);
  std::vector<float> v;
  CHECK_THROWS_WITH(r.read_position(9, v), good + ": position: no frame 9 (the log has 4)");
  // An HDF5 file that is not a log.
  {
    h5::silence_errors();
    hid_t f = H5Fcreate(dir.file("other.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
    CHECK_THROWS_WITH(LogReader(dir.file("other.h5")),
                      dir.file("other.h5") + ": not a tumble log (no /h5md or /parameters/tumble group)");
  }
}

TEST_CASE("a log of a newer format version is refused", "[log]") {
  TempDir dir;
  const std::string path = dir.file("v9.h5");
  write_synthetic_log(path, 10, 1);
  {
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t g = H5Gopen2(f, "/parameters/tumble", H5P_DEFAULT);
    hid_t a = H5Aopen(g, "format_version", H5P_DEFAULT);
    long long v = 9;
    H5Awrite(a, H5T_NATIVE_LLONG, &v);
    H5Aclose(a), H5Gclose(g), H5Fclose(f);
  }
  CHECK_THROWS_WITH(LogReader(path), path + ": log format version 9 is not one this tumble reads (1..1)");
}

TEST_CASE("a flipped byte in the per-bead radius is caught by its checksum", "[log]") {
  TempDir dir;
  const std::string path = dir.file("r.h5");
  write_synthetic_log(path, 200, 2);
  // Find the radius chunk in the file and flip one byte of it.
  haddr_t address = HADDR_UNDEF;
  hsize_t size = 0;
  {
    h5::Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    h5::Handle d(H5Dopen2(f, "/particles/beads/radius", H5P_DEFAULT));
    REQUIRE(d.valid());
    h5::Handle dcpl(H5Dget_create_plist(d));
    bool fletcher = false;
    for (int k = 0; k < H5Pget_nfilters(dcpl); ++k) {
      unsigned flags = 0;
      size_t nelem = 0;
      char name[64];
      unsigned config = 0;
      fletcher |= H5Pget_filter2(dcpl, static_cast<unsigned>(k), &flags, &nelem, nullptr, sizeof name, name, &config) ==
                  H5Z_FILTER_FLETCHER32;
    }
    CHECK(fletcher);
    hsize_t offset[1] = {0};
    unsigned mask = 0;
    REQUIRE(H5Dget_chunk_info_by_coord(d, offset, &mask, &address, &size) >= 0);
  }
  REQUIRE(size > 100);
  {
    std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
    io.seekg(static_cast<std::streamoff>(address + 37));
    char c = 0;
    io.get(c);
    io.seekp(static_cast<std::streamoff>(address + 37));
    io.put(static_cast<char>(c ^ 0x10));
  }
  try {
    const LogReader log(path);
    FAIL("a damaged radius was read");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find(path) == 0);
  }
}

TEST_CASE("a log with a heat variant: its series, observables and header read as the variant's", "[log][variants]") {
  TempDir dir;
  const std::string path = dir.file("variant.h5");
  write_synthetic_variant_log(path, 40, 4);
  LogReader r(path);
  CHECK(r.header().format_minor_version == 3);
  REQUIRE(r.header().heat_variants.size() == 1);
  const HeatVariantInfo& v = r.header().heat_variants[0];
  CHECK(v.name == "warm");
  CHECK(v.heat_model == synthetic_heat_model(2, 299.15, 323.15)); // the variant's own thermal model, exactly
  CHECK(v.overrides == std::vector<std::string>{"heat.initial_temperature_c=26"});
  CHECK(v.case_values.size() == 2);
  std::vector<float> own, warm, q_own, q_warm;
  r.read_temperature(3, own);
  r.read_wall_heat_received(3, q_own);
  const auto own_mean = r.mean_temperature();
  const auto own_walls = r.wall_heat();
  r.select_heat_variant("warm");
  CHECK(r.heat_variant() == "warm");
  r.read_temperature(3, warm);
  r.read_wall_heat_received(3, q_warm);
  REQUIRE(warm.size() == own.size());
  for (std::size_t i = 0; i < own.size(); ++i) {
    CHECK(warm[i] == Approx(own[i] + 1.0f));
    CHECK(q_warm[i] == Approx(2 * q_own[i]));
  }
  CHECK(r.mean_temperature()[3] == own_mean[3] + 1.0);
  CHECK(r.wall_heat()[3][0] == 2 * own_walls[3][0]);
  CHECK(r.header().initial_temperature_k == 299.15);
  CHECK(r.header().conductance_model == "edem");
  CHECK(r.header().case_values == v.case_values);
  // Back to the run's own; an unknown variant named with the ones there are.
  r.select_heat_variant("");
  CHECK(r.header().conductance_model == "paper");
  r.read_temperature(3, warm);
  CHECK(warm == own);
  try {
    r.select_heat_variant("cold");
    FAIL("an unknown variant was taken");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == path + ": has no heat variant 'cold' (it has: warm)");
  }
  // A log without variants says it has none; the older formats open as before.
  const std::string plain = dir.file("plain.h5");
  write_synthetic_log(plain, 40, 2);
  LogReader p(plain);
  CHECK(p.header().heat_variants.empty());
  CHECK_THROWS_WITH(p.select_heat_variant("warm"), plain + ": has no heat variant 'warm' (it has none)");
  for (const char* fixture : {"tests/fixtures/log-format-1.h5", "tests/fixtures/log-format-1.1.h5"}) {
    const LogReader old(test::source_path(fixture));
    CHECK(old.header().heat_variants.empty());
    CHECK(old.frame_count() > 0);
  }
}

// Format 1.3: the thermal model the simulator resolved, the run's own and each variant's, read
// back exactly (dealt materials too); a log without one (copied from a 1.2 log) stays 1.2; a
// table of another size than the header implies is refused in one line.
TEST_CASE("the log records the thermal model exactly, dealt materials too, and refuses a table of the wrong size", "[log]") {
  TempDir dir;
  const std::size_t n = 30;
  const std::string plain = dir.file("plain.h5");
  write_synthetic_log(plain, n, 2);
  CHECK(LogReader(plain).header().heat_model == synthetic_heat_model(2, 298.15, 323.15));

  const std::string dealt = dir.file("dealt.h5");
  write_synthetic_log_with(dealt, n, 2, [&](LogHeader& h) {
    HeatModel& m = h.heat_model;
    m.materials = 3, m.classes = 2 * 3;
    m.bead_bead_conductance.assign(36, 0.0), m.bead_wall_conductance.assign(6 * wall_part_count, 0.0);
    for (std::size_t k = 0; k < 36; ++k) m.bead_bead_conductance[k] = 1e-3 * static_cast<double>(k);
    m.thermal_mass_j_k = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
    for (std::size_t i = 0; i < n; ++i) m.dealt_material.push_back(static_cast<std::uint8_t>(i % 3));
  });
  const LogReader d(dealt);
  REQUIRE(d.header().heat_model.dealt());
  CHECK(d.header().heat_model.thermal_class(1, 5) == 1 * 3 + 2);
  CHECK(d.header().heat_model.bead_bead_conductance[35] == 35e-3);

  const std::string old = dir.file("old.h5"); // a 1.2 log: no thermal model, none required
  write_synthetic_log_with(old, n, 2, [](LogHeader& h) { h.heat_model = HeatModel{}; });
  CHECK(LogReader(old).header().format_minor_version == 2);
  CHECK(LogReader(old).header().heat_model.classes == 0);

  const std::string crafted = dir.file("crafted.h5"); // a class too many for its two species
  write_synthetic_log_with(crafted, n, 2, [](LogHeader& h) {
    h.heat_model.classes = 3;
    h.heat_model.thermal_mass_j_k.push_back(1.0);
  });
  try {
    LogReader r(crafted);
    FAIL("a heat model of 3 classes over 2 species was read");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find(crafted) == 0);
    CHECK(std::string(e.what()).find("heat_model") != std::string::npos);
  }
  const std::string negative = dir.file("negative.h5"); // a coefficient below zero
  write_synthetic_log_with(negative, n, 2, [](LogHeader& h) { h.heat_model.bead_bead_conductance[1] = -1.0; });
  try {
    LogReader r(negative);
    FAIL("a negative conductance coefficient was read");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("conductance coefficient") != std::string::npos);
  }
}
