#include "case/heat_variants.h"

#include <array>
#include <sstream>
#include <string_view>

#include "case/case_keys.h"
#include "common/error.h"

namespace tumble {

// The key table says which keys touch only the heat (case/case_keys.h, heat_only).
bool heat_only_key(const std::string& key) {
  const CaseKey* k = find_case_key(key);
  return k && k->heat_only;
}

std::string heat_only_keys_text() {
  std::string out;
  for (const CaseKey* k : case_keys::all)
    if (k->heat_only)
      out += (out.empty() ? "" : ", ") + key_pattern(*k);
  return out;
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
