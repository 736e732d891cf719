#pragma once
#include <ostream>

#include "case/case.h"

namespace tumble {
// The resolved case with its derived values, as `tumble-sim --check` prints it.
void print_case_report(std::ostream& out, const Case& c);
} // namespace tumble
