#pragma once
// The dryer deck's outputs (liggghts/dryer_deck.hpp) to a DryerResult: pure data to data.
// Each grain is followed by its middle member, whose centre and velocity are the grain's
// centre of mass and velocity (three equal spheres in a row); the members' dump at the
// window's start shows which member that is. Heights are unwrapped by continuity: between
// two samples a grain moves less than half the period (else the sample interval is too long
// for the flow, an error), because LIGGGHTS' image flags of multisphere members lag the
// positions at times (a member's iz jumped by one period between samples of a test run).
// The window starts at the second sample: at the start of a `run` LIGGGHTS gives the grains
// a momentum that no force it reports accounts for (7-8 % of the weight's impulse over the
// first sample interval, at every run start of a test deck, against 1e-3 in the others), so
// the interval after the run starts is left out of every observable.
#include <string>
#include <vector>

#include "core/dryer.hpp"
#include "core/error.hpp"
#include "liggghts/output_parser.hpp"

namespace graincal::liggghts {

// Column orders, as the deck writes them.
inline const std::vector<std::string> kDryerMemberColumns = {"id", "mol", "x", "y", "z"};
inline const std::vector<std::string> kDryerFlowColumns = {"id", "mol", "x", "y", "z", "vx", "vy", "vz", "mass"};

struct DryerOutputs {
  DumpFrame members;                            // every member at the window's start
  std::vector<DumpFrame> flow;                  // the run's samples, middle members: the window from the second
  std::vector<std::vector<double>> forces;      // step, steel wall, frictionless walls, baffles (N, on the grains)
  std::vector<std::vector<double>> overlaps;    // step, largest grain-grain overlap (m)
  std::string members_name, flow_name, forces_name;  // for the messages
};

Expected<DryerResult> dryer_result_from_outputs(const DryerTest& test, const DryerOutputs& outputs);

}  // namespace graincal::liggghts
