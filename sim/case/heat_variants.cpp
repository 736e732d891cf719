#include "case/heat_variants.h"

#include <array>
#include <sstream>
#include <string_view>

#include "common/error.h"

namespace tumble {

namespace {
bool one_of(std::string_view s, std::initializer_list<std::string_view> names) {
  for (std::string_view n : names)
    if (s == n) return true;
  return false;
}
std::vector<std::string> segments(const std::string& key) {
  std::vector<std::string> out;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) out.push_back(part);
  return out;
}
} // namespace

bool heat_only_key(const std::string& key) {
  const std::vector<std::string> k = segments(key);
  if (k.size() == 2 && k[0] == "heat")
    return one_of(k[1], {"conductance_model", "softened_modulus_correction", "initial_temperature_c", "wall_conductivity",
                         "wall_radius", "thermal_identity", "thermal_identity_seed"});
  if (k.size() == 3 && k[0] == "populations") return k[2] == "thermal_material";
  if (k.size() == 3 && k[0] == "walls")
    return one_of(k[1], {"cylinder", "baffles", "front", "rear"}) && one_of(k[2], {"thermal", "temperature_c"});
  if (k.size() == 3 && k[0] == "materials")
    return one_of(k[2], {"thermal_conductivity_w_mk", "heat_capacity_j_kgk", "real_shear_modulus_pa"});
  return false;
}

const char* heat_only_keys_text() {
  return "heat.conductance_model, heat.softened_modulus_correction, heat.initial_temperature_c, heat.wall_conductivity, "
         "heat.wall_radius, heat.thermal_identity, heat.thermal_identity_seed, populations.NAME.thermal_material, "
         "walls.PART.thermal, walls.PART.temperature_c, materials.NAME.thermal_conductivity_w_mk, "
         "materials.NAME.heat_capacity_j_kgk, materials.NAME.real_shear_modulus_pa";
}

void check_variant_name(const std::string& name, const std::string& where) {
  if (name.empty()) throw InputError(where + ": an empty variant name");
  if (name.size() > 40) throw InputError(where + ": a variant name longer than 40 characters");
  if (name.front() == '.') throw InputError(where + ": a variant name may not start with '.'");
  if (name == "all") throw InputError(where + ": 'all' cannot name a variant (tumble-analyze --heat-variant all means every one)");
  for (char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' || ch == '_' || ch == '.';
    if (!ok)
      throw InputError(where + ": the variant name '" + name + "' may hold only letters, digits, '-', '_' and '.' (it names log series, CSV columns and files)");
  }
}

HeatVariantSpec parse_variant_option(const std::string& text) {
  const std::string where = "--variant " + (text.size() > 80 ? text.substr(0, 80) + "..." : text);
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw InputError(where + ": expected NAME:KEY=VALUE[,KEY=VALUE...]");
  HeatVariantSpec v;
  v.name = text.substr(0, colon);
  check_variant_name(v.name, where);
  std::stringstream ss(text.substr(colon + 1));
  for (std::string assignment; std::getline(ss, assignment, ',');) {
    if (assignment.find('=') == std::string::npos || assignment.front() == '=')
      throw InputError(where + ": '" + assignment + "' is not KEY=VALUE");
    v.overrides.push_back(assignment);
  }
  if (v.overrides.empty()) throw InputError(where + ": no KEY=VALUE after the name");
  return v;
}

} // namespace tumble
