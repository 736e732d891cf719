#pragma once
// Heat variants. In tumble's model the heat never acts back on the mechanics (no property depends
// on temperature), so several thermal models can ride along one trajectory: a variant is a name
// and overrides in --set form, restricted to the keys that touch only the heat. This says which
// keys those are and reads the command line's --variant; the case loader reads [[heat.variants]]
// and resolves each variant as a case of its own (case/case_loader.cpp), and the run resolves each
// into its heat model (core/run_parameters.cpp), where one identical to the run's is refused.
#include <string>
#include <vector>

#include "case/case.h"

namespace tumble {

// The most heat variants one run carries (the case's and --variant's together).
inline constexpr std::size_t max_heat_variants = 64;

// Whether a --set key touches only the heat (its record's heat_only, case/case_keys.h): the
// conductance law, the softened-modulus correction and the materials' real (shear) moduli it
// uses, each wall part's thermal condition and temperature, the materials' conductivities and
// heat capacities, the initial temperature, the thermal identities.
bool heat_only_key(const std::string& key);
// Those keys, as patterns, for messages.
std::string heat_only_keys_text();

// A variant's name: 1 to 40 letters, digits, '-', '_' or '.', not starting with '.', and not
// "all" (tumble-analyze --heat-variant all means every one); names become series names, CSV
// columns and file names. `where` names the place in messages.
void check_variant_name(const std::string& name, const std::string& where);

// --variant NAME:KEY=VALUE[,KEY=VALUE...] as a name and its overrides (InputError naming it).
HeatVariantSpec parse_variant_option(const std::string& text);

} // namespace tumble
