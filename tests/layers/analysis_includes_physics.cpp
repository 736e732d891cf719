// Compiles: the analysis' control probe, including the lowest physics and what a reader selects,
// which it does link (the control for analysis_includes_case.cpp and analysis_includes_contact.cpp).
#include "physics/heat_model.h"
#include "selection/common_parse.h"
int main() { return static_cast<int>(tumble::HeatModel{}.classes); }
