#pragma once
#include <string>
#include <vector>

#include "table/result_table.h"

namespace tumble {
// The paper's figures, drawn from the index table (pipeline/analyze_logs.h, index_table: what the
// CSV holds): PREFIX-indices.png (Fig. 1: MSI and TSI against time for every log),
// PREFIX-populations.png (Fig. 2: MSI, TSI and TSI' per population of the first log),
// PREFIX-temperatures.png (Fig. 3: mean temperatures). Returns the paths written.
std::vector<std::string> write_paper_figures(const std::string& prefix, const ResultTable& indices,
                                             bool tsi_around_population_mean);
} // namespace tumble
