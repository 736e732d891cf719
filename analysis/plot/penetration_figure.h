#pragma once
// The penetration model's figure (analysis/penetration), drawn from its two tables (what its CSVs
// hold: penetration_table per frame, penetration_summary_table for the bed): the bed's mean
// temperature rise, the DEM's and the model's, against time; and the heat transfer coefficients,
// the model's from the bed's measured inputs beside the DEM's from its walls' heat flow.
#include <string>

#include "table/result_table.h"

namespace tumble {

void write_penetration_figure(const std::string& path, const ResultTable& frames,
                              const ResultTable& summary);

} // namespace tumble
