#include "pipeline/heat_variant_tables.h"

#include <array>
#include <sstream>
#include <string_view>

#include "common/error.h"

namespace tumble {

LogReader open_for_heat(const std::string& path, const std::string& channel) {
  LogReader log(path);
  if (!channel.empty()) log.select_heat_variant(channel);
  return log;
}

std::vector<std::string> heat_channels_of(const std::vector<std::string>& logs, const std::string& option) {
  if (option != "all") return {option};
  std::vector<std::string> channels{""}, first;
  for (std::size_t k = 0; k < logs.size(); ++k) {
    const LogReader log(logs[k]);
    std::vector<std::string> names;
    for (const HeatVariantInfo& v : log.header().heat_variants) names.push_back(v.name);
    if (k == 0) first = names;
    else if (names != first)
      throw InputError("--heat-variant all: " + logs[k] + " has other heat variants than " + logs[0] + "; analyse them apart");
  }
  if (first.empty()) throw InputError("--heat-variant all: " + logs.front() + " has no heat variants");
  channels.insert(channels.end(), first.begin(), first.end());
  return channels;
}

bool mechanical_column(const std::string& name) {
  static constexpr std::array<std::string_view, 21> exact{
      "log", "frame", "time_s", "beads", "cells_used", "beads_per_cell_mean", "beads_per_cell_min", "first_frame", "last_frame",
      "from_s", "to_s", "r_from_m", "r_to_m", "beads_per_frame", "cell", "shape", "a0", "a1", "b0", "b1", "beads_counted"};
  static constexpr std::array<std::string_view, 8> prefixes{"count_", "fraction_", "msi_", "t_w_", "n_w_", "\"count_", "counted_", "\"counted_"};
  for (std::string_view e : exact)
    if (name == e) return true;
  for (std::string_view p : prefixes)
    if (name.rfind(p, 0) == 0) return true;
  return false;
}

namespace {

// One CSV line's fields (RFC 4180: a quoted field may hold commas and doubled quotes), as written.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char ch : line) {
    if (ch == '"') quoted = !quoted;
    if (ch == ',' && !quoted) out.emplace_back();
    else out.back() += ch;
  }
  return out;
}

// A table: its comment lines, then its rows of fields (the first the column names).
struct Table {
  std::vector<std::string> comments;
  std::vector<std::vector<std::string>> rows;
};
Table parse(const std::string& text) {
  Table t;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind('#', 0) == 0) t.comments.push_back(line);
    else if (!line.empty()) t.rows.push_back(csv_fields(line));
  }
  return t;
}

// A column name with the variant's name after it (inside the quotes of a quoted one).
std::string suffixed(const std::string& column, const std::string& variant) {
  if (column.size() >= 2 && column.front() == '"') return column.substr(0, column.size() - 1) + "@" + variant + "\"";
  return column + "@" + variant;
}

} // namespace

std::string merge_heat_channel_tables(const std::vector<std::string>& tables, const std::vector<std::string>& channels) {
  std::vector<Table> t;
  for (const auto& text : tables) t.push_back(parse(text));
  const Table& base = t.front();
  std::vector<std::size_t> thermal;
  if (!base.rows.empty())
    for (std::size_t c = 0; c < base.rows[0].size(); ++c)
      if (!mechanical_column(base.rows[0][c])) thermal.push_back(c);
  std::ostringstream out;
  for (const auto& c : base.comments) out << c << "\n";
  out << "# heat variants: COLUMN@NAME is variant NAME's (the same trajectory, its own thermal model); the others are the run's own\n";
  for (std::size_t r = 0; r < base.rows.size(); ++r) {
    std::string line;
    for (std::size_t c = 0; c < base.rows[r].size(); ++c) {
      if (c) line += ',';
      line += base.rows[r][c];
    }
    for (std::size_t k = 1; k < t.size(); ++k) {
      if (t[k].rows.size() != base.rows.size() || t[k].rows[r].size() != base.rows[r].size())
        throw InputError("--heat-variant all: the table of heat variant " + channels[k] + " does not line up with the run's own");
      for (std::size_t c : thermal) {
        line += ',';
        line += r == 0 ? suffixed(t[k].rows[r][c], channels[k]) : t[k].rows[r][c];
      }
    }
    out << line << "\n";
  }
  return out.str();
}

} // namespace tumble
