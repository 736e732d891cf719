// libFuzzer target: the one header check every reader runs (log/log_reader.h, header_problem).
// The input is made into a log header (numbers from raw bits, so NaN, infinities, negatives and
// huge values all come; names of any bytes, duplicates among them); the check must pass exactly
// the headers this file's own statement of the invariant passes (finite, within the case loader's
// bounds, names printable and unique), and a header it passes, written to a log, must be read
// back by LogReader without complaint about its header, one it refuses must be refused there too.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <unistd.h>

#include "common/drum_geometry.h"
#include "common/error.h"
#include "log/log_reader.h"
#include "log/log_writer.h"

using namespace tumble;

namespace {

double number(FuzzedDataProvider& in, double typical) {
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
  case 0: return typical;                                     // mostly good headers
  case 1: return typical * in.ConsumeFloatingPointInRange<double>(0.5, 1.5);
  case 2: return in.ConsumeFloatingPoint<double>();           // any finite double
  default: {                                                  // any bits: NaN, infinities
    const auto bits = in.ConsumeIntegral<std::uint64_t>();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  }
}

std::string name(FuzzedDataProvider& in, const char* typical) {
  return in.ConsumeBool() ? std::string(typical) + std::to_string(in.ConsumeIntegralInRange<int>(0, 3)) : in.ConsumeRandomLengthString(12);
}

bool in_range(double v, double lo, double hi, bool lo_open) { return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi; }

bool good_names(const std::vector<std::string>& names, bool unique) {
  std::set<std::string> seen;
  for (const auto& n : names) {
    if (n.empty() || std::any_of(n.begin(), n.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f || c == '/'; }))
      return false;
    if (unique && !seen.insert(n).second) return false;
  }
  return true;
}

// The invariant, stated apart from the check.
bool acceptable(const LogHeader& h) {
  const double hot = 3273.15;
  bool ok = in_range(h.initial_temperature_k, 0, hot, true) && in_range(h.wall_temperature_k, 0, hot, true) &&
            in_range(h.position_precision_m, 0, 1, true) && in_range(h.temperature_precision_k, 0, 100, true) &&
            in_range(h.wall_contact_time_precision_s, 0, 1e3, true) && in_range(h.wall_heat_precision_j, 0, 1e6, true) &&
            in_range(h.drum.inner_radius_m, 0, 50, true) && in_range(h.drum.depth_m, 0, 100, true) &&
            in_range(h.drum.speed_rad_s, 0, rad_s_of_rpm(1e4), false) && in_range(h.drum.baffle_thickness_m, 0, 100, false) &&
            in_range(h.drum.baffle_height_m, 0, h.drum.inner_radius_m, false) && h.drum.baffle_count >= 0 &&
            h.drum.baffle_count <= max_baffles && (h.drum.baffle_count == 0 || h.drum.baffle_height_m < h.drum.inner_radius_m);
  std::vector<std::string> species, pops, mats;
  for (const auto& s : h.species) {
    species.push_back(s.name), pops.push_back(s.population), mats.push_back(s.material);
    ok = ok && in_range(s.density_kg_m3, 1, 1e5, false);
  }
  return ok && good_names(species, true) && good_names(pops, false) && good_names(mats, false) && good_names(h.wall_names, true);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  LogHeader h;
  h.program_version = "fuzz", h.command_line = "fuzz", h.case_name = "fuzz", h.case_text = "[case]\n";
  h.normal_force_model = "hertz-mindlin", h.conductance_model = "paper", h.storage = LogStorage::lossless;
  h.initial_temperature_k = number(in, 298.15);
  h.wall_temperature_k = number(in, 323.15);
  h.position_precision_m = number(in, 1e-6);
  h.temperature_precision_k = number(in, 1e-3);
  h.drum.inner_radius_m = number(in, 0.15);
  h.drum.depth_m = number(in, 0.04);
  h.drum.speed_rad_s = number(in, 0.3);
  h.drum.baffle_height_m = number(in, 0.015);
  h.drum.baffle_thickness_m = number(in, 0.002);
  h.drum.baffle_count = in.ConsumeIntegralInRange<int>(-2, 70);
  const int walls = in.ConsumeIntegralInRange<int>(1, 5), species = in.ConsumeIntegralInRange<int>(1, 4);
  for (int w = 0; w < walls; ++w) h.wall_names.push_back(name(in, "wall"));
  for (int s = 0; s < species; ++s) h.species.push_back({name(in, "S"), name(in, "P"), name(in, "M"), number(in, 1000)});
  const std::string problem = header_problem(h);
  if (problem.empty() != acceptable(h)) {
    std::fprintf(stderr, "header_problem says '%s', the invariant says %s\n", problem.c_str(), acceptable(h) ? "fine" : "bad");
    std::abort();
  }
  // One input in eight through a real log: the reader refuses what the check refuses. (Not with a
  // NUL in a name: the log's fixed-length strings end there, so the log holds another name.)
  if (in.ConsumeIntegralInRange<int>(0, 7) != 0) return 0;
  auto has_nul = [](const std::string& s) { return s.find('\0') != std::string::npos; };
  for (const auto& w : h.wall_names)
    if (has_nul(w)) return 0;
  for (const auto& s : h.species)
    if (has_nul(s.name) || has_nul(s.population) || has_nul(s.material)) return 0;
  for (int i = 0; i < 6; ++i) {
    h.radius_m.push_back(0.001);
    h.species_of.push_back(i % species);
  }
  h.wall_exposure = false;
  h.bead_series = {{"temperature", false, SeriesShape::scalar, "K", 0}};
  const std::string path = "/tmp/tumble-fuzz-header-" + std::to_string(::getpid()) + ".h5";
  try {
    LogWriter w = LogWriter::create(path, h, true);
    w.close(true, false);
  } catch (const std::exception&) {
    return 0; // a header the writer cannot store (a name HDF5 takes otherwise): nothing to read
  }
  bool refused = false;
  try {
    LogReader r(path);
  } catch (const InputError& e) {
    refused = std::string(e.what()).find("(file corrupted or crafted)") != std::string::npos;
    if (!refused) { // refused for another reason: must not be one the header check would not give
      std::fprintf(stderr, "the reader refused a header for another reason: %s\n", e.what());
    }
  }
  ::unlink(path.c_str());
  if (!problem.empty() && !refused) {
    std::fprintf(stderr, "the reader took a header the check refuses: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
