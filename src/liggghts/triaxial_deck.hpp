#pragma once
// The triaxial test of core/triaxial.hpp as a LIGGGHTS deck, from a given start (the jammed gas
// of native/triaxial.hpp's first stage, or a lattice): the grains between six planar
// mesh/surface/stress/servo walls (frictionless, hooke/stiffness with the grains' k_n and k_t),
// each wall's target force the confining pressure times its face's current area. Stage 2: all
// six walls servo until every one is within stress_tolerance of the pressure and the mean
// unbalanced force is below its tolerance (checked every 200 steps, as the native run does);
// stage 3: the base stops, the top wall moves down at the loading speed, the four lateral walls
// keep the pressure. The servo is LIGGGHTS' proportional controller: speed = vel_max x kp x
// (force error / target), at most vel_max, which is the native servo's law (top speed beyond
// the band, proportional within it) with kp = 1 / servo_band. The top wall's constant speed is
// the same controller with a target a billion times its force (the speed then stays within
// 1e-9 of kp x vel_max). Pure text generation, like deck_writer.hpp.
#include <string>
#include <vector>

#include "core/triaxial.hpp"
#include "liggghts/deck_writer.hpp"

namespace graincal::liggghts {

inline constexpr const char* kTriaxialDataFile = "triaxial.data";
inline constexpr const char* kTriaxialSeriesFile = "triaxial_series.txt";
// The walls in the order of every row: x-, x+, y-, y+, base (z-), top (z+).
inline const std::vector<std::string> kTriaxialWalls = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
// A row of the series (and of the GRAINCAL_TRIAXIAL_* log lines): step, the box's three sides
// (m), the six walls' stresses (Pa, compression positive), the contacts between grains, the
// mean unbalanced force over p (2r)^2 and the largest grain-grain overlap (m).
inline constexpr std::size_t kTriaxialRowColumns = 13;

struct TriaxialDeckSteps {
  long check_every = 200;     // the isotropic stage's check interval
  long max_checks = 0;        // its bound (20 million steps, as the native run)
  long loading = 0;           // the axial loading, to loading_strain
  long sample_every = 0;      // about 400 rows over the loading
};
TriaxialDeckSteps triaxial_deck_steps(const TriaxialTest& test, const TriaxialPacking& start);

// in.deck, triaxial.data and the six wall meshes wall_<name>.stl. ParaView frames of the
// isotropic state and of the end go to kVtkDir/particles_<step>.vtp. The log carries
// GRAINCAL_TRIAXIAL_ISOTROPIC <row> once the isotropic state holds and GRAINCAL_TRIAXIAL_DONE at
// the end; kTriaxialSeriesFile a row every sample_every steps of the loading. Throws
// ConfigError for an empty start.
DeckFiles write_triaxial_deck(const TriaxialTest& test, const TriaxialPacking& start);

}  // namespace graincal::liggghts
