#pragma once
// A closed set of selectable models: an enum class plus one name table, used by the case loader,
// `--check` output and the log alike (style.md: one table for each set of selectable models).
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace tumble {

template <class Enum> struct NamedValue {
  Enum value;
  std::string_view name;
  std::string_view description;
};

template <class Enum, std::size_t N>
std::optional<Enum> value_of(const std::array<NamedValue<Enum>, N>& table, std::string_view name) {
  for (const auto& entry : table)
    if (entry.name == name) return entry.value;
  return std::nullopt;
}

template <class Enum, std::size_t N>
std::string_view name_of(const std::array<NamedValue<Enum>, N>& table, Enum value) {
  for (const auto& entry : table)
    if (entry.value == value) return entry.name;
  return "?";
}

template <class Enum, std::size_t N>
std::string names_of(const std::array<NamedValue<Enum>, N>& table) {
  std::string out;
  for (const auto& entry : table) {
    if (!out.empty()) out += ", ";
    out += entry.name;
  }
  return out;
}

} // namespace tumble
