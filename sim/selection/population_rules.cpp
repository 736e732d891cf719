#include "selection/population_rules.h"

#include <sstream>

#include "common/error.h"
#include "selection/common_parse.h"

namespace tumble {
namespace {

struct Condition {
  std::string field, op, value;
};

Condition parse_condition(const std::string& text, const std::string& option) {
  static const char* ops[] = {"<=", ">=", "!=", "<", ">", "="};
  for (const char* op : ops) {
    const auto at = text.find(op);
    if (at != std::string::npos && at > 0) {
      Condition c{trim(text.substr(0, at)), op, trim(text.substr(at + std::string(op).size()))};
      if (c.value.empty()) break;
      return c;
    }
  }
  throw InputError("--population " + option + ": '" + text + "' is not FIELD OP VALUE (e.g. diameter<2.5mm)");
}

bool compare(double a, const std::string& op, double b) {
  if (op == "<") return a < b;
  if (op == "<=") return a <= b;
  if (op == ">") return a > b;
  if (op == ">=") return a >= b;
  if (op == "=") return a == b;
  return a != b;
}

// What one rule's conditions need to know: the log, its path, whether a name may be absent.
struct RuleContext {
  const LogHeader& h;
  const std::string& rule;
  const std::string& log_path;
  bool allow_empty;
};

// diameter, radius, density OP VALUE: lengths from float logs compare with a relative tolerance
// of 1e-9 on equality.
void apply_quantity(const Condition& c, const RuleContext& r, std::vector<char>& member) {
  const auto v = parse_quantity(c.value, c.field == "density" ? "density" : "length");
  if (!v)
    throw InputError("--population " + r.rule + ": '" + c.value + "' is not a " +
                     (c.field == "density" ? "density (kg/m3)" : "length (e.g. 2.5mm)"));
  for (std::size_t i = 0; i < member.size(); ++i) {
    const double x = c.field == "diameter" ? 2 * r.h.radius_m[i]
                   : c.field == "radius"   ? r.h.radius_m[i]
                                           : r.h.species[static_cast<std::size_t>(r.h.species_of[i])].density_kg_m3;
    const bool hit = (c.op == "=" || c.op == "!=") ? ((std::abs(x - *v) <= 1e-9 * std::abs(*v)) == (c.op == "=")) : compare(x, c.op, *v);
    if (!hit) member[i] = 0;
  }
}

// material, species = or != NAME[|NAME...].
void apply_names(const Condition& c, const RuleContext& r, std::vector<char>& member) {
  if (c.op != "=" && c.op != "!=") throw InputError("--population " + r.rule + ": " + c.field + " takes = or !=");
  std::vector<std::string> names;
  std::stringstream vs(c.value);
  for (std::string name; std::getline(vs, name, '|');) names.push_back(trim(name));
  for (const auto& name : names) {
    bool known = false;
    for (const auto& sp : r.h.species) known |= (c.field == "species" ? sp.name : sp.material) == name;
    if (!known && !r.allow_empty) throw InputError("--population " + r.rule + ": no " + c.field + " '" + name + "' in " + r.log_path);
  }
  for (std::size_t i = 0; i < member.size(); ++i) {
    const auto& sp = r.h.species[static_cast<std::size_t>(r.h.species_of[i])];
    bool in = false;
    for (const auto& name : names) in |= (c.field == "species" ? sp.name : sp.material) == name;
    if (in != (c.op == "=")) member[i] = 0;
  }
}

// id OP N, or id=A..B.
void apply_id(const Condition& c, const RuleContext& r, std::vector<char>& member) {
  const auto dots = c.value.find("..");
  long long lo, hi;
  if (dots != std::string::npos) {
    const auto a = parse_integer(c.value.substr(0, dots)), b = parse_integer(c.value.substr(dots + 2));
    if (!a || !b || *b < *a || c.op != "=") throw InputError("--population " + r.rule + ": id=A..B needs integers A <= B");
    lo = *a, hi = *b;
  } else {
    const auto a = parse_integer(c.value);
    if (!a) throw InputError("--population " + r.rule + ": '" + c.value + "' is not a bead index");
    lo = hi = *a;
  }
  for (std::size_t i = 0; i < member.size(); ++i) {
    const long long id = static_cast<long long>(i);
    const bool hit = dots != std::string::npos ? (id >= lo && id <= hi) : compare(static_cast<double>(id), c.op, static_cast<double>(lo));
    if (!hit) member[i] = 0;
  }
}

// One population per species (of this log, or the names given): the default split.
std::vector<PopulationSelection> species_populations(const LogHeader& h, bool allow_empty, const std::vector<std::string>& species_names) {
  const std::size_t n = h.radius_m.size();
  std::vector<PopulationSelection> out;
  std::vector<std::string> names = species_names;
  if (names.empty())
    for (const auto& sp : h.species) names.push_back(sp.name);
  for (const auto& name : names) {
    PopulationSelection p{name, "species = " + name, std::vector<char>(n, 0), 0};
    for (std::size_t i = 0; i < n; ++i)
      if (h.species[static_cast<std::size_t>(h.species_of[i])].name == name) p.member[i] = 1, ++p.count;
    if (p.count > 0 || allow_empty) out.push_back(std::move(p));
  }
  return out;
}

// NAME=COND[&COND...]: its name and rule checked, then each condition narrows the members.
PopulationSelection population_of_rule(const std::string& rule, const LogHeader& h, const std::string& log_path, bool allow_empty,
                                       const std::vector<PopulationSelection>& earlier) {
  const auto eq = rule.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--population " + rule + ": expected NAME=RULE (e.g. small=diameter<2.5mm)");
  PopulationSelection p;
  p.name = trim(rule.substr(0, eq));
  p.rule = trim(rule.substr(eq + 1));
  if (p.rule.empty()) throw InputError("--population " + rule + ": the rule is empty (e.g. small=diameter<2.5mm)");
  if (p.rule.front() == '&' || p.rule.back() == '&' || p.rule.find("&&") != std::string::npos)
    throw InputError("--population " + rule + ": a condition between the '&'s is missing");
  for (char ch : p.name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'))
      throw InputError("--population " + rule + ": the name may hold letters, digits, '_' and '-' only");
  for (const auto& q : earlier)
    if (q.name == p.name) throw InputError("--population " + rule + ": population '" + p.name + "' given twice");
  std::vector<Condition> conds;
  std::stringstream ss(p.rule);
  for (std::string part; std::getline(ss, part, '&');) conds.push_back(parse_condition(trim(part), rule));
  p.member.assign(h.radius_m.size(), 1);
  const RuleContext context{h, rule, log_path, allow_empty};
  for (const auto& c : conds) {
    if (c.field == "diameter" || c.field == "radius" || c.field == "density") apply_quantity(c, context, p.member);
    else if (c.field == "material" || c.field == "species") apply_names(c, context, p.member);
    else if (c.field == "id") apply_id(c, context, p.member);
    else throw InputError("--population " + rule + ": unknown field '" + c.field + "' (diameter, radius, density, material, species, id)");
  }
  for (char m : p.member) p.count += m != 0;
  if (p.count == 0 && !allow_empty) throw InputError("--population " + rule + ": selects no beads in " + log_path);
  return p;
}

} // namespace

std::vector<PopulationSelection> select_populations(const std::vector<std::string>& rules, const LogHeader& h,
                                                    const std::string& log_path, bool allow_empty,
                                                    const std::vector<std::string>& species_names) {
  // Each population holds a flag per bead and sums per cell: 64 of them are plenty.
  constexpr std::size_t max_populations = 64;
  if (rules.size() > max_populations)
    throw InputError("--population: " + std::to_string(rules.size()) + " populations given; at most " + std::to_string(max_populations));
  if (rules.empty() && h.species.size() > max_populations)
    throw InputError(log_path + ": " + std::to_string(h.species.size()) + " species, more than the " + std::to_string(max_populations) +
                     " populations an analysis takes; give --population rules");
  if (rules.empty()) return species_populations(h, allow_empty, species_names);
  std::vector<PopulationSelection> out;
  for (const auto& rule : rules) out.push_back(population_of_rule(rule, h, log_path, allow_empty, out));
  return out;
}

bool is_partition(const std::vector<PopulationSelection>& pops, std::size_t beads) {
  for (std::size_t i = 0; i < beads; ++i) {
    int k = 0;
    for (const auto& p : pops) k += p.member[i] != 0;
    if (k != 1) return false;
  }
  return true;
}

} // namespace tumble
