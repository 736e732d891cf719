// The typed result table (table/result_table.h): rows named column by column, the CSV writer,
// the heat channels' merge.
#include "table/result_table.h"

#include <algorithm>
#include <iomanip>
#include <stdexcept>

#include "common/error.h"
#include "common/text_escape.h"

namespace tumble {

const ResultColumn& column(const ResultTable& table, const std::string& name) {
  for (const ResultColumn& c : table.columns)
    if (c.name == name)
      return c;
  throw std::logic_error("result table: no column '" + name + "'");
}

bool has_column(const ResultTable& table, const std::string& name) {
  for (const ResultColumn& c : table.columns)
    if (c.name == name)
      return true;
  return false;
}

std::vector<std::string> distinct_texts(const ResultTable& table, const std::string& name) {
  std::vector<std::string> out;
  for (const std::string& v : column(table, name).texts)
    if (std::find(out.begin(), out.end(), v) == out.end())
      out.push_back(v);
  return out;
}

ResultTable rows_where(const ResultTable& table, const std::string& name,
                       const std::string& value) {
  const std::vector<std::string>& key = column(table, name).texts;
  ResultTable out;
  out.comments = table.comments;
  for (const ResultColumn& c : table.columns) {
    ResultColumn kept{c.name, c.unit, c.kind, c.role, {}, {}};
    for (std::size_t r = 0; r < key.size(); ++r) {
      if (key[r] != value)
        continue;
      if (c.kind == ColumnKind::text)
        kept.texts.push_back(c.texts[r]);
      else
        kept.numbers.push_back(c.numbers[r]);
    }
    out.columns.push_back(std::move(kept));
  }
  return out;
}

std::vector<std::string> names_between(const ResultTable& table, const std::string& prefix,
                                       const std::string& suffix) {
  std::vector<std::string> out;
  for (const ResultColumn& c : table.columns) {
    const std::string& n = c.name;
    if (n.size() > prefix.size() + suffix.size() && n.compare(0, prefix.size(), prefix) == 0 &&
        n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(n.substr(prefix.size(), n.size() - prefix.size() - suffix.size()));
  }
  return out;
}

TableRow::TableRow(ResultTable& table, Mode mode)
    : table_(table), declaring_(mode == declare), making_(table.columns.empty()) {
  if (declaring_ && !making_)
    throw std::logic_error("a table's columns are declared once");
}

ResultColumn& TableRow::column(const std::string& name, const std::string& unit, ColumnKind kind,
                               ColumnRole role) {
  if (making_)
    table_.columns.push_back({name, unit, kind, role, {}, {}});
  if (next_ >= table_.columns.size() || table_.columns[next_].name != name ||
      table_.columns[next_].kind != kind)
    throw std::logic_error(
        "table row: column " + std::to_string(next_) + " is '" +
        (next_ < table_.columns.size() ? table_.columns[next_].name : std::string("(none)")) +
        "', the row gives '" + name + "'");
  return table_.columns[next_++];
}

TableRow& TableRow::count(const std::string& name, double value, ColumnRole role) {
  ResultColumn& c = column(name, "1", ColumnKind::count, role);
  if (!declaring_)
    c.numbers.push_back(value);
  return *this;
}

TableRow& TableRow::number(const std::string& name, const std::string& unit, double value,
                           ColumnRole role) {
  ResultColumn& c = column(name, unit, ColumnKind::number, role);
  if (!declaring_)
    c.numbers.push_back(value);
  return *this;
}

TableRow& TableRow::text(const std::string& name, const std::string& value) {
  ResultColumn& c = column(name, "", ColumnKind::text, ColumnRole::mechanical);
  if (!declaring_)
    c.texts.push_back(value);
  return *this;
}

void TableRow::end() const {
  if (next_ != table_.columns.size())
    throw std::logic_error("table row: " + std::to_string(next_) + " values for " +
                           std::to_string(table_.columns.size()) + " columns");
}

void write_csv(std::ostream& out, const ResultTable& t, int digits) {
  out << t.comments;
  for (std::size_t c = 0; c < t.columns.size(); ++c)
    out << (c ? "," : "") << csv_field(t.columns[c].name);
  out << "\n" << std::setprecision(digits);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      const ResultColumn& col = t.columns[c];
      if (c)
        out << ",";
      switch (col.kind) {
      case ColumnKind::count:
        out << static_cast<long long>(col.numbers[r]);
        break;
      case ColumnKind::number:
        out << col.numbers[r];
        break;
      case ColumnKind::text:
        out << csv_field(col.texts[r]);
        break;
      }
    }
    out << "\n";
  }
}

ResultTable merge_heat_channels(const std::vector<ResultTable>& tables,
                                const std::vector<std::string>& channels) {
  ResultTable merged = tables.front();
  merged.comments += "# heat variants: COLUMN@NAME is variant NAME's (the same trajectory, its own "
                     "thermal model); the others are the run's own\n";
  for (std::size_t k = 1; k < tables.size(); ++k) {
    const ResultTable& t = tables[k];
    const ResultTable& own = tables.front();
    bool same = t.columns.size() == own.columns.size() && t.rows() == own.rows();
    for (std::size_t c = 0; same && c < t.columns.size(); ++c)
      same = t.columns[c].name == own.columns[c].name && t.columns[c].kind == own.columns[c].kind;
    if (!same)
      throw InputError("--heat-variant all: the table of heat variant " + channels[k] +
                       " does not line up with the run's own");
    for (const ResultColumn& c : t.columns) {
      if (c.role != ColumnRole::thermal)
        continue;
      merged.columns.push_back(c);
      merged.columns.back().name += "@" + channels[k];
    }
  }
  return merged;
}

} // namespace tumble
