#pragma once
// LIGGGHTS decks for the golden single-contact cases (tests/golden/impact/*.toml): the same
// ImpactCase the native kernel runs, as a two-atom deck (sphere-sphere) or a one-atom
// deck on a primitive zplane wall of type 2, with the model of the oedometer decks
// (hertz, tangential history, rolling_friction cdt). The deck dumps id, x, v and omega of
// every atom with full precision; parse_impact_dump turns the frames into an ImpactResult
// measured the way native::simulate_impact measures it.
#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "liggghts/deck_writer.hpp"
#include "core/impact_case.hpp"

namespace graincal::liggghts {

inline constexpr const char* kImpactDump = "impact.dump";

struct ImpactDeck {
  DeckFiles files;
  double timestep_s = 0;
  long steps = 0;       // steps run
  long dump_every = 1;  // dump interval in steps (1 for impacts: every step is resolved)
};

// The timestep is the native one (Hertz contact time / steps_per_contact, or the case's
// timestep_s), so that both engines integrate the same contact in the same steps.
// Impacts (duration_s = 0) run 3 * steps_per_contact steps, i.e. three Hertz contact times:
// LIGGGHTS has no stop-at-separation, the frames after separation are free flight.
ImpactDeck write_impact_deck(const ImpactCase& c);

// Frames of kImpactDump -> contact duration (steps with overlap > 0 in the first contact,
// times dt), max overlap, final velocities and the contact impulses (momentum change minus
// the gravity impulse).
Expected<ImpactResult> parse_impact_dump(const std::string& text, const ImpactCase& c,
                                                 const ImpactDeck& deck, const std::string& source_name);

// Writes the deck into `dir`, runs LIGGGHTS there (serial), parses the dump.
Expected<ImpactResult> run_impact(const ImpactCase& c, const std::filesystem::path& dir,
                                          const std::string& executable = "liggghts");

}  // namespace graincal::liggghts
