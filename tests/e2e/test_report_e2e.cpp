// The run report (tumble-analyze --report DIR) loaded in headless Chromium: every image (figures,
// field maps, a rendered frame, the GIF movie) loads from the page alone, and nothing reaches the
// console. A deliberately broken page is checked the same way first, so the check can fail.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "support/paths.h"
#include "support/run_command.h"
#include "support/synthetic_log.h"

using namespace tumble;
using namespace tumble::test;

namespace {
const std::string analyze = "env -u DISPLAY " + bin_path("tumble-analyze");
const std::string render = "env -u DISPLAY " + bin_path("tumble-render");

struct PageCheck {
  int images = -1, broken = -1, errors = -1, console_lines = 0;
};

// Loads a copy of the page with a checker injected first in <head> (it records errors and,
// after load, the images that failed) and reads the result back from the DOM Chromium dumps.
PageCheck load_in_chromium(const std::string& page, const std::string& dir) {
  std::ifstream in(page);
  std::stringstream s;
  s << in.rdbuf();
  std::string html = s.str();
  const std::string checker =
      "<script>window.__errors=0;addEventListener('error',function(){window.__errors++},true);"
      "var __e=console.error;console.error=function(){window.__errors++;__e.apply(console,arguments)};"
      "addEventListener('load',function(){var im=[].slice.call(document.images),b=im.filter(function(i){return !(i.complete&&i.naturalWidth>0)}).length;"
      "document.documentElement.setAttribute('data-check','images='+im.length+' broken='+b+' errors='+window.__errors)});</script>";
  const auto head = html.find("<head>");
  html.insert(head == std::string::npos ? 0 : head + 6, checker);
  const std::string copy = dir + "/checked.html";
  std::ofstream(copy) << html;
  const auto r = run_command("timeout 120 chromium --headless --no-sandbox --disable-gpu --enable-logging=stderr --v=0 "
                             "--virtual-time-budget=5000 --dump-dom file://" + copy);
  PageCheck c;
  std::smatch m;
  if (std::regex_search(r.out, m, std::regex("data-check=\"images=(\\d+) broken=(\\d+) errors=(\\d+)\"")))
    c.images = std::stoi(m[1]), c.broken = std::stoi(m[2]), c.errors = std::stoi(m[3]);
  std::istringstream err(r.err);
  for (std::string line; std::getline(err, line);) c.console_lines += line.find(":CONSOLE") != std::string::npos;
  return c;
}
} // namespace

TEST_CASE("the run report loads in headless Chromium with every image and no console output", "[e2e][report]") {
  REQUIRE(run_command("command -v chromium").status == 0); // scripts/setup.sh installs it
  TempDir dir;
  {
    std::ofstream(dir.file("broken.html")) << "<!DOCTYPE html><html><head></head><body><img src=\"missing.png\">"
                                              "<script>console.error('boom')</script></body></html>";
    const PageCheck bad = load_in_chromium(dir.file("broken.html"), dir.path().string());
    CHECK(bad.images == 1);
    CHECK(bad.broken == 1);
    CHECK(bad.errors >= 1);
    CHECK(bad.console_lines >= 1);
  }
  const std::string log = dir.file("s.h5");
  write_synthetic_log(log, 300, 6);
  REQUIRE(run_command(render + " " + log + " --frame 0:5 --size 320x256 --quiet --out " + dir.file("f_%d.png") + " --movie " +
                      dir.file("m.gif")).status == 0);
  const auto r = run_command(analyze + " " + log + " --min-beads 2 --quiet --report " + dir.file("report") + " --report-image " +
                             dir.file("f_5.png") + " --report-movie " + dir.file("m.gif"));
  INFO(r.err);
  REQUIRE(r.status == 0);
  REQUIRE(std::filesystem::exists(dir.file("report/indices.csv")));
  // Self-contained: no file is referred to but the CSV beside it.
  std::ifstream in(dir.file("report/report.html"));
  std::stringstream s;
  s << in.rdbuf();
  const std::string html = s.str();
  CHECK(html.find("src=\"data:image/png;base64,") != std::string::npos);
  CHECK(html.find("src=\"data:image/gif;base64,") != std::string::npos);
  CHECK(std::regex_search(html, std::regex("src=\"(?!data:)")) == false);
  const PageCheck good = load_in_chromium(dir.file("report/report.html"), dir.file("report"));
  // 3 figures, 3 field maps (A, B, temperature), the frame and the movie.
  CHECK(good.images == 8);
  CHECK(good.broken == 0);
  CHECK(good.errors == 0);
  CHECK(good.console_lines == 0);
  // Bad input: a report image that does not exist; nothing is written.
  const auto missing = run_command(analyze + " " + log + " --quiet --report " + dir.file("r2") + " --report-image " + dir.file("nope.png"));
  CHECK(missing.status == 1);
  CHECK(missing.err.find("--report-image " + dir.file("nope.png") + ": no such file") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.file("r2")));
}
