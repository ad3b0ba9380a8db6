#pragma once
// Synthetic "measured" data: a simulated curve on the laboratory's clock, as an Instron
// would have recorded it (the simulation runs the piston faster; see Numerics).
#include "core/curve.hpp"
#include "core/frame_compliance.hpp"
#include "core/result.hpp"
#include "core/scenario.hpp"

namespace graincal {

// Piston travel (plus compliance x force) against force from the preload stage on, with time
// rebuilt from the laboratory speeds of each stage: dt_lab = |dz| / lab speed.
Curve laboratory_curve(const SimulationResult& result, const Scenario& scenario);

// The mean of several laboratory curves of the same test (perturbation replicates): each is
// zeroed at the preload, its branches are sampled at `points` common forces, and the mean
// displacements are laid out again on the laboratory clock. Starts at the preload.
Curve average_laboratory_curves(const std::vector<Curve>& curves, const Scenario& scenario, int points = 400);

// A blank run (the piston pressed on the empty base) as the frame's travel: loaded from 0 to
// `max_force_n` and back in `points` force steps each way, on the clock of `speed_m_s`
// (noise-free: add_instron_noise records it as an Instron would).
Curve blank_run_curve(const FrameCompliance& frame, double max_force_n, double speed_m_s, int points = 400);

}  // namespace graincal
