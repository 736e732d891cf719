#pragma once
// A heat variant resolved (case/heat_variants.h; core/run_parameters.cpp): its name, its overrides
// as given, and its thermal model (physics/heat_model.h).
#include <string>
#include <vector>

#include "physics/heat_model.h"

namespace tumble {

// A heat variant resolved: its name, its overrides as given, its model.
struct HeatVariant {
  std::string name;
  std::vector<std::string> overrides;
  HeatModel model;
};

} // namespace tumble
