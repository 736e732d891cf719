#include "plot/penetration_figure.h"

#include <cmath>
#include <filesystem>

#include "graphics/figure.h"

namespace tumble {

void write_penetration_figure(const std::string& path, const PenetrationResult& r) {
  const std::string bed = std::filesystem::path(r.log).stem().string() + (r.heat_variant.empty() ? "" : " @" + r.heat_variant);
  Series dem{"DEM (tau = " + std::to_string(static_cast<long>(std::lround(r.tau_dem_s))) + " s)", {}, {}};
  Series model{"penetration model (tau = " + std::to_string(static_cast<long>(std::lround(r.tau_model_s))) + " s)", {}, {}, true};
  Series renewed{"the model, the wall layer renewed at the beads' stay (tau = " +
                     std::to_string(static_cast<long>(std::lround(r.tau_renewed_s))) + " s)", {}, {}, false, -1, true};
  Series alpha_dem{"DEM: Q / (A (T_w - T))", {}, {}}, alpha{"model: 1/alpha = 1/alpha_ws + 1/alpha_bed", {}, {}, true};
  Series alpha_ws{"model: alpha_ws (wall contacts)", {}, {}, false, -1, true};
  for (const auto& f : r.frames) {
    dem.x.push_back(f.time_s), dem.y.push_back(f.mean_temperature_k - r.t0_k);
    model.x.push_back(f.time_s), model.y.push_back(model_mean_temperature(r.t0_k, r.tw_k, r.tau_model_s, f.time_s) - r.t0_k);
    renewed.x.push_back(f.time_s), renewed.y.push_back(model_mean_temperature(r.t0_k, r.tw_k, r.tau_renewed_s, f.time_s) - r.t0_k);
    if (f.time_s < r.steady_from_s) continue;
    if (std::isfinite(f.alpha_dem)) alpha_dem.x.push_back(f.time_s), alpha_dem.y.push_back(f.alpha_dem);
    if (std::isfinite(f.alpha)) alpha.x.push_back(f.time_s), alpha.y.push_back(f.alpha);
    if (std::isfinite(f.alpha_ws)) alpha_ws.x.push_back(f.time_s), alpha_ws.y.push_back(f.alpha_ws);
  }
  Panel rise{bed + ": mean temperature rise (by heat capacity)", "time (s)", "rise (K)", {dem, model, renewed}};
  Panel coefficients{bed + ": wall-to-bed heat transfer coefficient", "time (s)", "alpha (W/m2K)", {alpha_dem, alpha, alpha_ws}};
  write_figure(path, {rise, coefficients});
}

} // namespace tumble
