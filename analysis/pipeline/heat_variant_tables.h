#pragma once
// tumble-analyze --heat-variant: which heat a log is read with (a log of format 1.2 may carry heat
// variants, thermal models that rode along its trajectory: sim/case/heat_variants.h), and the
// tables of --heat-variant all, one column set per heat channel.
#include <string>
#include <vector>

#include "log/log_reader.h"

namespace tumble {

// A log opened for one heat channel: "" the run's own, else the variant of that name (its
// temperatures, heat from the walls, walls' heat and header heat values); InputError naming the
// log's variants for an unknown one. "all" is the caller's to spread (heat_channels_of).
LogReader open_for_heat(const std::string& path, const std::string& channel);

// The heat channels `option` names on these logs: {""} for "", {NAME} for a variant's name, and
// for "all" the run's own then each variant, which every log must have alike.
std::vector<std::string> heat_channels_of(const std::vector<std::string>& logs, const std::string& option);

// The tables of --heat-variant all are merged as typed tables, each column's role declared where
// its value is given (table/result_table.h, merge_heat_channels).

} // namespace tumble
