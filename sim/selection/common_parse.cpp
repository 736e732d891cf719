#include "selection/common_parse.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "common/error.h"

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

std::vector<std::size_t> select_frames(const std::string& spec, const std::string& option, std::size_t frames,
                                       const std::string& log) {
  if (frames == 0) throw InputError(log + ": the log holds no frame");
  auto index = [&](const std::string& s) -> std::size_t {
    const auto v = parse_integer(s);
    if (!v || *v < 0) throw InputError(option + " " + spec + ": '" + s + "' is not a frame index");
    if (static_cast<std::size_t>(*v) >= frames)
      throw InputError(option + " " + spec + ": no frame " + s + " in " + log + " (frames 0.." + std::to_string(frames - 1) + ")");
    return static_cast<std::size_t>(*v);
  };
  std::vector<std::size_t> out;
  if (spec == "last") return {frames - 1};
  std::vector<std::string> parts;
  if (spec != "all") {
    std::size_t start = 0;
    while (true) {
      const auto c = spec.find(':', start);
      parts.push_back(spec.substr(start, c == std::string::npos ? std::string::npos : c - start));
      if (c == std::string::npos) break;
      start = c + 1;
    }
    if (parts.size() == 1) return {index(parts[0])};
    if (parts.size() > 3) throw InputError(option + " " + spec + ": expected N, last, all or FROM:TO[:STEP]");
  }
  const std::size_t a = parts.empty() || parts[0].empty() ? 0 : index(parts[0]);
  const std::size_t b = parts.size() < 2 || parts[1].empty() ? frames - 1 : index(parts[1]);
  std::size_t step = 1;
  if (parts.size() == 3) {
    const auto s = parse_integer(parts[2]);
    if (!s || *s < 1) throw InputError(option + " " + spec + ": the step must be a positive integer");
    step = static_cast<std::size_t>(*s);
  }
  if (b < a) throw InputError(option + " " + spec + ": the range is empty");
  for (std::size_t f = a; f <= b; f += step) out.push_back(f);
  return out;
}

std::string logged_case_value(const std::vector<std::string>& case_values, const std::string& key) {
  const std::string prefix = key + " = ";
  for (const auto& line : case_values)
    if (line.rfind(prefix, 0) == 0) {
      std::string v = trim(line.substr(prefix.size()));
      if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
      return v;
    }
  return "";
}

std::vector<std::size_t> select_frames_every(const std::string& spec, std::size_t every, std::size_t frames,
                                             const std::string& log) {
  if (every == 0) throw InputError("--every 0: must be at least 1");
  std::vector<std::size_t> out;
  const auto chosen = select_frames(spec, "--frames", frames, log);
  for (std::size_t k = 0; k < chosen.size(); k += every) out.push_back(chosen[k]);
  return out;
}

} // namespace tumble
