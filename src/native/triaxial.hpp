#pragma once
// The triaxial test of core/triaxial.hpp on the native kernel: a random gas of spheres in a box
// of six walls, compressed isotropically (the box deforms affinely with the grains until they
// carry a part of the pressure, then the servo walls alone reach it), then loaded axially by
// the top wall at a constant rate with the lateral walls held at the confining pressure.
#include <array>
#include <filesystem>
#include <functional>
#include <string>

#include "core/triaxial.hpp"
#include "native/oedometer.hpp"
#include "native/simulation.hpp"

namespace graincal::native {

using TriaxialProgressFn = std::function<void(const std::string&)>;

// work_dir: ParaView frames (the isotropic state and the end of loading) in work_dir/vtk;
// empty path: no files. Throws ConfigError for a test that makes no sense and
// std::runtime_error for a run that fails (wall time limit, no equilibrium).
TriaxialResult run_triaxial(const TriaxialTest& test, const std::filesystem::path& work_dir,
                            const TriaxialProgressFn& progress = {}, const TriaxialPacking* start = nullptr);

// The random gas of the test's packing seed, compressed affinely until its grains carry a
// fifth of the pressure (the first stage of run_triaxial), at rest: the start both engines
// share (run_triaxial's `start`, liggghts/triaxial_deck.hpp).
TriaxialPacking jammed_gas(const TriaxialTest& test, const TriaxialProgressFn& progress = {});

// The Love-Weber stress of the grains (compression positive, x, y, z): (1/V) sum over touching
// pairs of branch (i - j) x force on i, plus each wall contact's (r - delta/2) n x force; the
// forces are the springs' (k_n delta, -k_t shear), so it needs linear springs and
// frictionless walls. At rest it equals the walls' stress (the divergence theorem).
std::array<double, 3> contact_stress_pa(const Simulation& sim, double volume_m3);

}  // namespace graincal::native
