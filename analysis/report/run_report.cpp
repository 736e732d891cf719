#include "report/run_report.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "common/error.h"
#include "common/output_path.h"
#include "common/text_escape.h"
#include "common/safe_files.h"
#include "selection/common_parse.h"
#include "log/log_reader.h"
#include "pipeline/bead_analyses.h"
#include "pipeline/heat_variant_tables.h"
#include "plot/bead_figures.h"
#include "plot/paper_figures.h"
#include "tumble/version.h"
#include "common/units.h"

namespace tumble {
namespace fs = std::filesystem;
namespace {

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += table[(v >> k) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// An image or movie to embed: a regular file (never a FIFO), at most 1 GiB.
std::string read_whole(const std::string& path, const std::string& what) {
  try {
    return read_regular_file(path, "image or movie file", std::uintmax_t{1} << 30);
  } catch (const InputError& e) {
    throw InputError(what + " " + e.what());
  }
}

// A media file's MIME type from its name, once its first bytes say it is what the name says (PNG's
// signature, GIF87a/GIF89a, an MP4's ftyp box); InputError otherwise.
std::string media_type(const std::string& path, const std::string& what, const std::string& bytes) {
  const std::string ext = fs::path(path).extension().string();
  const std::string type = ext == ".png" ? "image/png" : ext == ".gif" ? "image/gif" : ext == ".mp4" ? "video/mp4" : "";
  if (type.empty()) throw InputError(what + " " + path + ": only .png, .gif and .mp4 can be shown");
  const bool ok = ext == ".png"   ? bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0
                  : ext == ".gif" ? bytes.compare(0, 6, "GIF87a") == 0 || bytes.compare(0, 6, "GIF89a") == 0
                                  : bytes.size() >= 8 && bytes.compare(4, 4, "ftyp") == 0;
  if (!ok) throw InputError(what + " " + path + ": is not a " + ext.substr(1) + " file (its first bytes say otherwise)");
  return type;
}

std::string data_uri(const std::string& path, const std::string& what) {
  const std::string bytes = read_whole(path, what);
  return "data:" + media_type(path, what, bytes) + ";base64," + base64(bytes);
}

// A value of the log's resolved case, or "-".
std::string case_value(const LogHeader& h, const std::string& key) {
  const std::string v = logged_case_value(h.case_values, key);
  return v.empty() ? "-" : v;
}

std::string number(double v, int precision = 4) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

// The page's head: title, style, what was analysed how.
void write_head(std::ostream& h, const std::vector<LogAnalysis>& results, const AnalysisOptions& o) {
  std::string title;
  for (const auto& a : results) title += (title.empty() ? "" : ", ") + fs::path(a.log).stem().string();
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>tumble report: " << markup_escaped(title)
    << "</title>\n<style>body{font-family:sans-serif;max-width:1250px;margin:1em auto;padding:0 1em;color:#222}"
       "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:left;font-size:90%}"
       "th{background:#eee}img,video{max-width:100%;border:1px solid #ddd;margin:.3em 0}h2{border-bottom:1px solid #ccc}"
       ".note{color:#555;font-size:90%}</style></head>\n<body>\n";
  h << "<h1>tumble report: " << markup_escaped(title) << "</h1>\n<p class=\"note\">tumble-analyze " << version_string << ", " << date
    << "; grid " << markup_escaped(o.grid) << " (" << markup_escaped(o.grid_frame) << " frame), cells with at least " << o.min_beads
    << " beads; frames " << markup_escaped(o.frames) << (o.every > 1 ? ", every " + std::to_string(o.every) : std::string())
    << ". The full table: <a href=\"indices.csv\">indices.csv</a> beside this page.</p>\n";
}

// "; heat variant NAME (its overrides)" for a variant's heat, else nothing.
std::string heat_variant_note(const LogHeader& hd, const std::string& name) {
  const std::ptrdiff_t k = hd.heat_variant_index(name);
  if (name.empty() || k < 0) return "";
  std::string sets;
  for (const auto& o : hd.heat_variants[static_cast<std::size_t>(k)].overrides) sets += (sets.empty() ? "" : ", ") + o;
  return "; heat variant <b>" + markup_escaped(name) + "</b> (" + markup_escaped(sets) + ")";
}

// One run's row: its case, beads, populations, drum, walls, heat, frames and command line.
void write_run_row(std::ostream& h, const std::string& path, const std::string& heat_variant) {
  const LogReader log = open_for_heat(path, heat_variant);
  const LogHeader& hd = log.header();
  std::ostringstream pops, walls;
  std::vector<std::size_t> count(hd.species.size(), 0);
  for (auto s : hd.species_of) ++count[static_cast<std::size_t>(s)];
  for (std::size_t s = 0; s < hd.species.size(); ++s)
    pops << markup_escaped(hd.species[s].name) << ": " << count[s] << " " << markup_escaped(hd.species[s].material) << " ("
         << number(hd.species[s].density_kg_m3) << " kg/m3)<br>";
  for (const auto& w : hd.wall_names) {
    const std::string mode = case_value(hd, "walls." + w + ".thermal");
    walls << markup_escaped(w) << ": " << markup_escaped(mode);
    if (mode == "fixed") walls << " at " << markup_escaped(case_value(hd, "walls." + w + ".temperature_c")) << " C";
    walls << "<br>";
  }
  h << "<tr><td>" << markup_escaped(path) << "</td><td>" << markup_escaped(hd.case_name) << "</td><td>" << log.particle_count()
    << "</td><td>" << pops.str() << "</td><td>D " << number(2 * hd.drum.inner_radius_m) << " m, depth " << number(hd.drum.depth_m)
    << " m, " << number(rpm_of_rad_s(hd.drum.speed_rad_s)) << " rpm, " << hd.drum.baffle_count << " baffles "
    << number(hd.drum.baffle_height_m * 1e3) << " x " << number(hd.drum.baffle_thickness_m * 1e3) << " mm</td><td>" << walls.str()
    << "</td><td>" << markup_escaped(hd.conductance_model) << " conductance; beads from " << number(hd.initial_temperature_k - kelvin_offset)
    << " C" << heat_variant_note(hd, heat_variant) << "</td><td>" << log.frame_count() << ", t = 0 .. " << (log.frame_count() ? number(log.times().back()) : "-")
    << " s</td><td>tumble " << markup_escaped(hd.program_version) << ": <code>" << markup_escaped(hd.command_line) << "</code></td></tr>\n";
}

// The last frame's indices of each log.
void write_last_indices(std::ostream& h, const std::vector<LogAnalysis>& results) {
  h << "<h2>Indices at the last frame analysed</h2>\n<table><tr><th>log</th><th>t (s)</th><th>mean T (C)</th><th>TSI (K)</th>";
  for (const auto& p : results.front().population_names)
    h << "<th>" << markup_escaped(p) << ": MSI (floor)</th><th>" << markup_escaped(p) << ": TSI' (K)</th><th>" << markup_escaped(p) << ": mean T (C)</th>";
  h << "</tr>\n";
  for (const auto& a : results) {
    if (a.rows.empty()) continue;
    const FrameRow& r = a.rows.back();
    h << "<tr><td>" << markup_escaped(fs::path(a.log).stem().string()) << "</td><td>" << number(r.time_s) << "</td><td>" << number(r.t_mean_c, 6)
      << "</td><td>" << number(r.tsi_k) << "</td>";
    for (const auto& p : r.populations)
      h << "<td>" << number(p.msi, 3) << " (" << number(p.msi_floor, 2) << ")</td><td>" << number(p.tsi_k) << "</td><td>" << number(p.t_mean_c, 6) << "</td>";
    h << "</tr>\n";
  }
  h << "</table>\n";
}

// A field map of each log over the frames analysed (cross-section grids only), drawn in `scratch`.
void write_field_map_section(std::ostream& h, const std::vector<LogAnalysis>& results, const AnalysisOptions& o, const fs::path& scratch) {
  bool any_map = false;
  for (const auto& a : results) {
    BeadAnalysisRequest req;
    req.field_map = true;
    BeadAnalyses maps;
    try {
      maps = run_bead_analyses(a.log, o, req);
    } catch (const InputError&) { // a grid with cells in depth: no map, said on the page
      continue;
    }
    if (!any_map) h << "<h2>Field maps (pooled over the frames analysed)</h2>\n";
    any_map = true;
    const std::string prefix = (scratch / ("map-" + fs::path(a.log).stem().string())).string();
    write_field_maps(prefix, maps);
    h << "<h3>" << markup_escaped(fs::path(a.log).stem().string()) << "</h3>\n<p>";
    for (const auto& p : field_map_paths(prefix, maps.population_names))
      h << "<img style=\"max-width:49%\" alt=\"" << markup_escaped(fs::path(p).filename().string()) << "\" src=\"" << data_uri(p, "field map")
        << "\">";
    h << "</p>\n";
  }
  if (!any_map) h << "<p class=\"note\">No field map: the grid " << markup_escaped(o.grid) << " has cells in depth.</p>\n";
}

// The images and the movie the user gave.
void write_media(std::ostream& h, const ReportInputs& inputs) {
  if (!inputs.images.empty()) {
    h << "<h2>Images</h2>\n";
    for (const auto& img : inputs.images)
      h << "<p><img alt=\"" << markup_escaped(fs::path(img).filename().string()) << "\" src=\"" << data_uri(img, "--report-image") << "\"><br>"
        << "<span class=\"note\">" << markup_escaped(fs::path(img).filename().string()) << "</span></p>\n";
  }
  if (!inputs.movie.empty()) {
    h << "<h2>Movie</h2>\n";
    const std::string uri = data_uri(inputs.movie, "--report-movie");
    if (fs::path(inputs.movie).extension() == ".mp4")
      h << "<p><video controls src=\"" << uri << "\"></video></p>\n";
    else
      h << "<p><img alt=\"" << markup_escaped(fs::path(inputs.movie).filename().string()) << "\" src=\"" << uri << "\"></p>\n";
  }
}

} // namespace

void check_report_media(const std::string& path, const std::string& what) {
  // Its first bytes alone (the page reads it whole later): as read_whole checks it, size included.
  std::string head;
  try {
    const OpenedInput in = open_regular_file(path, "image or movie file", std::uintmax_t{1} << 30);
    head.resize(16);
    const ssize_t got = ::read(in.fd, head.data(), head.size());
    ::close(in.fd);
    head.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
  } catch (const InputError& e) {
    throw InputError(what + " " + e.what());
  }
  media_type(path, what, head);
}

std::vector<std::string> report_paths(const std::string& dir) {
  return {(fs::path(dir) / "report.html").string(), (fs::path(dir) / "indices.csv").string()};
}

std::string write_report(const std::string& dir, const std::vector<LogAnalysis>& results, const AnalysisOptions& o,
                         const ReportInputs& inputs) {
  const auto paths = report_paths(dir);
  // Figures are drawn into a scratch folder inside DIR and embedded; the folder goes afterwards.
  const ScratchFolder figures(fs::path(dir), ".report-figures", "--report " + dir + ": cannot write into it");
  const fs::path& scratch = figures.path();
  std::ostringstream h;
  write_head(h, results, o);
  h << "<h2>Runs</h2>\n<table><tr><th>log</th><th>case</th><th>beads</th><th>populations</th><th>drum</th><th>walls</th>"
       "<th>heat</th><th>frames</th><th>made by</th></tr>\n";
  for (const auto& a : results) write_run_row(h, a.log, o.heat_variant);
  h << "</table>\n";
  write_last_indices(h, results);
  h << "<h2>Indices against time (the paper's Figs. 1-3)</h2>\n";
  for (const auto& fig : write_paper_figures((scratch / "fig").string(), index_table(results, o),
                                             o.tsi_around_population_mean))
    h << "<p><img alt=\"" << markup_escaped(fs::path(fig).filename().string()) << "\" src=\"" << data_uri(fig, "figure") << "\"></p>\n";
  write_field_map_section(h, results, o, scratch);
  write_media(h, inputs);
  h << "</body></html>\n";
  // The two files are one result: the table goes again when the page cannot be written.
  write_csv(paths[1], results, o);
  try {
    write_text_file(paths[0], "report page", [&](std::ostream& out) { out << h.str(); });
  } catch (...) {
    std::error_code ec;
    fs::remove(paths[1], ec); // the table this call has just published
    throw;
  }
  return paths[0];
}

} // namespace tumble
