#pragma once
#include <string>
#include <vector>

#include "pipeline/analyze_logs.h"

namespace tumble {
// The paper's figures from analysis results: PREFIX-indices.png (Fig. 1: MSI and TSI against time
// for every log), PREFIX-populations.png (Fig. 2: MSI, TSI and TSI' per population of the first
// log), PREFIX-temperatures.png (Fig. 3: mean temperatures). Returns the paths written.
std::vector<std::string> write_paper_figures(const std::string& prefix, const std::vector<LogAnalysis>& results,
                                             bool tsi_around_population_mean);
} // namespace tumble
