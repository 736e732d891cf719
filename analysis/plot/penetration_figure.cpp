// The penetration model's figure from its tables (plot/penetration_figure.h).
#include "plot/penetration_figure.h"

#include <cmath>
#include <filesystem>

#include "graphics/figure.h"

namespace tumble {

namespace {
std::string seconds(double s) {
  return std::to_string(static_cast<long>(std::lround(s)));
}
} // namespace

void write_penetration_figure(const std::string& path, const ResultTable& frames,
                              const ResultTable& summary) {
  auto bed_value = [&](const std::string& name) { return column(summary, name).numbers.at(0); };
  const std::string heat = column(summary, "heat").texts.at(0);
  const std::string bed =
      std::filesystem::path(column(summary, "log").texts.at(0)).stem().string() +
      (heat == "own" ? "" : " @" + heat);
  const double t0_c = bed_value("t0_c"), steady_from_s = bed_value("steady_from_s");
  Series dem{"DEM (tau = " + seconds(bed_value("tau_dem_s")) + " s)", {}, {}};
  Series model{
      "penetration model (tau = " + seconds(bed_value("tau_model_s")) + " s)", {}, {}, true};
  Series renewed{"the model, the wall layer renewed at the beads' stay (tau = " +
                     seconds(bed_value("tau_renewed_s")) + " s)",
                 {},
                 {},
                 false,
                 -1,
                 true};
  Series alpha_dem{"DEM: Q / (A (T_w - T))", {}, {}}, alpha{"model: 1/alpha = 1/alpha_ws + 1/alpha_bed", {}, {}, true};
  Series alpha_ws{"model: alpha_ws (wall contacts)", {}, {}, false, -1, true};
  const auto& time = column(frames, "time_s").numbers;
  const struct {
    Series* series;
    const std::vector<double>& values;
    bool rise; // a temperature, drawn as its rise over T0; else a coefficient, from steady_from_s
  } drawn[] = {{&dem, column(frames, "t_mean_c").numbers, true},
               {&model, column(frames, "t_model_c").numbers, true},
               {&renewed, column(frames, "t_renewed_c").numbers, true},
               {&alpha_dem, column(frames, "alpha_dem_w_m2k").numbers, false},
               {&alpha, column(frames, "alpha_w_m2k").numbers, false},
               {&alpha_ws, column(frames, "alpha_ws_w_m2k").numbers, false}};
  for (std::size_t k = 0; k < time.size(); ++k)
    for (const auto& d : drawn) {
      if (d.rise)
        d.series->x.push_back(time[k]), d.series->y.push_back(d.values[k] - t0_c);
      else if (time[k] >= steady_from_s && std::isfinite(d.values[k]))
        d.series->x.push_back(time[k]), d.series->y.push_back(d.values[k]);
    }
  Panel rise{bed + ": mean temperature rise (by heat capacity)", "time (s)", "rise (K)", {dem, model, renewed}};
  Panel coefficients{bed + ": wall-to-bed heat transfer coefficient", "time (s)", "alpha (W/m2K)", {alpha_dem, alpha, alpha_ws}};
  write_figure(path, {rise, coefficients});
}

} // namespace tumble
