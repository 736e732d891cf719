// Movies from tumble-render: MP4 and GIF read back with ffprobe (frame count and duration), from
// a frame selection with a step and a file name with a space and a quote; one color scale per
// sequence with --range auto.
#include <catch2/catch.hpp>

#include <filesystem>

#include "support/paths.h"
#include "support/run_command.h"
#include "support/synthetic_log.h"

using namespace tumble;
using namespace tumble::test;

namespace {
const std::string render = "env -u DISPLAY " + bin_path("tumble-render");

std::string probe(const std::string& movie, const std::string& entry) {
  const auto r = run_command("ffprobe -v error -count_frames -select_streams v:0 -show_entries " + entry +
                             " -of default=noprint_wrappers=1:nokey=1 \"" + movie + "\"");
  REQUIRE(r.status == 0);
  return r.out.substr(0, r.out.find('\n'));
}
} // namespace

TEST_CASE("tumble-render --movie writes MP4 and GIF with every frame at the asked rate", "[e2e][render][movie]") {
  TempDir dir;
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 200, 14);
  for (const char* ext : {".mp4", ".gif"}) {
    INFO(ext);
    const std::string movie = dir.file(std::string("it's a movie") + ext);
    // Frames 1, 3, ..., 13: seven frames at 5 per second, 1.4 s.
    const auto r = run_command(render + " " + log + " --frame 1:13:2 --size 320x256 --fps 5 --range auto --quiet --out " +
                               dir.file(std::string("f") + ext + "_%03d.png") + " --movie \"" + movie + "\"");
    INFO(r.err);
    REQUIRE(r.status == 0);
    REQUIRE(std::filesystem::exists(movie));
    CHECK(std::stoi(probe(movie, "stream=nb_read_frames")) == 7);
    CHECK(std::stod(probe(movie, "format=duration")) == Approx(1.4).margin(0.21)); // GIF: 1/100 s ticks
    CHECK_FALSE(std::filesystem::exists(movie + ".tmp"));
  }
  // A movie needs two frames; nothing is written when it cannot be made.
  const auto one = run_command(render + " " + log + " --frame 3 --quiet --out " + dir.file("one_%d.png") + " --movie " + dir.file("m.mp4"));
  CHECK(one.status == 1);
  CHECK(one.err.find("--movie: needs at least two frames") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.file("m.mp4")));
}
