#pragma once
#include <ostream>

#include "log/log_reader.h"

namespace tumble {
// `tumble-analyze info LOG`: frames, time span, particles, populations, fields, sizes, the case.
void print_log_info(std::ostream& out, const LogReader& log);
} // namespace tumble
