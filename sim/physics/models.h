#pragma once
// The selectable models and modes of a case, each an enum class with its one name table: the
// lowest physics library (sim/physics), below the log, which records them, and shared by the
// simulator and the analysis.
#include "common/drum_geometry.h" // max_baffles
#include "common/named_table.h"

namespace tumble {

// design.md, Heat: three contact-conductance laws, so results can be compared across codes.
enum class ConductanceModel { paper, edem, liggghts };
inline constexpr std::array<NamedValue<ConductanceModel>, 3> conductance_models{{
    {ConductanceModel::paper, "paper", "K = 2 lambda_ij sqrt(R_ij delta), harmonic means (paper eq. 3)"},
    {ConductanceModel::edem, "edem", "h = 4 k_i k_j/(k_i+k_j) (3 F_n R*/(4 E*))^(1/3) (EDEM)"},
    {ConductanceModel::liggghts, "liggghts", "h = 4 k_i k_j/(k_i+k_j) sqrt(A_c) (LIGGGHTS)"},
}};

// A bead-wall contact's conductivity lambda_ij and radius R_ij in the conductance laws: the paper
// and EDEM's manual say "harmonic mean" and "heat conduction for geometry" without saying what the
// wall contributes (issue 29: the paper's open inputs). Ours: the harmonic mean of the bead's and
// the wall material's conductivities, and the wall a plane (R_j infinite).
enum class WallConductivity { harmonic, bead, wall };
inline constexpr std::array<NamedValue<WallConductivity>, 3> wall_conductivities{{
    {WallConductivity::harmonic, "harmonic", "lambda_ij = 2 lambda_bead lambda_wall / (lambda_bead + lambda_wall)"},
    {WallConductivity::bead, "bead", "lambda_ij = lambda_bead (the wall conducts as the bead)"},
    {WallConductivity::wall, "wall", "lambda_ij = lambda_wall (the wall material's own)"},
}};
enum class WallRadius { plane, bead, drum };
inline constexpr std::array<NamedValue<WallRadius>, 3> wall_radii{{
    {WallRadius::plane, "plane", "R_wall infinite: R_ij = 2 R (paper), R* = R (EDEM)"},
    {WallRadius::bead, "bead", "R_wall = R, the bead's: R_ij = R, R* = R/2"},
    {WallRadius::drum, "drum", "the cylinder's concave R_d: R_ij = 2 R R_d / (R_d - R), other parts planes"},
}};

// Whose thermal properties a bead carries (issue 46, the counterfactual): its own population's
// material's ("species", the default), or a material dealt to it by a seeded permutation of the
// bed's thermal materials keyed by bead id ("shuffled": each material keeps its bead count, and
// no bead's thermal identity depends on where the mechanics put it). Either way a bead keeps its
// own mechanics (size, density, moduli, friction).
enum class ThermalIdentity { species, shuffled };
inline constexpr std::array<NamedValue<ThermalIdentity>, 2> thermal_identities{{
    {ThermalIdentity::species, "species", "each bead the thermal properties of its population's material (or its thermal_material)"},
    {ThermalIdentity::shuffled, "shuffled", "the bed's thermal materials dealt to its beads by a seeded permutation, each keeping its count"},
}};

// design.md, tangential: what Coulomb's limit mu_s |F_n| caps (contact/contact_law.h).
enum class CoulombLimit { total, spring };
inline constexpr std::array<NamedValue<CoulombLimit>, 2> coulomb_limits{{
    {CoulombLimit::total, "total", "the whole tangential force, spring + damping (design.md, EDEM, LAMMPS granular)"},
    {CoulombLimit::spring, "spring", "the spring alone, the damping on top uncapped (LIGGGHTS tangential history)"},
}};

enum class WallThermal { fixed, adiabatic };
inline constexpr std::array<NamedValue<WallThermal>, 2> wall_thermal_modes{{
    {WallThermal::fixed, "fixed", "held at temperature_c"},
    {WallThermal::adiabatic, "adiabatic", "exchanges no heat"},
}};

// The drum's wall parts, in the order used everywhere (log's wall-heat columns included).
enum class WallPart { cylinder, baffles, front, rear };
inline constexpr std::array<NamedValue<WallPart>, 4> wall_parts{{
    {WallPart::cylinder, "cylinder", "peripheral wall, r = D/2"},
    {WallPart::baffles, "baffles", "straight baffles on the cylinder"},
    {WallPart::front, "front", "front plate, z = depth"},
    {WallPart::rear, "rear", "rear plate, z = 0"},
}};
inline constexpr std::size_t wall_part_count = wall_parts.size();

} // namespace tumble
