// The paper's figures from the index table (plot/paper_figures.h).
#include "plot/paper_figures.h"

#include <filesystem>

#include "graphics/figure.h"

namespace tumble {

namespace {

// One log's rows of the index table, with its label and populations.
struct LogRows {
  std::string label; // the log's file name without its folder and extension
  ResultTable rows;
  const std::vector<double>& of(const std::string& name) const {
    return column(rows, name).numbers;
  }
  const std::vector<double>& times() const { return of("time_s"); }
};

std::vector<LogRows> rows_by_log(const ResultTable& indices) {
  std::vector<LogRows> out;
  for (const std::string& log : distinct_texts(indices, "log"))
    out.push_back({std::filesystem::path(log).stem().string(), rows_where(indices, "log", log)});
  return out;
}

// Fig. 1: MSI (of each log's first population) and TSI against time, every log; one color per
// log in every panel: its MSI solid, its floor dashed.
std::vector<Panel> indices_figure(const std::vector<LogRows>& logs,
                                  const std::vector<std::string>& pops) {
  Panel msi{"Mechanical segregation index", "time (s)", "MSI (-)", {}};
  Panel tsi{"Thermal segregation index", "time (s)", "TSI (K)", {}};
  for (std::size_t k = 0; k < logs.size(); ++k) {
    const LogRows& a = logs[k];
    const int color = static_cast<int>(k);
    msi.series.push_back(
        {a.label + ": MSI " + pops[0], a.times(), a.of("msi_" + pops[0]), false, color});
    msi.series.push_back(
        {a.label + ": random-mixture floor", a.times(), a.of("msi_floor_" + pops[0]), true, color});
    tsi.series.push_back({a.label + ": TSI", a.times(), a.of("tsi_k"), false, color});
  }
  return {msi, tsi};
}

// Fig. 2: one bed (the first log): MSI, TSI and TSI' per population.
std::vector<Panel> populations_figure(const LogRows& a, const std::vector<std::string>& pops,
                                      bool around_population) {
  Panel msi{a.label + ": mechanical segregation", "time (s)", "MSI (-)", {}};
  Panel tsi{a.label + ": thermal segregation (TSI' around the " +
                (around_population ? "population" : "bed") + " mean)",
            "time (s)",
            "TSI, TSI' (K)",
            {}};
  for (const std::string& p : pops)
    msi.series.push_back({"MSI " + p, a.times(), a.of("msi_" + p)});
  tsi.series.push_back({"TSI (bed)", a.times(), a.of("tsi_k")});
  for (const std::string& p : pops)
    tsi.series.push_back({"TSI' " + p, a.times(), a.of("tsi_" + p + "_k"), true});
  return {msi, tsi};
}

// Fig. 3: mean temperatures of each bed (solid) and of its populations (dashed, dotted, ...),
// one color per log.
std::vector<Panel> temperatures_figure(const std::vector<LogRows>& logs,
                                       const std::vector<std::string>& pops) {
  Panel t{"Mean bead temperature", "time (s)", "temperature (C)", {}};
  for (std::size_t k = 0; k < logs.size(); ++k) {
    const LogRows& a = logs[k];
    const int color = static_cast<int>(k);
    t.series.push_back({a.label + ": bed", a.times(), a.of("t_mean_c"), false, color});
    std::size_t shown = 0;
    for (std::size_t p = 0; p < pops.size() && a.rows.rows() > 0; ++p) {
      const double count = a.of("count_" + pops[p]).front();
      if (count == 0 || count == a.of("beads").front())
        continue; // not in this log, or the whole bed
      t.series.push_back({a.label + ": " + pops[p], a.times(), a.of("t_mean_" + pops[p] + "_c"),
                          shown % 2 == 0, color, shown % 2 == 1});
      ++shown;
    }
  }
  return {t};
}

} // namespace

std::vector<std::string> write_paper_figures(const std::string& prefix, const ResultTable& indices,
                                             bool around_population) {
  const std::vector<LogRows> logs = rows_by_log(indices);
  const std::vector<std::string> pops = names_between(indices, "count_");
  std::vector<std::string> written{prefix + "-indices.png", prefix + "-populations.png", prefix + "-temperatures.png"};
  write_figure(written[0], indices_figure(logs, pops));
  write_figure(written[1], populations_figure(logs.front(), pops, around_population));
  write_figure(written[2], temperatures_figure(logs, pops));
  return written;
}

} // namespace tumble
