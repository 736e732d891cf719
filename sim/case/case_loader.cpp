// Case-file loader: TOML -> validated Case. Every key is read through its record in the key
// table (case/case_keys.h: its default and bounds) by a TableReader, which remembers what it was
// asked for, so unknown keys are caught with the nearest valid name.
// This file is long (about 970 lines) because it holds the whole case schema in one place: the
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

#include "case/case_keys.h"
#include "case/derived.h"
#include "case/heat_variants.h"
#include "case/toml_shape.h"
#include "common/error.h"
#include "common/machine.h"
#include "common/safe_files.h"

namespace tumble {
namespace {
namespace keys = case_keys;

// The most steps a run may take (the most any time key may hold is the key table's,
// max_case_time_s): beyond it a value is a typo, and step arithmetic would overflow.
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

// 1e-9 as "1e-9" (fmt's "1e-09" without the exponent's leading zero), for the bounds of a power of
// ten.
std::string exponent_text(double v) {
  std::ostringstream s;
  s << v;
  std::string t = s.str();
  for (const char* e : {"e-0", "e+0"})
    if (const auto at = t.find(e); at != std::string::npos)
      t.erase(at + 2, 1);
  return t;
}

bool is_power_of_ten(double v) {
  const double e = std::log10(v);
  return std::abs(e - std::round(e)) < 1e-9;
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

  // ---- a key through its record (case/case_keys.h): its default when absent, its bounds ----

  // A number: the value, or `derived` (a default the record describes, such as a mean of two
  // materials'), or the record's default, or a missing key; checked against the record's bounds
  // (a celsius key comes back in kelvin).
  double number(const CaseKey& k, std::optional<double> derived = std::nullopt) {
    const toml::node* n = find(k.name);
    if (n)
      return checked(k, as_number(k.name, *n));
    if (derived)
      return checked(k, *derived);
    if (k.has_default_value())
      return checked(k, k.default_value);
    return checked(k, as_number(k.name, require(k.name)));
  }
  // A number without a default that may be absent (what needs it says so): nullopt then.
  std::optional<double> optional_number(const CaseKey& k) {
    if (const auto v = optional_number(k.name))
      return checked(k, *v);
    return std::nullopt;
  }
  double checked(const CaseKey& k, double v) const {
    const std::string_view key = k.name;
    const char* unit = k.unit.data(); // string literals: NUL-terminated
    switch (k.check) {
    case KeyCheck::positive:
      positive(key, v);
      return std::isfinite(k.hi) ? at_most(key, v, k.hi, unit) : v;
    case KeyCheck::non_negative:
      non_negative(key, v);
      return std::isfinite(k.hi) ? at_most(key, v, k.hi, unit) : v;
    case KeyCheck::within:
      return within(key, v, k.lo, k.hi, unit);
    case KeyCheck::open_range:
      return in_open_range(key, v, k.lo, k.hi);
    case KeyCheck::half_open_range:
      return in_half_open_range(key, v, k.lo, k.hi);
    case KeyCheck::celsius:
      return celsius(key, v);
    case KeyCheck::power_of_ten:
      positive(key, v);
      if (!is_power_of_ten(v) || v < k.lo || v > k.hi)
        fail(key, "must be a power of ten between " + exponent_text(k.lo) + " and " + fmt(k.hi) +
                      " (got " + fmt(v) + ")");
      return v;
    default:
      return v;
    }
  }
  // An integer: the value or the record's default, in the record's range.
  std::int64_t integer(const CaseKey& k) {
    const std::int64_t v = find(k.name) || !k.has_default_value()
                               ? integer(k.name)
                               : static_cast<std::int64_t>(k.default_value);
    if (k.check == KeyCheck::whole_range &&
        !(static_cast<double>(v) >= k.lo && static_cast<double>(v) <= k.hi))
      fail(k.name,
           "must be in " + fmt(k.lo) + ".." + fmt(k.hi) + " (got " + std::to_string(v) + ")");
    return v;
  }
  std::string string(const CaseKey& k) { return string(k.name); }
  bool boolean(const CaseKey& k) { return boolean_or(k.name, k.default_text == "true"); }
  // A choice: the value, or the record's default by name, among the model table's names.
  template <class Enum, std::size_t N>
  Enum model(const CaseKey& k, const std::array<NamedValue<Enum>, N>& names) {
    return k.required() ? model(k.name, names)
                        : model(k.name, names, value_of(names, k.default_text));
  }
  const toml::table& table(const CaseKey& k) { return table(k.name); }
  const toml::table* optional_table(const CaseKey& k) { return optional_table(k.name); }
  const toml::array& array(const CaseKey& k) { return array(k.name); }
  const toml::node* find(const CaseKey& k) { return find(k.name); }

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

// ---- --set KEY=VALUE -------------------------------------------------------------------------

// A --set value as TOML (a number, a quoted string, true/false, an array) under the key "v"; a
// bare word is a string, but what reads as a number must be one (1e999 is not).
toml::table override_value(const std::string& assignment, const std::string& text) {
  toml::table holder;
  try {
    holder = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    char* end = nullptr;
    std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size())
      throw InputError("--set " + assignment + ": " + text + " is not a finite number");
    holder.insert_or_assign("v", text);
  }
  return holder;
}

void apply_override(toml::table& root, const std::string& assignment, const std::string& file) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected KEY=VALUE");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  check_toml_shape(key + " = " + text,
                   "--set " +
                       (assignment.size() > 80 ? assignment.substr(0, 80) + "..." : assignment));

  toml::table holder = override_value(assignment, text);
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
          if (auto* et = elem.as_table();
              et && et->get(keys::population_name.name) &&
              et->get(keys::population_name.name)->value_or(std::string{}) == part)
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
  if (find_case_key(key) == &keys::wall_thermal &&
      holder.get("v")->value_or(std::string{}) == "adiabatic")
    t->erase(keys::wall_temperature.name);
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

// A section's reader: its table, or for an optional one (case/case_keys.h) an empty table in which
// every key takes its default when the file has none.
TableReader section(TableReader& top, const CaseKey& k) {
  static const toml::table empty;
  const std::string name(k.name);
  if (k.required())
    return TableReader(top.table(k), name, top.file());
  const toml::table* t = top.optional_table(k);
  return TableReader(t ? *t : empty, name, top.file());
}

// [case]: name, seed, gravity.
void read_case_section(TableReader& top, Case& c) {
  TableReader r = section(top, keys::case_);
  c.name = r.string(keys::case_name);
  for (char ch : c.name)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
      r.fail(keys::case_name.name, "a control character in the case's name");
  c.seed = static_cast<std::uint64_t>(r.integer(keys::case_seed));
  c.gravity_m_s2 = r.number(keys::case_gravity);
  r.finish();
}

// [time]: the time step as a fraction of the Rayleigh time, the duration, the frame interval.
void read_time(TableReader& top, Case& c) {
  TableReader r = section(top, keys::time);
  c.time.rayleigh_fraction = r.number(keys::time_rayleigh_fraction);
  c.time.duration_s = r.number(keys::time_duration);
  c.time.frame_interval_s = r.number(keys::time_frame_interval);
  r.finish();
}

// [settling] (optional): how long the still drum may settle the inserted beads, and when they are settled.
void read_settling(TableReader& top, Case& c) {
  TableReader r = section(top, keys::settling);
  c.settling.max_time_s = r.number(keys::settling_max_time);
  c.settling.kinetic_energy_per_bead_j = r.number(keys::settling_kinetic_energy);
  c.settling.frame_interval_s = r.number(keys::settling_frame_interval);
  r.finish();
}

// [materials.NAME]: Table 2 per material (E derived from G and nu, as EDEM takes them). First:
// every other section refers to materials by name. The bounds (case/case_keys.h) are physical:
// from the lightest foams (1 kg/m3) to osmium, soft gels (1e4 Pa) to diamond, aerogels (0.01 W/m K)
// to diamond (2 200), the lowest heat capacity of a solid (about 100 J/kg K) to hydrogen's 14 300.
void read_materials(TableReader& top, Case& c) {
  const std::string& file = top.file();
  const toml::table& mats = top.table(keys::materials);
  if (mats.size() > max_populations)
    top.fail(keys::materials.name, std::to_string(mats.size()) + " materials; at most " +
                                       std::to_string(max_populations));
  for (const auto& [k, v] : mats) {
    const std::string name(k.str());
    const std::string path = std::string(keys::materials.name) + "." + name;
    if (!v.is_table()) throw InputError(file + ": " + path + ": expected a table");
    TableReader r(*v.as_table(), path, file);
    Material m;
    m.name = name;
    check_name(name, file, path);
    m.density_kg_m3 = r.number(keys::material_density);
    m.poisson_ratio = r.number(keys::material_poisson_ratio);
    m.shear_modulus_pa = r.number(keys::material_shear_modulus);
    m.youngs_modulus_pa = 2 * m.shear_modulus_pa * (1 + m.poisson_ratio);
    // Resolved in the cross-checks (resolve_real_moduli) when absent; likewise a heat capacity is
    // needed only by a bead material when heat is on (validate).
    m.real_shear_modulus_pa = r.optional_number(keys::material_real_shear_modulus)
                                  .value_or(std::numeric_limits<double>::quiet_NaN());
    m.thermal_conductivity_w_mk = r.number(keys::material_thermal_conductivity);
    m.heat_capacity_j_kgk = r.optional_number(keys::material_heat_capacity)
                                .value_or(std::numeric_limits<double>::quiet_NaN());
    m.rolling_friction = r.number(keys::material_rolling_friction);
    m.restitution = r.number(keys::material_restitution);
    r.finish();
    c.materials.push_back(m);
  }
  if (c.materials.empty())
    top.fail(keys::materials.name, "no material defined");
}

// [[populations]]: Table 1, each a name, a material, a diameter and a count.
void read_populations(TableReader& top, Case& c) {
  const std::string& file = top.file();
  const std::string_view key = keys::populations.name;
  const toml::array& pops = top.array(keys::populations);
  if (pops.empty())
    top.fail(key, "no population defined");
  if (pops.size() > max_populations)
    top.fail(key, std::to_string(pops.size()) + " populations; at most " +
                      std::to_string(max_populations) +
                      " (each pair of species has its own contact table)");
  std::set<std::string> names;
  for (std::size_t i = 0; i < pops.size(); ++i) {
    const std::string path = std::string(key) + "[" + std::to_string(i) + "]";
    if (!pops[i].is_table()) throw InputError(file + ": " + path + ": expected a table");
    TableReader r(*pops[i].as_table(), path, file);
    Population p;
    p.name = r.string(keys::population_name);
    if (p.name.empty())
      r.fail(keys::population_name.name, "must not be empty");
    check_name(p.name, file, r.key_path(keys::population_name.name));
    if (!names.insert(p.name).second)
      r.fail(keys::population_name.name, "duplicate population '" + p.name + "'");
    p.material = material_index(c.materials, r.string(keys::population_material), r,
                                keys::population_material.name);
    p.diameter_m = r.number(keys::population_diameter);
    p.count = static_cast<std::size_t>(r.integer(keys::population_count));
    // A heat-only key: the beads' thermal properties another material's (the counterfactual).
    const CaseKey& thermal = keys::population_thermal_material;
    p.thermal_material = r.find(thermal)
                             ? material_index(c.materials, r.string(thermal), r, thermal.name)
                             : p.material;
    r.finish();
    c.populations.push_back(p);
  }
}

// [drum]: the drum's size, speed and baffles (design.md, Drum).
void read_drum(TableReader& top, Case& c) {
  TableReader r = section(top, keys::drum);
  Drum& d = c.drum;
  d.inner_radius_m = r.number(keys::drum_inner_diameter) / 2;
  d.depth_m = r.number(keys::drum_depth);
  d.speed_rad_s = rad_s_of_rpm(r.number(keys::drum_speed));
  d.baffle_count = static_cast<int>(r.integer(keys::drum_baffle_count));
  d.baffle_height_m = r.number(keys::drum_baffle_height);
  d.baffle_thickness_m = r.number(keys::drum_baffle_thickness);
  if (d.baffle_count > 0) {
    const std::string_view height = keys::drum_baffle_height.name,
                           thickness = keys::drum_baffle_thickness.name;
    r.positive(height, d.baffle_height_m);
    r.positive(thickness, d.baffle_thickness_m);
    if (d.baffle_height_m >= d.inner_radius_m)
      r.fail(height, "must be smaller than the drum radius");
    // Each baffle must leave room beside it: together they take at most half the circumference.
    if (d.baffle_thickness_m * d.baffle_count >= 3.14159 * d.inner_radius_m)
      r.fail(thickness, "the baffles (" + fmt(d.baffle_thickness_m) +
                            " m each) take more than half the drum's circumference");
  }
  d.bulk_packing_fraction = r.number(keys::drum_bulk_packing);
  r.finish();
}

// [walls.PART]: each wall part's material and thermal condition (fixed temperature or adiabatic).
void read_walls(TableReader& top, Case& c) {
  const std::string& file = top.file();
  TableReader walls(top.table(keys::walls), std::string(keys::walls.name), file);
  for (const auto& part : wall_parts) {
    const std::string path = std::string(keys::walls.name) + "." + std::string(part.name);
    if (part.value == WallPart::baffles && c.drum.baffle_count == 0 && !walls.find(part.name)) {
      c.drum.walls[static_cast<std::size_t>(part.value)] = {0, WallThermal::adiabatic, 0};
      continue;
    }
    TableReader r(walls.table(part.name), path, file);
    WallSpec w;
    w.material =
        material_index(c.materials, r.string(keys::wall_material), r, keys::wall_material.name);
    w.thermal = r.model(keys::wall_thermal, wall_thermal_modes);
    const std::string_view temperature = keys::wall_temperature.name;
    const auto t = r.optional_number(temperature);
    if (w.thermal == WallThermal::fixed) {
      if (!t)
        r.fail(temperature, "missing key (needed for a fixed-temperature wall)");
      w.temperature_k = r.checked(keys::wall_temperature, *t);
    } else {
      if (t)
        r.fail(temperature, "given for an adiabatic wall");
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
  const toml::array& list = heat.array(keys::heat_variants);
  const std::string where = heat.key_path(keys::heat_variants.name);
  // Each variant costs about a tenth of a run and its own series in every frame: a bound, as on
  // the populations, checked before any is read.
  if (list.size() > max_heat_variants)
    throw InputError(heat.file() + ": " + where + ": " + std::to_string(list.size()) +
                     " variants (the case's and --variant's); at most " +
                     std::to_string(max_heat_variants));
  std::set<std::string> names;
  const std::string_view name_key = keys::heat_variant_name.name,
                         set_key = keys::heat_variant_set.name;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = where + "[" + std::to_string(i) + "]";
    if (!list[i].is_table()) throw InputError(heat.file() + ": " + path + ": expected a table");
    TableReader r(*list[i].as_table(), path, heat.file());
    HeatVariantSpec v;
    v.name = r.string(keys::heat_variant_name);
    check_variant_name(v.name, heat.file() + ": " + r.key_path(name_key));
    if (!names.insert(v.name).second)
      r.fail(name_key, "the variant name '" + v.name + "' is used twice");
    const toml::array& set = r.array(keys::heat_variant_set);
    if (set.empty())
      r.fail(set_key, "no overrides: a variant sets at least one heat key");
    for (const auto& o : set) {
      if (!o.is_string())
        r.fail(set_key, "expected strings \"KEY=VALUE\"");
      const std::string assignment = *o.value<std::string>();
      const std::string key = assignment.substr(0, assignment.find('='));
      if (assignment.find('=') == std::string::npos)
        r.fail(set_key, "'" + assignment + "' is not KEY=VALUE");
      if (!heat_only_key(key))
        r.fail(
            set_key,
            key +
                " is not a heat-only key (a variant shares the run's mechanics: it may set only " +
                heat_only_keys_text() + ")");
      v.overrides.push_back(assignment);
    }
    r.finish();
    c.heat.variants.push_back(std::move(v));
  }
}

// [heat]: the conductance law, the initial temperature, the softened-modulus correction, what a
// wall contributes to lambda_ij and R_ij, the thermal identities.
void read_heat(TableReader& top, Case& c) {
  const std::string& file = top.file();
  TableReader r = section(top, keys::heat);
  c.heat.enabled = r.boolean(keys::heat_enabled);
  c.heat.conductance_model = r.model(keys::heat_conductance_model, conductance_models);
  c.heat.initial_temperature_k = r.number(keys::heat_initial_temperature);
  c.heat.softened_modulus_correction = r.boolean(keys::heat_softened_modulus);
  c.heat.wall_conductivity = r.model(keys::heat_wall_conductivity, wall_conductivities);
  c.heat.wall_radius = r.model(keys::heat_wall_radius, wall_radii);
  c.heat.thermal_identity = r.model(keys::heat_thermal_identity, thermal_identities);
  c.heat.thermal_identity_seed =
      static_cast<std::uint64_t>(r.integer(keys::heat_thermal_identity_seed));
  if (c.heat.wall_radius != WallRadius::plane && c.heat.conductance_model == ConductanceModel::liggghts)
    throw InputError(file + ": " + key_pattern(keys::heat_wall_radius) + ": '" +
                     std::string(name_of(wall_radii, c.heat.wall_radius)) +
                     "' applies to the paper's and EDEM's laws (R_ij, R*); the liggghts law takes "
                     "the overlap circle on the wall's plane");
  if (r.find(keys::heat_variants))
    read_heat_variants(r, c);
  r.finish();
}

// [contact] (optional): the attractive-force clip, the neighbour skin, the re-sort interval.
void read_contact(TableReader& top, Case& c) {
  TableReader r = section(top, keys::contact);
  c.contact.clip_attractive_normal_force = r.boolean(keys::contact_clip);
  c.contact.coulomb_limit = r.model(keys::contact_coulomb_limit, coulomb_limits);
  double min_d = std::numeric_limits<double>::max();
  for (const auto& p : c.populations) min_d = std::min(min_d, p.diameter_m);
  double max_d = 0;
  for (const auto& p : c.populations) max_d = std::max(max_d, p.diameter_m);
  // A skin beyond the largest bead's diameter gains nothing and makes every list quadratic.
  c.contact.neighbor_skin_m = r.at_most(keys::contact_neighbor_skin.name,
                                        r.number(keys::contact_neighbor_skin, 0.2 * min_d), max_d,
                                        "m (the largest bead's diameter)");
  c.contact.sort_interval_steps = r.integer(keys::contact_sort_interval);
  r.finish();
}

// [log] (optional): how frames are stored and at what precision.
void read_log(TableReader& top, Case& c) {
  TableReader r = section(top, keys::log);
  c.log.mode = r.model(keys::log_mode, log_modes);
  c.log.position_precision_m = r.number(keys::log_position_precision);
  c.log.temperature_precision_k = r.number(keys::log_temperature_precision);
  c.log.write_velocities = r.boolean(keys::log_write_velocities);
  r.finish();
}

// [checkpoint] (optional): the checkpoint interval in simulated and in wall-clock time.
void read_checkpoint(TableReader& top, Case& c) {
  TableReader r = section(top, keys::checkpoint);
  c.checkpoint.interval_s = r.number(keys::checkpoint_interval);
  c.checkpoint.wall_interval_s = r.number(keys::checkpoint_wall_interval);
  r.finish();
}

// [[interactions]]: Table 3 per material pair; every pair that can meet must be given.
void read_interactions(TableReader& top, Case& c) {
  const std::string& file = top.file();
  const std::size_t n = c.materials.size();
  std::vector<bool> given(n * n, false);
  c.pairs.assign(n * n, PairProperties{});
  const toml::array& inter = top.array(keys::interactions);
  const std::string_view pair_key = keys::interaction_materials.name;
  for (std::size_t i = 0; i < inter.size(); ++i) {
    const std::string path = std::string(keys::interactions.name) + "[" + std::to_string(i) + "]";
    if (!inter[i].is_table()) throw InputError(file + ": " + path + ": expected a table");
    TableReader r(*inter[i].as_table(), path, file);
    const toml::array& names = r.array(keys::interaction_materials);
    if (names.size() != 2 || !names[0].is_string() || !names[1].is_string())
      r.fail(pair_key, "expected two material names");
    const std::size_t a = material_index(c.materials, *names[0].value<std::string>(), r, pair_key);
    const std::size_t b = material_index(c.materials, *names[1].value<std::string>(), r, pair_key);
    if (given[a * n + b])
      r.fail(pair_key, "pair " + c.materials[a].name + "-" + c.materials[b].name + " given twice");
    PairProperties p;
    p.static_friction = r.number(keys::interaction_static_friction);
    p.rolling_friction =
        r.number(keys::interaction_rolling_friction,
                 0.5 * (c.materials[a].rolling_friction + c.materials[b].rolling_friction));
    p.restitution = r.number(keys::interaction_restitution,
                             0.5 * (c.materials[a].restitution + c.materials[b].restitution));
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
// the beads against the drum, the schedule against the time step, the bed against the drum's
// volume. A material's key as a message names it: "materials.CA.heat_capacity_j_kgk".
std::string material_key(const Material& m, const CaseKey& k) {
  return std::string(keys::materials.name) + "." + m.name + "." + std::string(k.name);
}

void validate(const Case& c, const std::string& file) {
  const std::string softened = key_pattern(keys::heat_softened_modulus);
  for (std::size_t i = 0; i < c.populations.size(); ++i) {
    const auto& p = c.populations[i];
    const std::string path = std::string(keys::populations.name) + "[" + std::to_string(i) + "]";
    if (c.heat.enabled && std::isnan(c.material_of(p).heat_capacity_j_kgk))
      throw InputError(file + ": " + material_key(c.material_of(p), keys::material_heat_capacity) +
                       ": missing key (needed: population '" + p.name +
                       "' is made of it and heat is enabled)");
    if (c.heat.enabled && p.thermal_material != p.material && std::isnan(c.thermal_material_of(p).heat_capacity_j_kgk))
      throw InputError(
          file + ": " + material_key(c.thermal_material_of(p), keys::material_heat_capacity) +
          ": missing key (needed: population '" + p.name + "' takes its thermal properties (" +
          std::string(keys::population_thermal_material.name) + ") and heat is enabled)");
    if (c.heat.softened_modulus_correction && p.thermal_material != p.material &&
        std::isnan(c.thermal_material_of(p).real_shear_modulus_pa))
      throw InputError(file + ": " +
                       material_key(c.thermal_material_of(p), keys::material_real_shear_modulus) +
                       ": missing key (needed: " + softened + " is on and population '" + p.name +
                       "' takes its thermal properties)");
    if (c.heat.softened_modulus_correction && std::isnan(c.material_of(p).real_shear_modulus_pa))
      throw InputError(file + ": " +
                       material_key(c.material_of(p), keys::material_real_shear_modulus) +
                       ": missing key (needed: " + softened + " is on and population '" + p.name +
                       "' is made of it)");
    if (p.diameter_m >= c.drum.depth_m ||
        p.diameter_m >= c.drum.inner_radius_m - (c.drum.baffle_count > 0 ? c.drum.baffle_height_m : 0.0))
      throw InputError(file + ": " + path + "." + std::string(keys::population_diameter.name) +
                       ": bead of " + fmt(p.diameter_m) +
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
    throw InputError(file + ": " + key_pattern(keys::heat_variants) + ": the run's heat is off (" +
                     key_pattern(keys::heat_enabled) + " = false); variants ride on it");
  for (HeatVariantSpec& v : c.heat.variants) {
    toml::table own = root;
    own[keys::heat.name].as_table()->erase(keys::heat_variants.name);
    try {
      for (const auto& o : v.overrides) apply_override(own, o, file);
      v.case_text = parse_case(own, file).effective_toml;
    } catch (const InputError& e) {
      std::string why = e.what();
      if (why.rfind(file + ": ", 0) == 0) why = why.substr(file.size() + 2);
      throw InputError(file + ": " + key_pattern(keys::heat_variants) + "." + v.name + ": " + why);
    }
  }
}

// --variant NAME:KEY=VALUE,...: appended to the case's [[heat.variants]], so that the case text
// the log and checkpoints keep holds them (a resumed run has the same variants).
void add_variant_options(toml::table& root, const std::vector<std::string>& options, const std::string& origin) {
  for (const auto& o : options) {
    const HeatVariantSpec v = parse_variant_option(o);
    toml::table* heat = root[keys::heat.name].as_table();
    if (!heat)
      throw InputError(origin + ": --variant " + v.name + ": the case has no [" +
                       std::string(keys::heat.name) + "] table");
    toml::node* list = heat->get(keys::heat_variants.name);
    if (!list)
      list = &heat->insert_or_assign(keys::heat_variants.name, toml::array{}).first->second;
    if (!list->is_array())
      throw InputError(origin + ": " + key_pattern(keys::heat_variants) +
                       ": expected an array of tables");
    toml::array set;
    for (const auto& a : v.overrides) set.push_back(a);
    toml::table t;
    t.insert(keys::heat_variant_name.name, v.name);
    t.insert(keys::heat_variant_set.name, std::move(set));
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
  auto at_least_a_step = [&](const CaseKey& key, double v) {
    if (v > 0 && v < dt)
      throw InputError(file + ": " + key_pattern(key) + ": " + fmt(v) +
                       " s is shorter than the time step " + fmt(dt) + " s");
  };
  at_least_a_step(keys::time_frame_interval, c.time.frame_interval_s);
  at_least_a_step(keys::settling_frame_interval, c.settling.frame_interval_s);
  at_least_a_step(keys::checkpoint_interval, c.checkpoint.interval_s);
  for (const auto& [key, v] : {std::pair{&keys::time_duration, c.time.duration_s},
                               std::pair{&keys::settling_max_time, c.settling.max_time_s}})
    if (v / dt > max_steps)
      throw InputError(file + ": " + key_pattern(*key) + ": " + fmt(v) + " s is " + fmt(v / dt) +
                       " steps of " + fmt(dt) + " s, more than the " + fmt(max_steps) +
                       " a run may take");
  const double bytes = estimated_bytes_per_bead(c) * static_cast<double>(d.bead_count);
  if (exceeds_memory(bytes))
    throw InputError(file + ": " + std::string(keys::populations.name) + ": " +
                     std::to_string(d.bead_count) + " beads need about " + fmt(bytes / 1e9) +
                     " GB of memory; this machine has " + fmt(physical_memory_bytes() / 1e9) +
                     " GB");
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
