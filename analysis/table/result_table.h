#pragma once
// One typed result table (issue 47, item 3): what every analysis table is before it becomes a CSV
// file or numpy arrays. Each column has a name, a unit, a kind (a count, a number, a word) and a
// role (mechanical: the same in every heat channel, as the trajectory's frames, counts, fractions,
// MSI and wall contact are; or thermal); each value is given beside its column's name, row by row
// (TableRow), so no list of names is kept in step with a list of values by hand. The CSV writer
// (write_csv), the heat channels' merge (merge_heat_channels) and the Python module's numpy
// columns (analysis/python) all read this one table.
#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace tumble {

enum class ColumnKind { count, number, text };
enum class ColumnRole { mechanical, thermal };

struct ResultColumn {
  std::string name, unit;
  ColumnKind kind = ColumnKind::number;
  ColumnRole role = ColumnRole::mechanical;
  std::vector<double> numbers;    // a count or number column's values (a count is whole)
  std::vector<std::string> texts; // a text column's
  std::size_t size() const { return kind == ColumnKind::text ? texts.size() : numbers.size(); }
};

struct ResultTable {
  std::string comments; // the '#' lines before the header, each with its newline
  std::vector<ResultColumn> columns;
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};

// One row of a table, each value named with its column. The first row a table is given makes its
// columns (or a declaring row, whose values are ignored, for a table that may have no rows); every
// later row names the same columns in the same order, or std::logic_error (a bug, not an input).
class TableRow {
public:
  enum Mode { append, declare };
  explicit TableRow(ResultTable& table, Mode mode = append);
  TableRow& count(const std::string& name, double value, ColumnRole role = ColumnRole::mechanical);
  TableRow& number(const std::string& name, const std::string& unit, double value, ColumnRole role);
  TableRow& text(const std::string& name, const std::string& value);
  // Every column given (std::logic_error otherwise).
  void end() const;

private:
  ResultColumn& column(const std::string& name, const std::string& unit, ColumnKind kind,
                       ColumnRole role);
  ResultTable& table_;
  bool declaring_, making_;
  std::size_t next_ = 0;
};

// Fills `table` with one row per item: fill(row, item) names each value with its column. Without
// items, `blank` declares the columns, so that the table still has its header.
template <class Item, class Fill>
void add_rows(ResultTable& table, const std::vector<Item>& items, const Item& blank, Fill fill) {
  if (table.columns.empty() && items.empty()) {
    TableRow header(table, TableRow::declare);
    fill(header, blank);
    header.end();
  }
  for (const Item& item : items) {
    TableRow row(table);
    fill(row, item);
    row.end();
  }
}

// Reading a table (the figures draw from it, as the CSV writer writes it):
// the column named `name`, or std::logic_error (a bug: the table's maker names its columns).
const ResultColumn& column(const ResultTable& table, const std::string& name);
bool has_column(const ResultTable& table, const std::string& name);
// A text column's distinct values in the order they first appear.
std::vector<std::string> distinct_texts(const ResultTable& table, const std::string& name);
// The rows whose text column `name` holds `value`, as a table of their own (the same columns).
ResultTable rows_where(const ResultTable& table, const std::string& name, const std::string& value);
// The names NAME of the columns PREFIX + NAME + SUFFIX, in column order (a table's populations
// from its count_<pop> columns, say).
std::vector<std::string> names_between(const ResultTable& table, const std::string& prefix,
                                       const std::string& suffix = "");

// The table as CSV: its comments, the header (each name a CSV field), then each row, a count as a
// whole number, a number at `digits` significant digits, a word as a CSV field.
void write_csv(std::ostream& out, const ResultTable& table, int digits);

// One table per heat channel (the same rows in each, channels[0] "" the run's own) as one: the
// first's comments and a line naming the variants, its columns, then each variant's thermal
// columns again, named COLUMN@VARIANT. InputError when the tables do not line up.
ResultTable merge_heat_channels(const std::vector<ResultTable>& tables,
                                const std::vector<std::string>& channels);

} // namespace tumble
