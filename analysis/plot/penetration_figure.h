#pragma once
// The penetration model's figure (analysis/penetration): the bed's mean temperature rise, the
// DEM's and the model's, against time; and the heat transfer coefficients, the model's from the
// bed's measured inputs beside the DEM's from its walls' heat flow.
#include <string>

#include "penetration/penetration_model.h"

namespace tumble {

void write_penetration_figure(const std::string& path, const PenetrationResult& r);

} // namespace tumble
