// The case's keys as one table (case/case_keys.h): their patterns, the --set paths that name them,
// their choices and the generated docs/case-keys.md.
#include "case/case_keys.h"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <vector>

#include <toml++/toml.h>

#include "common/named_table.h"
#include "log/log_types.h" // log_storage_modes, the log.mode key's values
#include "physics/models.h"

namespace tumble {

namespace {

std::vector<std::string> segments_of(const std::string& dotted) {
  std::vector<std::string> out;
  std::stringstream ss(dotted);
  for (std::string part; std::getline(ss, part, '.');)
    out.push_back(part);
  return out;
}

// The key named `name` in `parent` (nullptr: the top level).
const CaseKey* child_of(const CaseKey* parent, const std::string& name) {
  for (const CaseKey* k : case_keys::all)
    if (k->parent == parent && k->name == name)
      return k;
  return nullptr;
}

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// A key's bounds as the docs write them.
std::string bounds_of(const CaseKey& k) {
  const std::string hi = std::isfinite(k.hi) ? number_text(k.hi) : "";
  switch (k.check) {
  case KeyCheck::none:
    return "";
  case KeyCheck::positive:
    return hi.empty() ? "> 0" : "> 0, ≤ " + hi;
  case KeyCheck::non_negative:
    return hi.empty() ? "≥ 0" : "0 .. " + hi;
  case KeyCheck::within:
    return number_text(k.lo) + " .. " + hi;
  case KeyCheck::open_range:
    return "(" + number_text(k.lo) + ", " + hi + ")";
  case KeyCheck::half_open_range:
    return "(" + number_text(k.lo) + ", " + hi + "]";
  case KeyCheck::celsius:
    return "> −273.15, ≤ " + hi;
  case KeyCheck::power_of_ten:
    return "a power of ten, " + number_text(k.lo) + " .. " + hi;
  case KeyCheck::whole_range:
    return "whole, " + number_text(k.lo) + " .. " + hi;
  }
  return "";
}

const char* type_text(KeyType t) {
  switch (t) {
  case KeyType::table:
    return "table";
  case KeyType::named_tables:
    return "tables by name";
  case KeyType::table_array:
    return "array of tables";
  case KeyType::number:
    return "number";
  case KeyType::integer:
    return "integer";
  case KeyType::text:
    return "string";
  case KeyType::boolean:
    return "boolean";
  case KeyType::choice:
    return "string (a choice)";
  case KeyType::material:
    return "material name";
  case KeyType::materials_pair:
    return "two material names";
  case KeyType::strings:
    return "array of strings";
  }
  return "";
}

template <class Enum, std::size_t N>
std::string names_with_docs(const std::array<NamedValue<Enum>, N>& table) {
  std::string out;
  for (const auto& v : table)
    out += (out.empty() ? "" : "; ") +
           ("`" + std::string(v.name) + "`: " + std::string(v.description));
  return out;
}

} // namespace

std::string key_pattern(const CaseKey& k) {
  if (!k.parent)
    return std::string(k.name);
  const std::string up = key_pattern(*k.parent);
  switch (k.parent->type) {
  case KeyType::named_tables:
    return up + (k.parent == &case_keys::walls ? ".PART." : ".NAME.") + std::string(k.name);
  case KeyType::table_array:
    return up + "[]." + std::string(k.name);
  default:
    return up + "." + std::string(k.name);
  }
}

const CaseKey* find_case_key(const std::string& dotted) {
  const std::vector<std::string> parts = segments_of(dotted);
  const CaseKey* at = nullptr;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (at && (at->type == KeyType::named_tables || at->type == KeyType::table_array)) {
      if (at == &case_keys::walls && !value_of(wall_parts, parts[i]))
        return nullptr; // a wall part by name
      if (++i == parts.size())
        return nullptr; // an element, not a key
    }
    at = child_of(at, parts[i]);
    if (!at)
      return nullptr;
  }
  return at;
}

std::string choices_of(const CaseKey& k) {
  using namespace case_keys;
  if (&k == &wall_thermal)
    return names_with_docs(wall_thermal_modes);
  if (&k == &heat_conductance_model)
    return names_with_docs(conductance_models);
  if (&k == &heat_wall_conductivity)
    return names_with_docs(wall_conductivities);
  if (&k == &heat_wall_radius)
    return names_with_docs(wall_radii);
  if (&k == &heat_thermal_identity)
    return names_with_docs(thermal_identities);
  if (&k == &contact_coulomb_limit)
    return names_with_docs(coulomb_limits);
  if (&k == &log_mode)
    return names_with_docs(log_storage_modes);
  return "";
}

std::vector<std::string> defaults_taken(const std::string& toml_text) {
  const toml::table root = toml::parse(toml_text);
  std::vector<std::string> out;
  // Each instance of a section in the file: its table and its name in messages.
  const auto instances = [&](const CaseKey& section) {
    std::vector<std::pair<const toml::table*, std::string>> found;
    const toml::node* n = root.get(section.name);
    const std::string name(section.name);
    if (section.type == KeyType::table) {
      static const toml::table empty;
      found.emplace_back(n && n->is_table() ? n->as_table() : &empty,
                         name); // an absent optional section: all defaults
    } else if (section.type == KeyType::named_tables && n && n->is_table()) {
      for (const auto& [k, v] : *n->as_table())
        if (v.is_table())
          found.emplace_back(v.as_table(), name + "." + std::string(k.str()));
    } else if (section.type == KeyType::table_array && n && n->is_array()) {
      for (std::size_t i = 0; i < n->as_array()->size(); ++i)
        if (const auto* t = n->as_array()->get(i)->as_table())
          found.emplace_back(t, name + "[" + std::to_string(i) + "]");
    }
    return found;
  };
  for (const CaseKey* section : case_keys::all) {
    if (section->parent)
      continue;
    for (const auto& [table, where] : instances(*section))
      for (const CaseKey* k : case_keys::all)
        if (k->parent == section && !k->required() && k->default_text.front() != '(' &&
            k->type != KeyType::table_array && !table->get(k->name))
          out.push_back(where + "." + std::string(k->name) + " = " + std::string(k->default_text));
  }
  return out;
}

std::string case_keys_markdown() {
  std::ostringstream s;
  s << "# Case keys\n\n"
       "Every key of a case file (TOML), from the one table the loader reads "
       "(`sim/case/case_keys.h`);\n"
       "this page is that table as `tumble-sim --case-keys` prints it (a test regenerates it). A "
       "key\n"
       "without a default is required where its section is. Heat-only keys may be set by a heat\n"
       "variant (`[[heat.variants]]`, `--variant`): they touch the heat and nothing else. Each "
       "value is\n"
       "checked against its bounds when the case is read, and a bad one is refused in one line "
       "naming\n"
       "the file, the key and the reason.\n\n"
       "| key | type | unit | default | bounds | heat-only | what "
       "|\n|---|---|---|---|---|---|---|\n";
  for (const CaseKey* k : case_keys::all) {
    std::string doc(k->doc);
    if (k->type == KeyType::choice)
      doc += ": " + choices_of(*k);
    const std::string def = k->required() ? "required" : std::string(k->default_text);
    s << "| `" << key_pattern(*k) << "` | " << type_text(k->type) << " | " << k->unit << " | "
      << def << " | " << bounds_of(*k) << " | " << (k->heat_only ? "yes" : "") << " | " << doc
      << " |\n";
  }
  return s.str();
}

} // namespace tumble
