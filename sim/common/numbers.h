#pragma once
// One number parser for command lines (the case loader has TOML's own): the whole text a finite
// number, within a stated range, or one short line naming the option and the reason.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/error.h"

namespace tumble {

inline std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

inline double parse_number(const std::string& text, const std::string& option, double lo, double hi) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = text.empty() ? NAN : std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || std::isspace(static_cast<unsigned char>(text[0])))
    throw InputError(option + " " + text + ": expected a number");
  if (!std::isfinite(v) || errno == ERANGE) throw InputError(option + " " + text + ": expected a finite number");
  if (v < lo || v > hi)
    throw InputError(option + " " + text + ": must lie in " + short_number(lo) + ".." + short_number(hi));
  return v;
}

inline std::int64_t parse_integer(const std::string& text, const std::string& option, std::int64_t lo, std::int64_t hi) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long v = text.empty() ? 0 : std::strtoll(begin, &end, 10);
  if (text.empty() || end != begin + text.size() || std::isspace(static_cast<unsigned char>(text[0])))
    throw InputError(option + " " + text + ": expected a whole number");
  if (errno == ERANGE || v < lo || v > hi)
    throw InputError(option + " " + text + ": must lie in " + std::to_string(lo) + ".." + std::to_string(hi));
  return v;
}

} // namespace tumble
