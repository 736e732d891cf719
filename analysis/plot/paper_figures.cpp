#include "plot/paper_figures.h"

#include <filesystem>

#include "graphics/figure.h"

namespace tumble {

namespace {

std::string label(const LogAnalysis& a) { return std::filesystem::path(a.log).stem().string(); }
template <class Get> std::vector<double> column(const LogAnalysis& a, Get get) {
  std::vector<double> v;
  for (const auto& r : a.rows) v.push_back(get(r));
  return v;
}
std::vector<double> times(const LogAnalysis& a) { return column(a, [](const FrameRow& r) { return r.time_s; }); }

// Fig. 1: MSI (of each log's first population) and TSI against time, every log; one color per
// log in every panel: its MSI solid, its floor dashed.
std::vector<Panel> indices_figure(const std::vector<LogAnalysis>& results) {
  Panel msi{"Mechanical segregation index", "time (s)", "MSI (-)", {}};
  Panel tsi{"Thermal segregation index", "time (s)", "TSI (K)", {}};
  for (std::size_t k = 0; k < results.size(); ++k) {
    const LogAnalysis& a = results[k];
    const int color = static_cast<int>(k);
    msi.series.push_back({label(a) + ": MSI " + a.population_names[0], times(a),
                          column(a, [](const FrameRow& r) { return r.populations[0].msi; }), false, color});
    msi.series.push_back({label(a) + ": random-mixture floor", times(a),
                          column(a, [](const FrameRow& r) { return r.populations[0].msi_floor; }), true, color});
    tsi.series.push_back({label(a) + ": TSI", times(a), column(a, [](const FrameRow& r) { return r.tsi_k; }), false, color});
  }
  return {msi, tsi};
}

// Fig. 2: one bed (the first log): MSI, TSI and TSI' per population.
std::vector<Panel> populations_figure(const LogAnalysis& a, bool around_population) {
  Panel msi{label(a) + ": mechanical segregation", "time (s)", "MSI (-)", {}};
  Panel tsi{label(a) + ": thermal segregation (TSI' around the " + (around_population ? "population" : "bed") + " mean)",
            "time (s)", "TSI, TSI' (K)", {}};
  for (std::size_t p = 0; p < a.population_names.size(); ++p)
    msi.series.push_back({"MSI " + a.population_names[p], times(a), column(a, [p](const FrameRow& r) { return r.populations[p].msi; })});
  tsi.series.push_back({"TSI (bed)", times(a), column(a, [](const FrameRow& r) { return r.tsi_k; })});
  for (std::size_t p = 0; p < a.population_names.size(); ++p)
    tsi.series.push_back({"TSI' " + a.population_names[p], times(a),
                          column(a, [p](const FrameRow& r) { return r.populations[p].tsi_k; }), true});
  return {msi, tsi};
}

// Fig. 3: mean temperatures of each bed (solid) and of its populations (dashed, dotted, ...),
// one color per log.
std::vector<Panel> temperatures_figure(const std::vector<LogAnalysis>& results) {
  Panel t{"Mean bead temperature", "time (s)", "temperature (C)", {}};
  for (std::size_t k = 0; k < results.size(); ++k) {
    const LogAnalysis& a = results[k];
    const int color = static_cast<int>(k);
    t.series.push_back({label(a) + ": bed", times(a), column(a, [](const FrameRow& r) { return r.t_mean_c; }), false, color});
    std::size_t shown = 0;
    for (std::size_t p = 0; p < a.population_names.size() && !a.rows.empty(); ++p) {
      const std::size_t count = a.rows.front().populations[p].count;
      if (count == 0 || count == a.rows.front().beads) continue; // not in this log, or the whole bed
      t.series.push_back({label(a) + ": " + a.population_names[p], times(a),
                          column(a, [p](const FrameRow& r) { return r.populations[p].t_mean_c; }), shown % 2 == 0, color,
                          shown % 2 == 1});
      ++shown;
    }
  }
  return {t};
}

} // namespace

std::vector<std::string> write_paper_figures(const std::string& prefix, const std::vector<LogAnalysis>& results,
                                             bool around_population) {
  std::vector<std::string> written{prefix + "-indices.png", prefix + "-populations.png", prefix + "-temperatures.png"};
  write_figure(written[0], indices_figure(results));
  write_figure(written[1], populations_figure(results.front(), around_population));
  write_figure(written[2], temperatures_figure(results));
  return written;
}

} // namespace tumble
