// --heat-variant all's tables and the typed result table they are merged as
// (analysis/table/result_table.h): the run's own table whole, then each variant's thermal columns,
// named COLUMN@NAME; the mechanical columns once; each value named with its column.
#include <catch2/catch.hpp>

#include <sstream>
#include <stdexcept>

#include "common/error.h"
#include "table/result_table.h"

using namespace tumble;

namespace {
// A small index-like table of one heat channel: a log column, a frame count, a mechanical and two
// thermal numbers (one with a comma in its name).
ResultTable channel_table(double tsi0, double tsi1, double t0, double t1) {
  struct Row {
    std::string log;
    double frame, msi, tsi, t;
  };
  const std::vector<Row> rows{{"a,1.h5", 0, 0.5, tsi0, t0}, {"a.h5", 1, 0.4, tsi1, t1}};
  ResultTable t;
  t.comments = "# tumble-analyze\n# log a.h5\n";
  add_rows(t, rows, Row{}, [](TableRow& row, const Row& r) {
    row.text("log", r.log)
        .count("frame", r.frame)
        .number("msi_x", "1", r.msi, ColumnRole::mechanical);
    row.number("tsi_k", "K", r.tsi, ColumnRole::thermal)
        .number("t_mean_a,b_c", "C", r.t, ColumnRole::thermal);
  });
  return t;
}
std::string csv_of(const ResultTable& t, int digits = 9) {
  std::ostringstream out;
  write_csv(out, t, digits);
  return out.str();
}
} // namespace

TEST_CASE("a result table names each value with its column and writes it as CSV",
          "[unit][analysis]") {
  const ResultTable t = channel_table(1.25, 1.5, 30, 31);
  REQUIRE(t.rows() == 2);
  CHECK(t.columns[1].kind == ColumnKind::count);
  CHECK(t.columns[3].unit == "K");
  CHECK(csv_of(t) == "# tumble-analyze\n# log "
                     "a.h5\nlog,frame,msi_x,tsi_k,\"t_mean_a,b_c\"\n\"a,1.h5\",0,0.5,1.25,30\na.h5,"
                     "1,0.4,1.5,31\n");
  CHECK(csv_of(channel_table(1.0 / 3, 0, 0, 0), 17).find("0.33333333333333331") !=
        std::string::npos); // every digit kept
  // A row that names another column, or leaves one out, is a bug caught where it is made.
  ResultTable bad = t;
  CHECK_THROWS_AS(
      TableRow(bad).text("log", "x").count("frame", 2).number("tsi_k", "K", 1, ColumnRole::thermal),
      std::logic_error);
  TableRow short_row(bad);
  short_row.text("log", "x");
  CHECK_THROWS_AS(short_row.end(), std::logic_error);
  // Without rows, the declaring row still gives the header.
  ResultTable empty;
  add_rows(empty, std::vector<int>{}, 0, [](TableRow& row, int) {
    row.count("frame", 0).number("t_mean_c", "C", 0, ColumnRole::thermal);
  });
  CHECK(csv_of(empty) == "frame,t_mean_c\n");
}

TEST_CASE("tables of several heat channels merge into one, thermal columns per variant", "[unit][analysis][variants]") {
  const ResultTable merged = merge_heat_channels(
      {channel_table(1.25, 1.5, 30, 31), channel_table(0.75, 0.9, 28, 29)}, {"", "edem"});
  CHECK(csv_of(merged) ==
        "# tumble-analyze\n# log a.h5\n# heat variants: COLUMN@NAME is variant NAME's (the same "
        "trajectory, its own "
        "thermal model); the others are the run's "
        "own\nlog,frame,msi_x,tsi_k,\"t_mean_a,b_c\",tsi_k@edem,"
        "\"t_mean_a,b_c@edem\"\n\"a,1.h5\",0,0.5,1.25,30,0.75,28\na.h5,1,0.4,1.5,31,0.9,29\n");
  // Tables that do not line up (another frame count, other columns) are refused, not glued.
  ResultTable shorter = channel_table(0.75, 0.9, 28, 29);
  for (ResultColumn& c : shorter.columns)
    c.numbers.resize(std::min<std::size_t>(c.numbers.size(), 1)),
        c.texts.resize(std::min<std::size_t>(c.texts.size(), 1));
  CHECK_THROWS_AS(merge_heat_channels({channel_table(1.25, 1.5, 30, 31), shorter}, {"", "edem"}),
                  InputError);
  ResultTable renamed = channel_table(0.75, 0.9, 28, 29);
  renamed.columns[3].name = "tsi_other_k";
  CHECK_THROWS_AS(merge_heat_channels({channel_table(1.25, 1.5, 30, 31), renamed}, {"", "edem"}),
                  InputError);
}
