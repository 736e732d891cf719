#include "common_parse.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace tumble {

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::optional<long long> parse_integer(const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (*end != '\0') return std::nullopt;
  return v;
}

std::optional<double> parse_quantity(const std::string& text, const std::string& unit_kind) {
  const std::string t = trim(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || !std::isfinite(v)) return std::nullopt;
  const std::string unit = trim(std::string(end));
  if (unit_kind == "length") {
    if (unit.empty() || unit == "m") return v;
    if (unit == "mm") return v * 1e-3;
    if (unit == "cm") return v * 1e-2;
    if (unit == "um") return v * 1e-6;
    return std::nullopt;
  }
  if (unit_kind == "angle") {
    if (unit == "deg" || unit.empty()) return v * M_PI / 180;
    if (unit == "rad") return v;
    return std::nullopt;
  }
  if (unit_kind == "density") {
    if (unit.empty() || unit == "kg/m3") return v;
    return std::nullopt;
  }
  return unit.empty() ? std::optional<double>(v) : std::nullopt;
}

} // namespace tumble
