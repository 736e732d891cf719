// tumble-render: headless images of a log's frames (VTK into an OSMesa context, no X server).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

#include <vtkImageData.h>

#include "common/colormaps.h"
#include "common/numbers.h"
#include "common/output_path.h"
#include "common/program.h"
#include "common/progress_line.h"
#include "selection/common_parse.h"
#include "log/log_reader.h"
#include "graphics/offscreen_context.h"
#include "selection/population_rules.h"
#include "scene/drum_scene.h"
#include "common/units.h"

namespace {
using namespace tumble;

// An --out pattern: a file name with at most one frame-number field, %d or %0Nd / %Nd (N of one
// or two digits). Any other use of '%' is refused: the pattern is never handed to printf.
struct OutputPattern {
  std::string before, after;
  bool numbered = false, zero_pad = false;
  int width = 0;
};

OutputPattern parse_output_pattern(const std::string& pattern) {
  OutputPattern p;
  const auto at = pattern.find('%');
  if (at == std::string::npos) {
    p.before = pattern;
    return p;
  }
  std::size_t k = at + 1;
  if (k < pattern.size() && pattern[k] == '0') p.zero_pad = true, ++k;
  const std::size_t digits = k;
  while (k < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[k])) && k - digits < 3) ++k;
  if (k - digits > 2 || k >= pattern.size() || pattern[k] != 'd' || pattern.find('%', k) != std::string::npos)
    throw InputError("--out " + pattern + ": a pattern takes exactly one frame-number field, %d or %04d (no other '%')");
  p.width = k > digits ? std::stoi(pattern.substr(digits, k - digits)) : 0;
  p.before = pattern.substr(0, at);
  p.after = pattern.substr(k + 1);
  p.numbered = true;
  return p;
}

std::string output_name(const OutputPattern& p, std::size_t frame) {
  if (!p.numbered) return p.before;
  std::string number = std::to_string(frame);
  if (static_cast<int>(number.size()) < p.width)
    number.insert(0, static_cast<std::size_t>(p.width) - number.size(), p.zero_pad ? '0' : ' ');
  return p.before + number + p.after;
}

// --range auto: the 1st and 99th percentiles of the temperatures of the frames shown (at most 64 of
// them, evenly spread; one scale for the whole sequence), widened to 0.1 K when flatter.
std::pair<double, double> robust_temperature_range(const LogReader& log, const std::vector<std::size_t>& frames) {
  std::vector<float> all, t;
  const std::size_t take = std::min<std::size_t>(frames.size(), 64);
  for (std::size_t k = 0; k < take; ++k) {
    log.read_temperature(frames[k * frames.size() / take], t);
    all.insert(all.end(), t.begin(), t.end());
  }
  auto at = [&](double q) {
    const auto i = static_cast<std::ptrdiff_t>(q * static_cast<double>(all.size() - 1));
    std::nth_element(all.begin(), all.begin() + i, all.end());
    return static_cast<double>(all[static_cast<std::size_t>(i)]);
  };
  double lo = at(0.01), hi = at(0.99);
  if (hi - lo < 0.1) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.05, hi = mid + 0.05;
  }
  return {lo, hi};
}

// Runs a program with its arguments (no shell: names with quotes or spaces are safe); its stderr
// goes to `log`. Returns the exit status (-1 when it could not start).
int run_program_args(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Joins the rendered frames (`images`, in order) into an MP4 (H.264, yuv420p) or a GIF (its own
// palette) at `fps` frames per second, written whole beside `movie` and returned unpublished. The
// images are linked under consecutive numbers in a folder of our own, so any frame selection and
// any file name work; ffmpeg gets the output as a "file:" URL, so a name that starts with '-' is
// never taken for an option.
std::unique_ptr<AtomicOutput> make_movie(const std::string& movie, const std::vector<std::string>& images, int fps) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const ScratchFolder linked(fs::temp_directory_path(ec), "tumble-movie", "--movie " + movie + ": cannot make a temporary folder");
  const fs::path& dir = linked.path();
  for (std::size_t k = 0; k < images.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%08zu.png", k);
    fs::create_symlink(fs::absolute(images[k]), dir / name, ec);
    if (ec) throw InputError("--movie " + movie + ": cannot link the frames (" + ec.message() + ")");
  }
  const bool gif = fs::path(movie).extension() == ".gif";
  // ffmpeg picks the format by the name's ending; -y: the temporary is our own, made empty.
  auto file = std::make_unique<AtomicOutput>(movie, replace_existing_outputs(), "--movie", gif ? ".gif" : ".mp4");
  file->close_file();
  std::vector<std::string> args{"ffmpeg", "-nostdin", "-loglevel", "error", "-y", "-framerate", std::to_string(fps), "-i",
                                "file:" + (dir / "%08d.png").string()};
  if (gif)
    args.insert(args.end(), {"-vf", "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer:bayer_scale=3"});
  else
    args.insert(args.end(), {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"});
  args.push_back("file:" + file->temp_path());
  const std::string log = (dir / "ffmpeg.log").string();
  const int status = run_program_args(args, log);
  if (status != 0) {
    std::ifstream in(log);
    std::string first;
    std::getline(in, first);
    for (char& c : first)
      if (static_cast<unsigned char>(c) < 32) c = ' ';
    throw InputError("--movie " + movie + ": ffmpeg failed" + (first.empty() ? std::string() : " (" + first + ")"));
  }
  return file;
}

// --size WIDTHxHEIGHT: each 16..8192, at most 40 million pixels (the off-screen buffers, color,
// depth, the grab and the PNG, take about 16 bytes a pixel).
std::pair<int, int> parse_image_size(const std::string& size) {
  const auto x = size.find('x');
  if (x == std::string::npos) throw InputError("--size " + size + ": expected WIDTHxHEIGHT, each 16..8192");
  const int width = static_cast<int>(parse_integer(size.substr(0, x), "--size (width)", 16, 8192));
  const int height = static_cast<int>(parse_integer(size.substr(x + 1), "--size (height)", 16, 8192));
  if (static_cast<double>(width) * height > 40e6)
    throw InputError("--size " + size + ": more than 40 million pixels (8K is 33 million); about 16 bytes a pixel are needed");
  return {width, height};
}

bool have_ffmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

// What the command line asks for.
struct RenderCommand {
  std::string log_path, frame_spec = "last", color = "temperature", view = "front", out, size = "1280x1024", range, slab, movie, heat_variant;
  std::string colormap = "inferno";
  std::vector<std::string> populations;
  int fps = 10;
  bool quiet = false, force = false;
};

void add_options(CLI::App& app, RenderCommand& c) {
  app.add_option("log", c.log_path, "log file (HDF5)")->required();
  app.add_option("--frame", c.frame_spec, "N | last | all | FROM:TO[:STEP]")->capture_default_str();
  app.add_option("--color", c.color, "temperature | species | population")
      ->check(CLI::IsMember({"temperature", "species", "population"}))
      ->capture_default_str();
  app.add_option("--view", c.view, "front (all beads through the glass) | slice (beads in a z slab)")
      ->check(CLI::IsMember({"front", "slice"}))
      ->capture_default_str();
  app.add_option("--slab", c.slab, "slice view: Z0:Z1 (default: one bead diameter about mid-depth)");
  app.add_option("--out", c.out, "PNG file, or a pattern with %d / %04d for several frames")->required();
  app.add_option("--size", c.size, "WIDTHxHEIGHT in pixels")->capture_default_str();
  app.add_option("--range", c.range,
                 "temperature colour range T0:T1 in C, or auto (the 1st to 99th percentile of the frames shown; default: the "
                 "case's initial and wall temperatures)");
  app.add_option("--colormap", c.colormap, "temperature colours: " + std::string(names_of(colormaps)))->capture_default_str();
  app.add_option("--heat-variant", c.heat_variant,
                 "with --color temperature: the temperatures of this heat variant of the log (tumble-sim --variant)");
  app.add_option("--population", c.populations, "with --color population: NAME=RULE as in tumble-analyze (repeatable)");
  app.add_option("--movie", c.movie, "also join the frames into FILE.mp4 or FILE.gif (needs ffmpeg)");
  app.add_option("--fps", c.fps, "movie frames per second")->check(CLI::Range(1, 120))->capture_default_str();
  app.add_flag("--quiet", c.quiet, "no progress line");
  app.add_flag("--force", c.force, "replace existing images and movies");
}

void check_movie(const RenderCommand& c) {
  if (c.movie.empty()) return;
  const auto ext = std::filesystem::path(c.movie).extension().string();
  if (ext != ".mp4" && ext != ".gif") throw InputError("--movie " + c.movie + ": the file must end in .mp4 or .gif");
  if (!have_ffmpeg()) throw InputError("--movie " + c.movie + ": ffmpeg is not installed (apt-get install ffmpeg), so no movie can be made");
}

// The frames' images and the movie: their names and folder checked before the first is written.
void check_outputs(const RenderCommand& c, const std::vector<std::size_t>& frames, const OutputPattern& pattern) {
  if (frames.size() > 1 && !pattern.numbered)
    throw InputError("--out " + c.out + ": several frames need a pattern with %d, e.g. frame_%04d.png");
  if (!c.movie.empty() && !pattern.numbered) throw InputError("--movie: --out must be a pattern with %d, e.g. frame_%04d.png");
  if (!c.movie.empty() && frames.size() < 2) throw InputError("--movie: needs at least two frames (--frame FROM:TO or all)");
  OutputSet outputs({c.log_path}, c.force);
  for (const auto f : frames) outputs.add("--out", output_name(pattern, f));
  if (!c.movie.empty()) outputs.add("--movie", c.movie);
  const std::filesystem::path dir = std::filesystem::path(output_name(pattern, 0)).parent_path();
  if (access(dir.empty() ? "." : dir.c_str(), W_OK) != 0) throw InputError(c.out + ": cannot write images (permission denied)");
}

// A pair A:B of quantities with B > A, or nothing.
std::optional<std::pair<double, double>> parse_span(const std::string& text, const char* unit) {
  const auto c = text.find(':');
  if (c == std::string::npos) return std::nullopt;
  const auto a = parse_quantity(text.substr(0, c), unit), b = parse_quantity(text.substr(c + 1), unit);
  if (!a || !b || !(*b > *a)) return std::nullopt;
  return std::make_pair(*a, *b);
}

// The view, the slab and the temperature color range.
void set_view_and_range(SceneOptions& so, const RenderCommand& c, const LogReader& log, const std::vector<std::size_t>& frames) {
  const LogHeader& h = log.header();
  so.view = c.view == "slice" ? View::slice : View::front;
  double max_r = 0;
  for (double r : h.radius_m) max_r = std::max(max_r, r);
  so.slab_z0 = h.drum.depth_m / 2 - max_r, so.slab_z1 = h.drum.depth_m / 2 + max_r;
  if (!c.slab.empty() && c.view != "slice") throw InputError("--slab " + c.slab + ": only with --view slice");
  if (!c.slab.empty()) {
    const auto z = parse_span(c.slab, "length");
    if (!z) throw InputError("--slab " + c.slab + ": expected Z0:Z1 with Z1 > Z0 (metres, or with mm)");
    so.slab_z0 = z->first, so.slab_z1 = z->second;
  }
  const auto map = value_of(colormaps, c.colormap);
  if (!map) throw InputError("--colormap " + c.colormap + ": unknown map (choose one of: " + names_of(colormaps) + ")");
  so.colormap = *map;
  so.t_min_k = h.initial_temperature_k, so.t_max_k = h.wall_temperature_k;
  if (c.range == "auto") {
    const auto [lo, hi] = robust_temperature_range(log, frames);
    so.t_min_k = lo, so.t_max_k = hi;
  } else if (!c.range.empty()) {
    const auto t = parse_span(c.range, "none");
    if (!t) throw InputError("--range " + c.range + ": expected T0:T1 in C with T1 > T0");
    if (!(t->first > -kelvin_offset)) throw InputError("--range " + c.range + ": T0 lies below absolute zero (-273.15 C)");
    so.t_min_k = t->first + kelvin_offset, so.t_max_k = t->second + kelvin_offset;
  }
  if (!(so.t_max_k > so.t_min_k)) so.t_max_k = so.t_min_k + 1; // an unheated run: any range will do
}

// Each bead's category (species or population) and the categories' names; -1 for none.
std::vector<int> bead_categories(SceneOptions& so, const RenderCommand& c, const LogReader& log) {
  const LogHeader& h = log.header();
  std::vector<int> category(log.particle_count(), -1);
  if (so.coloring == Coloring::species) {
    for (std::size_t i = 0; i < category.size(); ++i) category[i] = h.species_of[i];
    for (const auto& s : h.species) so.category_names.push_back(s.name);
  } else if (so.coloring == Coloring::population) {
    const auto pops = select_populations(c.populations, h, c.log_path);
    for (std::size_t p = 0; p < pops.size(); ++p) {
      so.category_names.push_back(pops[p].name);
      for (std::size_t i = 0; i < category.size(); ++i)
        if (pops[p].member[i] && category[i] < 0) category[i] = static_cast<int>(p);
    }
  } else if (!c.populations.empty()) {
    throw InputError("--population: only with --color population");
  }
  return category;
}

// Every frame's image, encoded and written under a temporary name, with a progress line.
std::vector<std::unique_ptr<AtomicOutput>> render_frames(const RenderCommand& c, const LogReader& log, DrumScene& scene,
                                                         const std::vector<std::size_t>& frames, const OutputPattern& pattern,
                                                         const std::vector<int>& category) {
  const auto angles = log.drum_angle();
  std::vector<float> xyz, temp;
  const auto start = std::chrono::steady_clock::now();
  ProgressLine line(c.quiet || frames.size() < 2);
  std::vector<std::unique_ptr<AtomicOutput>> pending;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::size_t f = frames[k];
    log.read_position(f, xyz);
    log.read_temperature(f, temp);
    FrameData fd{log.times()[f], angles[f], xyz.data(), temp.data(), category.data()};
    pending.push_back(write_png_pending(scene.render(fd), output_name(pattern, f)));
    const bool last = k + 1 == frames.size();
    if (line.due(last)) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      char buf[128];
      std::snprintf(buf, sizeof buf, "rendered %zu of %zu frames (%.2f s per image, %.0f s left)", k + 1, frames.size(),
                    el / static_cast<double>(k + 1), el / static_cast<double>(k + 1) * static_cast<double>(frames.size() - k - 1));
      line.show(buf, last);
    }
  }
  return pending;
}

// Everything is checked before the first image is written; the images (and the movie) take
// their names only once every one is made: all or nothing.
int dispatch(const RenderCommand& c) {
  replace_existing_outputs() = c.force;
  const auto [width, height] = parse_image_size(c.size);
  check_movie(c);
  LogReader log(c.log_path);
  if (!c.heat_variant.empty()) log.select_heat_variant(c.heat_variant);
  const auto frames = select_frames(c.frame_spec, "--frame", log.frame_count(), c.log_path);
  const OutputPattern pattern = parse_output_pattern(c.out);
  check_outputs(c, frames, pattern);
  SceneOptions so;
  so.width = width, so.height = height;
  so.coloring = c.color == "temperature" ? Coloring::temperature : c.color == "species" ? Coloring::species : Coloring::population;
  set_view_and_range(so, c, log, frames);
  const std::vector<int> category = bead_categories(so, c, log);
  DrumScene scene(log.header(), so);
  std::vector<std::unique_ptr<AtomicOutput>> pending = render_frames(c, log, scene, frames, pattern, category);
  std::unique_ptr<AtomicOutput> film;
  if (!c.movie.empty()) {
    std::vector<std::string> images;
    for (const auto& p : pending) images.push_back(p->temp_path());
    film = make_movie(c.movie, images, c.fps);
  }
  for (auto& p : pending) p->commit();
  if (film) film->commit();
  return 0;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"tumble-render: headless images of the drum cross-section from a tumble log"};
  RenderCommand command;
  add_options(app, command);
  return run_program("tumble-render", app, argc, argv, [&] { return dispatch(command); });
}
