#pragma once
// Small parsers shared by the analysis options: numbers with units, ranges.
#include <optional>
#include <cstddef>
#include <string>
#include <vector>

namespace tumble {

// "3", "2.5mm", "0.01 m", "300um", "30deg": a length in metres (unit_kind "length"), an angle in
// radians ("angle"), or a plain number ("none"). nullopt when it does not parse.
std::optional<double> parse_quantity(const std::string& text, const std::string& unit_kind);
std::optional<long long> parse_integer(const std::string& text);
std::string trim(const std::string& s);

// A value of the case a log was run with, from its flattened "KEY = VALUE" lines (quotes around a
// string removed), or "" when the log does not hold the key.
std::string logged_case_value(const std::vector<std::string>& case_values, const std::string& key);

// Frame indices chosen by "N", "last", "all" or "FROM:TO[:STEP]" (inclusive; FROM or TO may be
// left out) among `frames`; InputError naming `option` (e.g. "--frames") and the log otherwise.
std::vector<std::size_t> select_frames(const std::string& spec, const std::string& option, std::size_t frames,
                                       const std::string& log);
// The same, then every `every`th of them (--frames with --every); every 0 is an InputError.
std::vector<std::size_t> select_frames_every(const std::string& spec, std::size_t every, std::size_t frames,
                                             const std::string& log);

} // namespace tumble
