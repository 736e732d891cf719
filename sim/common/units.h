#pragma once
// The one unit conversion the programs share: kelvin to degrees Celsius and back (docs/notation.md).
namespace tumble {
inline constexpr double kelvin_offset = 273.15; // T[K] = T[C] + kelvin_offset
} // namespace tumble
