#pragma once
// The LIGGGHTS deck of the dryer channel (core/dryer.hpp): the same channel, grain, friction
// case and measurement as native/dryer.cpp, in one deck. Pure text generation.
//  - z is periodic from the start (boundary f f p); a temporary steel floor at z = 0 holds
//    the pour, which fix insert/pack tops up every 0.02 s towards the grains that fill the
//    period at flow.fill_solid_fraction, in the period less a strip of two member radii at
//    its top (no grain of the pour touches the images of the grains on the floor) and less a
//    box around each baffle. Then the floor goes: no grain is cut, so none is trimmed.
//  - fix multisphere grains (three spheres in a row, serial LIGGGHTS only); the steel wall and
//    the baffles (one STL mesh) at the swept wall friction, the frictionless walls of type 3.
// Outputs read back by liggghts/dryer_output.hpp:
//  - kDryerMembersDump: every member sphere at the window's start (id mol x y z);
//  - kDryerFlowDump: every sample of the window and one before it, the middle member of each grain only (its
//    centre and velocity are the grain's centre of mass and velocity): id mol x y z vx vy vz
//    iz mass;
//  - kDryerForcesFile: per sample interval, the mean over its steps of the vertical force on
//    the grains of the steel wall, the frictionless walls and the baffles;
//  - kDryerOverlapFile: the largest grain-grain overlap at each sample;
//  - the log: "GRAINCAL_DRYER_GRAINS <spheres>" after the pour, GRAINCAL_DRYER_DONE at the end.
#include <string>

#include "core/dryer.hpp"
#include "liggghts/deck_writer.hpp"

namespace graincal::liggghts {

inline constexpr const char* kDryerMembersDump = "dryer_members.dump";
inline constexpr const char* kDryerFlowDump = "dryer_flow.dump";
inline constexpr const char* kDryerForcesFile = "dryer_forces.txt";
inline constexpr const char* kDryerOverlapFile = "dryer_overlap.txt";
inline constexpr const char* kDryerBafflesMesh = "baffles.stl";
inline constexpr double kDryerGravity_m_s2 = 9.81;  // fix gravity, along -z
inline constexpr const char* kDryerProgressFile = "dryer_progress.txt";  // simulated time, every ten samples

// The steps of the deck's stages. The window starts on a multiple of sample_every, where the
// dump and the force averages start.
struct DryerDeckSteps {
  long pour = 0;          // insertion and settling on the floor (flow.settle_s)
  long insertion = 0;     // the first 60 % of the pour: insertion every insert_every steps
  long insert_every = 0;
  long warm_up = 0;       // flow.warm_up_s, rounded up to the next sample
  long sample_every = 0;  // flow.sample_interval_s
  long samples = 0;       // intervals in the window (flow.measure_s)
  long frame_every = 0;   // ParaView frames, about ten over the window
};
DryerDeckSteps dryer_deck_steps(const DryerTest& test);

// in.deck and baffles.stl; ConfigError for a test find_dryer_problem refuses.
DeckFiles write_dryer_deck(const DryerTest& test);

}  // namespace graincal::liggghts
