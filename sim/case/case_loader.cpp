// Case-file loader: TOML -> validated Case. Every key read goes through TableReader, which
// remembers what it was asked for, so unknown keys are caught with the nearest valid name.
// This file is long (about 850 lines) because it holds the whole case schema in one place: the
// TableReader, one read_* function per section (listed in order by parse_case), validate(Case)
// for the cross-section checks (schedule, memory, fill), --set and --variant, and the heat
// variants resolved as cases of their own; each piece is short.
#include "case/case_loader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <unistd.h>

#include <toml++/toml.h>

#include "case/derived.h"
#include "case/heat_variants.h"
#include "case/toml_shape.h"
#include "common/error.h"
#include "common/machine.h"
#include "common/safe_files.h"

namespace tumble {
namespace {

// The most any time key may hold (116 days of drum time) and the most steps a run may take:
// beyond them a value is a typo, and step arithmetic would overflow.
constexpr double max_time_s = 1e7;
constexpr double max_steps = 1e12;
// The largest case file read (a case is a few kB; /dev/zero is not one).
constexpr std::size_t max_case_bytes = 16u << 20;
void check_schedule(const Case& c, const DerivedCase& d, const std::string& file);

// The most populations (and materials) a case may have: each pair of species has its own
// contact tables.
constexpr std::size_t max_populations = 64;

// A name that becomes part of file names, CSV headers and terminal lines (a material, a
// population): printable, no quotes or slashes, at most 64 characters.
void check_name(const std::string& name, const std::string& file, const std::string& key) {
  if (name.empty()) throw InputError(file + ": " + key + ": an empty name");
  if (name.size() > 64) throw InputError(file + ": " + key + ": a name longer than 64 characters");
  for (char ch : name) {
    const auto u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) throw InputError(file + ": " + key + ": a control character (code " + std::to_string(u) + ") in the name");
    if (ch == '/' || ch == '\\' || ch == '"' || ch == ',' || ch == '=' || ch == '|' || ch == '&')
      throw InputError(file + ": " + key + ": the name may not hold '" + std::string(1, ch) +
                       "' (names become file names, CSV columns and population rules)");
  }
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Reads one TOML table; every accessor marks its key as known.
class TableReader {
public:
  TableReader(const toml::table& table, std::string path, const std::string& file)
      : table_(table), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(std::string_view key, const std::string& reason) const {
    throw InputError(file_ + ": " + key_path(key) + ": " + reason);
  }
  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  const toml::node* find(std::string_view key) {
    known_.insert(std::string(key));
    return table_.get(key);
  }
  const toml::node& require(std::string_view key) {
    const toml::node* n = find(key);
    if (!n) {
      // A misspelt key shows up as this one missing: name the misspelling instead.
      for (const auto& [k, v] : table_) {
        const std::string other(k.str());
        if (!known_.count(other) && edit_distance(other, key) <= 2)
          fail(other, "unknown key (did you mean '" + std::string(key) + "'?)");
      }
      fail(key, "missing key");
    }
    return *n;
  }

  double number(std::string_view key) { return as_number(key, require(key)); }
  std::optional<double> optional_number(std::string_view key) {
    const toml::node* n = find(key);
    if (!n) return std::nullopt;
    return as_number(key, *n);
  }
  double number_or(std::string_view key, double fallback) {
    return optional_number(key).value_or(fallback);
  }
  std::int64_t integer(std::string_view key) {
    const toml::node& n = require(key);
    if (auto v = n.value_exact<std::int64_t>()) return *v;
    if (auto d = n.value_exact<double>(); d && std::floor(*d) == *d && std::abs(*d) < 9e15)
      return static_cast<std::int64_t>(*d);
    fail(key, std::string("expected an integer, got ") + type_name(n));
  }
  std::int64_t integer_or(std::string_view key, std::int64_t fallback) {
    return find(key) ? integer(key) : fallback;
  }
  std::string string(std::string_view key) { return as_string(key, require(key)); }
  std::string string_or(std::string_view key, const std::string& fallback) {
    const toml::node* n = find(key);
    return n ? as_string(key, *n) : fallback;
  }
  bool boolean_or(std::string_view key, bool fallback) {
    const toml::node* n = find(key);
    if (!n) return fallback;
    if (auto v = n->value_exact<bool>()) return *v;
    fail(key, std::string("expected true or false, got ") + type_name(*n));
  }
  const toml::table& table(std::string_view key) {
    const toml::node& n = require(key);
    if (!n.is_table()) fail(key, std::string("expected a table, got ") + type_name(n));
    return *n.as_table();
  }
  const toml::table* optional_table(std::string_view key) {
    const toml::node* n = find(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(key, std::string("expected a table, got ") + type_name(*n));
    return n->as_table();
  }
  const toml::array& array(std::string_view key) {
    const toml::node& n = require(key);
    if (!n.is_array()) fail(key, std::string("expected an array, got ") + type_name(n));
    return *n.as_array();
  }

  // Named-model keys: the value must be one of the table's names.
  template <class Enum, std::size_t N>
  Enum model(std::string_view key, const std::array<NamedValue<Enum>, N>& names,
             std::optional<Enum> fallback = std::nullopt) {
    if (!find(key)) {
      if (fallback) return *fallback;
      require(key);
    }
    const std::string s = string(key);
    if (auto v = value_of(names, s)) return *v;
    fail(key, "unknown value '" + s + "' (choose one of: " + names_of(names) + ")");
  }

  // Unknown keys: an error naming the nearest known key.
  void finish() const {
    for (const auto& [k, v] : table_) {
      const std::string key(k.str());
      if (known_.count(key)) continue;
      std::string best;
      std::size_t best_d = std::numeric_limits<std::size_t>::max();
      for (const auto& cand : known_) {
        std::size_t d = edit_distance(key, cand);
        if (d < best_d) best_d = d, best = cand;
      }
      std::string reason = "unknown key";
      if (!best.empty() && best_d <= std::max<std::size_t>(3, key.size() / 2))
        reason += " (did you mean '" + best + "'?)";
      fail(key, reason);
    }
  }

  // Range checks, each naming the key and the value.
  double positive(std::string_view key, double v) const {
    if (!(v > 0) || !std::isfinite(v)) fail(key, "must be positive (got " + fmt(v) + ")");
    return v;
  }
  // Sane bounds: a value above them is a typo or an attack, never a case.
  double at_most(std::string_view key, double v, double hi, const char* unit) const {
    if (!(v <= hi)) fail(key, "must be at most " + fmt(hi) + " " + unit + " (got " + fmt(v) + ")");
    return v;
  }
  double non_negative(std::string_view key, double v) const {
    if (!(v >= 0) || !std::isfinite(v)) fail(key, "must not be negative (got " + fmt(v) + ")");
    return v;
  }
  double in_open_range(std::string_view key, double v, double lo, double hi) const {
    if (!(v > lo && v < hi))
      fail(key, "must lie in (" + fmt(lo) + ", " + fmt(hi) + ") (got " + fmt(v) + ")");
    return v;
  }
  double in_half_open_range(std::string_view key, double v, double lo, double hi) const {
    if (!(v > lo && v <= hi))
      fail(key, "must lie in (" + fmt(lo) + ", " + fmt(hi) + "] (got " + fmt(v) + ")");
    return v;
  }
  // A temperature in C: above absolute zero and at most 3000 C (no bead material survives more).
  double celsius(std::string_view key, double v) const {
    if (!(v > -kelvin_offset) || !std::isfinite(v))
      fail(key, "must be above absolute zero, -273.15 (got " + fmt(v) + ")");
    if (!(v <= 3000)) fail(key, "must be at most 3000 C (got " + fmt(v) + ")");
    return v + kelvin_offset;
  }
  // Physical bounds: lo <= v <= hi, in `unit`.
  double within(std::string_view key, double v, double lo, double hi, const char* unit) const {
    if (!(v >= lo && v <= hi))
      fail(key, "must lie in " + fmt(lo) + ".." + fmt(hi) + " " + unit + " (got " + fmt(v) + ")");
    return v;
  }

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

private:
  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date or time";
    }
  }
  double as_number(std::string_view key, const toml::node& n) const {
    if (auto v = n.value_exact<double>()) return *v;
    if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
    fail(key, std::string("expected a number, got ") + type_name(n));
  }
  std::string as_string(std::string_view key, const toml::node& n) const {
    if (auto v = n.value_exact<std::string>()) return *v;
    fail(key, std::string("expected a string, got ") + type_name(n));
  }

  const toml::table& table_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> known_;
};

bool is_power_of_ten(double v) {
  const double e = std::log10(v);
  return std::abs(e - std::round(e)) < 1e-9;
}

// ---- --set KEY=VALUE -------------------------------------------------------------------------

void apply_override(toml::table& root, const std::string& assignment, const std::string& file) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected KEY=VALUE");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  check_toml_shape(key + " = " + text, "--set " + (assignment.size() > 80 ? assignment.substr(0, 80) + "..." : assignment));

  // The value is TOML (a number, a quoted string, true/false, an array); a bare word is a string.
  toml::table holder;
  try {
    holder = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    // A bare word is a string, but what reads as a number must be one (1e999 is not).
    char* end = nullptr;
    std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size())
      throw InputError("--set " + assignment + ": " + text + " is not a finite number");
    holder.insert_or_assign("v", text);
  }

  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw InputError("--set " + assignment + ": empty key segment");
    parts.push_back(part);
  }
  toml::node* node = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i];
    if (auto* t = node->as_table()) {
      toml::node* child = t->get(part);
      if (!child) child = &t->insert_or_assign(part, toml::table{}).first->second;
      node = child;
    } else if (auto* a = node->as_array()) {
      toml::node* child = nullptr;
      if (!part.empty() && std::all_of(part.begin(), part.end(), ::isdigit)) {
        const std::size_t idx = part.size() > 9 ? a->size() : std::stoul(part);
        if (idx < a->size()) child = a->get(idx);
      } else {
        for (auto& elem : *a)
          if (auto* et = elem.as_table(); et && et->get("name") &&
                                         et->get("name")->value_or(std::string{}) == part)
            child = &elem;
      }
      if (!child)
        throw InputError(file + ": --set " + key + ": no element '" + part + "' in that array");
      node = child;
    } else {
      throw InputError(file + ": --set " + key + ": '" + part + "' is not a table");
    }
  }
  auto* t = node->as_table();
  if (!t) throw InputError(file + ": --set " + key + ": parent is not a table");
  // A wall made adiabatic drops its temperature, which would mean nothing (and is refused).
  if (parts.size() == 3 && parts[0] == "walls" && parts[2] == "thermal" && holder.get("v")->value_or(std::string{}) == "adiabatic")
    t->erase("temperature_c");
  t->insert_or_assign(parts.back(), std::move(*holder.get("v")));
}

// ---- the schema -------------------------------------------------------------------------------

std::size_t material_index(const std::vector<Material>& materials, const std::string& name,
                           TableReader& r, std::string_view key) {
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return i;
  std::string known;
  for (const auto& m : materials) known += (known.empty() ? "" : ", ") + m.name;
  r.fail(key, "unknown material '" + name + "' (defined: " + known + ")");
}

// An optional section: its table, or an empty one in which every key takes its default.
TableReader optional_section(TableReader& top, const char* name) {
  static const toml::table empty;
  const toml::table* t = top.optional_table(name);
  return TableReader(t ? *t : empty, name, top.file());
}

// [case]: name, seed, gravity.
void read_case_section(TableReader& top, Case& c) {
  const std::string& file = top.file();
  TableReader r(top.table("case"), "case", file);
  c.name = r.string("name");
  for (char ch : c.name)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) r.fail("name", "a control character in the case's name");
  const std::int64_t seed = r.integer_or("seed", 1);
  if (seed < 0) r.fail("seed", "must not be negative");
  c.seed = static_cast<std::uint64_t>(seed);
  c.gravity_m_s2 = r.at_most("gravity_m_s2", r.non_negative("gravity_m_s2", r.number_or("gravity_m_s2", 9.81)), 1000, "m/s2");
  r.finish();
}

// [time]: the time step as a fraction of the Rayleigh time, the duration, the frame interval.
void read_time(TableReader& top, Case& c) {
  const std::string& file = top.file();
  TableReader r(top.table("time"), "time", file);
  c.time.rayleigh_fraction =
      r.in_half_open_range("rayleigh_fraction", r.number_or("rayleigh_fraction", 0.4), 0, 1);
  c.time.duration_s = r.at_most("duration_s", r.non_negative("duration_s", r.number("duration_s")), max_time_s, "s");
  c.time.frame_interval_s =
      r.at_most("frame_interval_s", r.positive("frame_interval_s", r.number_or("frame_interval_s", 0.1)), max_time_s, "s");
  r.finish();
}

// [settling] (optional): how long the still drum may settle the inserted beads, and when they are settled.
void read_settling(TableReader& top, Case& c) {
  TableReader r = optional_section(top, "settling");
  c.settling.max_time_s = r.at_most("max_time_s", r.positive("max_time_s", r.number_or("max_time_s", 3.0)), max_time_s, "s");
  c.settling.kinetic_energy_per_bead_j =
      r.positive("kinetic_energy_per_bead_j", r.number_or("kinetic_energy_per_bead_j", 1e-9));
  c.settling.frame_interval_s =
      r.at_most("frame_interval_s", r.positive("frame_interval_s", r.number_or("frame_interval_s", 0.1)), max_time_s, "s");
  r.finish();
}

// [materials.NAME]: Table 2 per material (E derived from G and nu, as EDEM takes them). First:
// every other section refers to materials by name.
void read_materials(TableReader& top, Case& c) {
  const std::string& file = top.file();
  const toml::table& mats = top.table("materials");
  if (mats.size() > max_populations) top.fail("materials", std::to_string(mats.size()) + " materials; at most " + std::to_string(max_populations));
  for (const auto& [k, v] : mats) {
    const std::string name(k.str());
    const std::string path = "materials." + name;
    if (!v.is_table()) throw InputError(file + ": " + path + ": expected a table");
    TableReader r(*v.as_table(), path, file);
    Material m;
    m.name = name;
    check_name(name, file, path);
    // Physical bounds: from the lightest foams (1 kg/m3) to osmium; from soft gels (1e4 Pa) to diamond.
    m.density_kg_m3 = r.within("density_kg_m3", r.number("density_kg_m3"), 1, 1e5, "kg/m3");
    m.poisson_ratio = r.in_open_range("poisson_ratio", r.number("poisson_ratio"), 0, 0.5);
    m.shear_modulus_pa = r.within("shear_modulus_pa", r.number("shear_modulus_pa"), 1e4, 1e13, "Pa");
    m.youngs_modulus_pa = 2 * m.shear_modulus_pa * (1 + m.poisson_ratio);
    m.real_shear_modulus_pa = std::numeric_limits<double>::quiet_NaN(); // resolved in the cross-checks
    if (auto g = r.optional_number("real_shear_modulus_pa"))
      m.real_shear_modulus_pa = r.within("real_shear_modulus_pa", *g, 1e4, 1e13, "Pa");
    // Physical bounds: from aerogels (0.01 W/m K) to diamond (2 200); from the lowest heat
    // capacity of a solid (about 100 J/kg K) to hydrogen's 14 300.
    m.thermal_conductivity_w_mk =
        r.within("thermal_conductivity_w_mk", r.number("thermal_conductivity_w_mk"), 1e-3, 1e4, "W/m K");
    m.heat_capacity_j_kgk = std::numeric_limits<double>::quiet_NaN();
    if (auto cp = r.optional_number("heat_capacity_j_kgk")) m.heat_capacity_j_kgk = r.within("heat_capacity_j_kgk", *cp, 10, 1e5, "J/kg K");
    m.rolling_friction = r.at_most("rolling_friction", r.non_negative("rolling_friction", r.number("rolling_friction")), 10, "");
    m.restitution = r.in_half_open_range("restitution", r.number("restitution"), 0, 1);
    r.finish();
    c.materials.push_back(m);
  }
  if (c.materials.empty()) top.fail("materials", "no material defined");
}

// [[populations]]: Table 1, each a name, a material, a diameter and a count.
void read_populations(TableReader& top, Case& c) {
  const std::string& file = top.file();
  const toml::array& pops = top.array("populations");
  if (pops.empty()) top.fail("populations", "no population defined");
  if (pops.size() > max_populations)
    top.fail("populations", std::to_string(pops.size()) + " populations; at most " + std::to_string(max_populations) +
                                " (each pair of species has its own contact table)");
  std::set<std::string> names;
  for (std::size_t i = 0; i < pops.size(); ++i) {
    const std::string path = "populations[" + std::to_string(i) + "]";
    if (!pops[i].is_table()) throw InputError(file + ": " + path + ": expected a table");
    TableReader r(*pops[i].as_table(), path, file);
    Population p;
    p.name = r.string("name");
    if (p.name.empty()) r.fail("name", "must not be empty");
    check_name(p.name, file, path + ".name");
    if (!names.insert(p.name).second) r.fail("name", "duplicate population '" + p.name + "'");
    p.material = material_index(c.materials, r.string("material"), r, "material");
    p.diameter_m = r.at_most("diameter_m", r.positive("diameter_m", r.number("diameter_m")), 1, "m");
    const std::int64_t count = r.integer("count");
    if (count < 1 || count > 100'000'000) r.fail("count", "must be in 1..1e8 (got " + std::to_string(count) + ")");
    p.count = static_cast<std::size_t>(count);
    // A heat-only key: the beads' thermal properties another material's (the counterfactual).
    p.thermal_material = r.find("thermal_material") ? material_index(c.materials, r.string("thermal_material"), r, "thermal_material")
                                                    : p.material;
    r.finish();
    c.populations.push_back(p);
  }
}

// [drum]: the drum's size, speed and baffles (design.md, Drum).
void read_drum(TableReader& top, Case& c) {
  const std::string& file = top.file();
  TableReader r(top.table("drum"), "drum", file);
  Drum& d = c.drum;
  d.inner_radius_m = r.at_most("inner_diameter_m", r.positive("inner_diameter_m", r.number("inner_diameter_m")), 100, "m") / 2;
  d.depth_m = r.at_most("depth_m", r.positive("depth_m", r.number("depth_m")), 100, "m");
  d.speed_rad_s = rad_s_of_rpm(r.at_most("speed_rpm", r.non_negative("speed_rpm", r.number("speed_rpm")), 1e4, "rpm"));
  const std::int64_t baffles = r.integer("baffle_count");
  if (baffles < 0 || baffles > max_baffles) r.fail("baffle_count", "must be in 0.." + std::to_string(max_baffles));
  d.baffle_count = static_cast<int>(baffles);
  d.baffle_height_m = r.at_most("baffle_height_m", r.non_negative("baffle_height_m", r.number_or("baffle_height_m", 0.0)), 100, "m");
  d.baffle_thickness_m =
      r.at_most("baffle_thickness_m", r.non_negative("baffle_thickness_m", r.number_or("baffle_thickness_m", 0.002)), 100, "m");
  if (d.baffle_count > 0) {
    r.positive("baffle_height_m", d.baffle_height_m);
    r.positive("baffle_thickness_m", d.baffle_thickness_m);
    if (d.baffle_height_m >= d.inner_radius_m)
      r.fail("baffle_height_m", "must be smaller than the drum radius");
    // Each baffle must leave room beside it: together they take at most half the circumference.
    if (d.baffle_thickness_m * d.baffle_count >= 3.14159 * d.inner_radius_m)
      r.fail("baffle_thickness_m", "the baffles (" + fmt(d.baffle_thickness_m) + " m each) take more than half the drum's circumference");
  }
  d.bulk_packing_fraction = r.in_half_open_range(
      "bulk_packing_fraction", r.number_or("bulk_packing_fraction", 0.6), 0, 0.74);
  r.finish();
}

// [walls.PART]: each wall part's material and thermal condition (fixed temperature or adiabatic).
void read_walls(TableReader& top, Case& c) {
  const std::string& file = top.file();
  TableReader walls(top.table("walls"), "walls", file);
  for (const auto& part : wall_parts) {
    const std::string path = "walls." + std::string(part.name);
    if (part.value == WallPart::baffles && c.drum.baffle_count == 0 &&
        !walls.find(part.name)) {
      c.drum.walls[static_cast<std::size_t>(part.value)] = {0, WallThermal::adiabatic, 0};
      continue;
    }
    TableReader r(walls.table(part.name), path, file);
    WallSpec w;
    w.material = material_index(c.materials, r.string("material"), r, "material");
    w.thermal = r.model("thermal", wall_thermal_modes);
    const auto t = r.optional_number("temperature_c");
    if (w.thermal == WallThermal::fixed) {
      if (!t) r.fail("temperature_c", "missing key (needed for a fixed-temperature wall)");
      w.temperature_k = r.celsius("temperature_c", *t);
    } else {
      if (t) r.fail("temperature_c", "given for an adiabatic wall");
      w.temperature_k = std::numeric_limits<double>::quiet_NaN();
    }
    r.finish();
    c.drum.walls[static_cast<std::size_t>(part.value)] = w;
  }
  walls.finish();
}

// [[heat.variants]]: each a name and its overrides (set = ["KEY=VALUE", ...]), heat-only keys;
// resolved as cases of their own once the run's case is whole (resolve_heat_variants).
void read_heat_variants(TableReader& heat, Case& c) {
  const toml::array& list = heat.array("variants");
  // Each variant costs about a tenth of a run and its own series in every frame: a bound, as on
  // the populations, checked before any is read.
  if (list.size() > max_heat_variants)
    throw InputError(heat.file() + ": heat.variants: " + std::to_string(list.size()) + " variants (the case's and --variant's); at most " +
                     std::to_string(max_heat_variants));
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "heat.variants[" + std::to_string(i) + "]";
    if (!list[i].is_table()) throw InputError(heat.file() + ": " + path + ": expected a table");
    TableReader r(*list[i].as_table(), path, heat.file());
    HeatVariantSpec v;
    v.name = r.string("name");
    check_variant_name(v.name, heat.file() + ": " + path + ".name");
    if (!names.insert(v.name).second) r.fail("name", "the variant name '" + v.name + "' is used twice");
    const toml::array& set = r.array("set");
    if (set.empty()) r.fail("set", "no overrides: a variant sets at least one heat key");
    for (const auto& o : set) {
      if (!o.is_string()) r.fail("set", "expected strings \"KEY=VALUE\"");
      const std::string assignment = *o.value<std::string>();
      const std::string key = assignment.substr(0, assignment.find('='));
      if (assignment.find('=') == std::string::npos) r.fail("set", "'" + assignment + "' is not KEY=VALUE");
      if (!heat_only_key(key))
        r.fail("set", key + " is not a heat-only key (a variant shares the run's mechanics: it may set only " +
                          std::string(heat_only_keys_text()) + ")");
      v.overrides.push_back(assignment);
    }
    r.finish();
    c.heat.variants.push_back(std::move(v));
  }
}

// [heat]: the conductance law, the initial temperature, the softened-modulus correction, what a
// wall contributes to lambda_ij and R_ij.
void read_heat(TableReader& top, Case& c) {
  const std::string& file = top.file();
  TableReader r(top.table("heat"), "heat", file);
  c.heat.enabled = r.boolean_or("enabled", true);
  c.heat.conductance_model =
      r.model("conductance_model", conductance_models, std::optional{ConductanceModel::paper});
  c.heat.initial_temperature_k = r.celsius("initial_temperature_c", r.number("initial_temperature_c"));
  c.heat.softened_modulus_correction = r.boolean_or("softened_modulus_correction", false);
  c.heat.wall_conductivity = r.model("wall_conductivity", wall_conductivities, std::optional{WallConductivity::harmonic});
  c.heat.wall_radius = r.model("wall_radius", wall_radii, std::optional{WallRadius::plane});
  c.heat.thermal_identity = r.model("thermal_identity", thermal_identities, std::optional{ThermalIdentity::species});
  const std::int64_t seed = r.integer_or("thermal_identity_seed", 1);
  if (seed < 0) r.fail("thermal_identity_seed", "must be a whole number >= 0");
  c.heat.thermal_identity_seed = static_cast<std::uint64_t>(seed);
  if (c.heat.wall_radius != WallRadius::plane && c.heat.conductance_model == ConductanceModel::liggghts)
    throw InputError(file + ": heat.wall_radius: '" + std::string(name_of(wall_radii, c.heat.wall_radius)) +
                     "' applies to the paper's and EDEM's laws (R_ij, R*); the liggghts law takes the overlap circle on the wall's plane");
  if (r.find("variants")) read_heat_variants(r, c);
  r.finish();
}

// [contact] (optional): the attractive-force clip, the neighbour skin, the re-sort interval.
void read_contact(TableReader& top, Case& c) {
  TableReader r = optional_section(top, "contact");
  c.contact.clip_attractive_normal_force = r.boolean_or("clip_attractive_normal_force", false);
  c.contact.coulomb_limit = r.model("coulomb_limit", coulomb_limits, std::optional{CoulombLimit::total});
  double min_d = std::numeric_limits<double>::max();
  for (const auto& p : c.populations) min_d = std::min(min_d, p.diameter_m);
  double max_d = 0;
  for (const auto& p : c.populations) max_d = std::max(max_d, p.diameter_m);
  // A skin beyond the largest bead's diameter gains nothing and makes every list quadratic.
  c.contact.neighbor_skin_m = r.at_most("neighbor_skin_m", r.positive("neighbor_skin_m", r.number_or("neighbor_skin_m", 0.2 * min_d)),
                                        max_d, "m (the largest bead's diameter)");
  c.contact.sort_interval_steps = r.integer_or("sort_interval_steps", 1000);
  if (c.contact.sort_interval_steps < 0 || c.contact.sort_interval_steps > 1000000000)
    r.fail("sort_interval_steps", "must be between 0 (never) and 1e9 steps");
  r.finish();
}

// [log] (optional): how frames are stored and at what precision.
void read_log(TableReader& top, Case& c) {
  TableReader r = optional_section(top, "log");
  c.log.mode = r.model("mode", log_modes, std::optional{LogMode::quantized});
  c.log.position_precision_m = r.positive("position_precision_m", r.number_or("position_precision_m", 1e-6));
  c.log.temperature_precision_k =
      r.positive("temperature_precision_k", r.number_or("temperature_precision_k", 1e-3));
  for (auto [key, v] : {std::pair{"position_precision_m", c.log.position_precision_m},
                        std::pair{"temperature_precision_k", c.log.temperature_precision_k}})
    if (!is_power_of_ten(v) || v < 1e-9 || v > 1e-1)
      r.fail(key, "must be a power of ten between 1e-9 and 0.1 (got " + fmt(v) + ")");
  c.log.write_velocities = r.boolean_or("write_velocities", false);
  r.finish();
}

// [checkpoint] (optional): the checkpoint interval in simulated and in wall-clock time.
void read_checkpoint(TableReader& top, Case& c) {
  TableReader r = optional_section(top, "checkpoint");
  c.checkpoint.interval_s = r.at_most("interval_s", r.non_negative("interval_s", r.number_or("interval_s", 1.0)), max_time_s, "s");
  c.checkpoint.wall_interval_s =
      r.at_most("wall_interval_s", r.non_negative("wall_interval_s", r.number_or("wall_interval_s", 600.0)), max_time_s, "s");
  r.finish();
}

// [[interactions]]: Table 3 per material pair; every pair that can meet must be given.
void read_interactions(TableReader& top, Case& c) {
  const std::string& file = top.file();
  const std::size_t n = c.materials.size();
  std::vector<bool> given(n * n, false);
  c.pairs.assign(n * n, PairProperties{});
  const toml::array& inter = top.array("interactions");
  for (std::size_t i = 0; i < inter.size(); ++i) {
    const std::string path = "interactions[" + std::to_string(i) + "]";
    if (!inter[i].is_table()) throw InputError(file + ": " + path + ": expected a table");
    TableReader r(*inter[i].as_table(), path, file);
    const toml::array& names = r.array("materials");
    if (names.size() != 2 || !names[0].is_string() || !names[1].is_string())
      r.fail("materials", "expected two material names");
    const std::size_t a = material_index(c.materials, *names[0].value<std::string>(), r, "materials");
    const std::size_t b = material_index(c.materials, *names[1].value<std::string>(), r, "materials");
    if (given[a * n + b])
      r.fail("materials", "pair " + c.materials[a].name + "-" + c.materials[b].name + " given twice");
    PairProperties p;
    p.static_friction = r.non_negative("static_friction", r.number("static_friction"));
    p.rolling_friction = r.non_negative(
        "rolling_friction",
        r.number_or("rolling_friction",
                    0.5 * (c.materials[a].rolling_friction + c.materials[b].rolling_friction)));
    p.restitution = r.in_half_open_range(
        "restitution",
        r.number_or("restitution", 0.5 * (c.materials[a].restitution + c.materials[b].restitution)),
        0, 1);
    r.finish();
    c.pairs[a * n + b] = c.pairs[b * n + a] = p;
    given[a * n + b] = given[b * n + a] = true;
  }
  // Every pair that can meet must be given.
  std::set<std::size_t> bead_materials;
  for (const auto& p : c.populations) bead_materials.insert(p.material);
  std::set<std::size_t> wall_materials;
  for (const auto& part : wall_parts) {
    if (part.value == WallPart::baffles && c.drum.baffle_count == 0) continue;
    wall_materials.insert(c.drum.walls[static_cast<std::size_t>(part.value)].material);
  }
  auto need = [&](std::size_t a, std::size_t b) {
    if (!given[a * n + b])
      throw InputError(file + ": interactions: no entry for materials " + c.materials[a].name +
                       " and " + c.materials[b].name);
  };
  for (auto a : bead_materials) {
    for (auto b : bead_materials) need(a, b);
    for (auto w : wall_materials) need(a, w);
  }
}

// What no single section can check alone: the populations' materials against the heat settings,
// the beads against the drum, the schedule against the time step, the bed against the drum's volume.
void validate(const Case& c, const std::string& file) {
  for (std::size_t i = 0; i < c.populations.size(); ++i) {
    const auto& p = c.populations[i];
    const std::string path = "populations[" + std::to_string(i) + "]";
    if (c.heat.enabled && std::isnan(c.material_of(p).heat_capacity_j_kgk))
      throw InputError(file + ": materials." + c.material_of(p).name +
                       ".heat_capacity_j_kgk: missing key (needed: population '" + p.name +
                       "' is made of it and heat is enabled)");
    if (c.heat.enabled && p.thermal_material != p.material && std::isnan(c.thermal_material_of(p).heat_capacity_j_kgk))
      throw InputError(file + ": materials." + c.thermal_material_of(p).name +
                       ".heat_capacity_j_kgk: missing key (needed: population '" + p.name +
                       "' takes its thermal properties (thermal_material) and heat is enabled)");
    if (c.heat.softened_modulus_correction && p.thermal_material != p.material &&
        std::isnan(c.thermal_material_of(p).real_shear_modulus_pa))
      throw InputError(file + ": materials." + c.thermal_material_of(p).name +
                       ".real_shear_modulus_pa: missing key (needed: heat.softened_modulus_correction is on and population '" +
                       p.name + "' takes its thermal properties)");
    if (c.heat.softened_modulus_correction && std::isnan(c.material_of(p).real_shear_modulus_pa))
      throw InputError(file + ": materials." + c.material_of(p).name +
                       ".real_shear_modulus_pa: missing key (needed: heat.softened_modulus_correction is on and population '" +
                       p.name + "' is made of it)");
    if (p.diameter_m >= c.drum.depth_m ||
        p.diameter_m >= c.drum.inner_radius_m - (c.drum.baffle_count > 0 ? c.drum.baffle_height_m : 0.0))
      throw InputError(file + ": " + path + ".diameter_m: bead of " + fmt(p.diameter_m) +
                       " m does not fit between the drum's walls");
  }
  const DerivedCase d = derive(c);
  check_schedule(c, d, file);
  if (d.fill_fraction >= 0.95)
    throw InputError(file + ": populations: the beads cannot fit in the drum (bulk volume " +
                     fmt(d.fill_fraction * 100) + " % of the drum at packing " +
                     fmt(c.drum.bulk_packing_fraction) + ")");
}

// A material without a real modulus is taken as simulated at its real stiffness (walls: steel, glass).
void resolve_real_moduli(Case& c) {
  for (Material& m : c.materials) {
    if (std::isnan(m.real_shear_modulus_pa)) m.real_shear_modulus_pa = m.shear_modulus_pa;
    m.real_youngs_modulus_pa = 2 * m.real_shear_modulus_pa * (1 + m.poisson_ratio);
  }
}

std::string toml_text(const toml::table& root) {
  std::ostringstream s;
  s << toml::toml_formatter(root, toml::format_flags::none);
  return s.str() + "\n";
}

void resolve_heat_variants(const toml::table& root, Case& c);

// The schema: each section read by its own function, in this order (materials before whatever
// names them), unknown keys refused, then the case validated as a whole.
Case parse_case(toml::table& root, const std::string& file) {
  Case c;
  c.source_path = file;
  TableReader top(root, "", file);
  read_case_section(top, c);
  read_time(top, c);
  read_settling(top, c);
  read_materials(top, c);
  read_populations(top, c);
  read_drum(top, c);
  read_walls(top, c);
  read_heat(top, c);
  read_contact(top, c);
  read_log(top, c);
  read_checkpoint(top, c);
  read_interactions(top, c);
  top.finish();
  validate(c, file);
  resolve_real_moduli(c);
  c.effective_toml = toml_text(root);
  resolve_heat_variants(root, c);
  return c;
}

// Each heat variant as a case of its own: the run's with the variant's overrides applied and its
// variants left out, read and checked like any case (its problems named as the variant's).
void resolve_heat_variants(const toml::table& root, Case& c) {
  const std::string& file = c.source_path;
  if (!c.heat.variants.empty() && !c.heat.enabled)
    throw InputError(file + ": heat.variants: the run's heat is off (heat.enabled = false); variants ride on it");
  for (HeatVariantSpec& v : c.heat.variants) {
    toml::table own = root;
    own["heat"].as_table()->erase("variants");
    try {
      for (const auto& o : v.overrides) apply_override(own, o, file);
      v.case_text = parse_case(own, file).effective_toml;
    } catch (const InputError& e) {
      std::string why = e.what();
      if (why.rfind(file + ": ", 0) == 0) why = why.substr(file.size() + 2);
      throw InputError(file + ": heat.variants." + v.name + ": " + why);
    }
  }
}

// --variant NAME:KEY=VALUE,...: appended to the case's [[heat.variants]], so that the case text
// the log and checkpoints keep holds them (a resumed run has the same variants).
void add_variant_options(toml::table& root, const std::vector<std::string>& options, const std::string& origin) {
  for (const auto& o : options) {
    const HeatVariantSpec v = parse_variant_option(o);
    toml::table* heat = root["heat"].as_table();
    if (!heat) throw InputError(origin + ": --variant " + v.name + ": the case has no [heat] table");
    toml::node* list = heat->get("variants");
    if (!list) list = &heat->insert_or_assign("variants", toml::array{}).first->second;
    if (!list->is_array()) throw InputError(origin + ": heat.variants: expected an array of tables");
    toml::array set;
    for (const auto& a : v.overrides) set.push_back(a);
    toml::table t;
    t.insert("name", v.name);
    t.insert("set", std::move(set));
    list->as_array()->push_back(std::move(t));
  }
}

} // namespace

namespace {
// Steps and frames are whole numbers of time steps: every interval at least one step, and no run
// longer than max_steps (a typo such as 1e300 s, not a run anyone waits for); memory estimated from
// the bead count and refused up front when the machine cannot hold it.
void check_schedule(const Case& c, const DerivedCase& d, const std::string& file) {
  const double dt = d.time_step_s;
  auto at_least_a_step = [&](const char* key, double v) {
    if (v > 0 && v < dt)
      throw InputError(file + ": " + key + ": " + fmt(v) + " s is shorter than the time step " + fmt(dt) + " s");
  };
  at_least_a_step("time.frame_interval_s", c.time.frame_interval_s);
  at_least_a_step("settling.frame_interval_s", c.settling.frame_interval_s);
  at_least_a_step("checkpoint.interval_s", c.checkpoint.interval_s);
  for (const auto& [key, v] : {std::pair{"time.duration_s", c.time.duration_s}, std::pair{"settling.max_time_s", c.settling.max_time_s}})
    if (v / dt > max_steps)
      throw InputError(file + ": " + key + ": " + fmt(v) + " s is " + fmt(v / dt) + " steps of " + fmt(dt) +
                       " s, more than the " + fmt(max_steps) + " a run may take");
  const double bytes = estimated_bytes_per_bead(c) * static_cast<double>(d.bead_count);
  if (exceeds_memory(bytes))
    throw InputError(file + ": populations: " + std::to_string(d.bead_count) + " beads need about " + fmt(bytes / 1e9) +
                     " GB of memory; this machine has " + fmt(physical_memory_bytes() / 1e9) + " GB");
}
} // namespace

std::size_t Case::bead_count() const {
  std::size_t n = 0;
  for (const auto& p : populations) n += p.count;
  return n;
}

Case load_case_text(const std::string& text, const std::string& origin, const std::vector<std::string>& overrides,
                    const std::vector<std::string>& variant_options) {
  check_toml_shape(text, origin);
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream s;
    s << origin << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw InputError(s.str());
  }
  for (const auto& o : overrides) apply_override(root, o, origin);
  add_variant_options(root, variant_options, origin);
  return parse_case(root, origin);
}

namespace {
void flatten(const toml::node& node, const std::string& prefix, std::vector<std::string>& out) {
  if (const auto* t = node.as_table()) {
    for (const auto& [k, v] : *t) flatten(v, prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str()), out);
  } else if (const auto* a = node.as_array(); a && !a->empty() && a->front().is_table()) {
    for (std::size_t i = 0; i < a->size(); ++i) flatten(*a->get(i), prefix + "[" + std::to_string(i) + "]", out);
  } else {
    std::ostringstream s;
    node.visit([&](const auto& v) { s << toml::toml_formatter(v, toml::format_flags::none); });
    out.push_back(prefix + " = " + s.str());
  }
}
} // namespace

std::vector<std::string> flatten_case_values(const Case& c) {
  std::vector<std::string> out;
  flatten(toml::parse(c.effective_toml), "", out);
  return out;
}

Case load_case_file(const std::string& path, const std::vector<std::string>& overrides,
                    const std::vector<std::string>& variant_options) {
  // A regular file (a FIFO or device is refused unopened) of at most max_case_bytes.
  const std::string text = read_regular_file(path, "case file", max_case_bytes);
  if (text.find('\0') != std::string::npos) throw InputError(path + ": holds NUL bytes: not a TOML case file");
  return load_case_text(text, path, overrides, variant_options);
}

} // namespace tumble
