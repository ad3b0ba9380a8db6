#pragma once
// Writes LIGGGHTS input decks for the oedometer test from a Scenario. Pure text generation:
// it knows nothing of processes or files on disk; the caller writes DeckFiles out.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/packing.hpp"
#include "core/contact_law.hpp"
#include "core/scenario.hpp"

namespace graincal::liggghts {

// File name -> contents. The deck is always "in.deck"; meshes and data files sit beside it.
using DeckFiles = std::map<std::string, std::string>;

// The piston mesh (piston.stl) is a fan of this many triangles around the cylinder axis.
inline constexpr int kPistonMeshSegments = 48;

// Output file names the decks write, read back by the output parser.
inline constexpr const char* kDeckName = "in.deck";
inline constexpr const char* kPackingDump = "packing.dump";
inline constexpr const char* kSeriesFile = "series.txt";
inline constexpr const char* kPeakDump = "peak.dump";
inline constexpr const char* kLogFile = "log.liggghts";
inline constexpr const char* kVtkDir = "vtk";

// Stage 1: fill by insertion, settle, level at the fill height (or insert the known fill
// mass), settle again, then dump the packing with full precision.
DeckFiles write_fill_deck(const Scenario& scenario);

// Stage 2: read the packing, switch to the scenario's material, move the piston to contact,
// preload, load until the piston force reaches the target, unload to the end force.
// Writes one row of series.txt every output interval and a dump at peak load; with
// numerics.vtk_output also kVtkDir/particles_<step>.vtp frames (XML PolyData) (dump custom/vtk).
DeckFiles write_compression_deck(const Scenario& scenario, const Packing& packing);

// A scenario of clumps (sizes.clump_aspect_ratio > 1) in one deck: fill by mass with rigid
// 3-sphere bodies (fix multisphere, serial only in PUBLIC LIGGGHTS), then the compression of
// write_compression_deck. No packing is cached: bodies do not survive a dump round trip. The
// log carries a GRAINCAL_BED_TOP line; the peak dump names each member's body (mol) and
// carries the body's mass. (Group functions such as mass(all) are refused next to fix
// multisphere.)
DeckFiles write_clump_deck(const Scenario& scenario);

// ParaView frames every `every_steps`: kVtkDir/particles_<step>.vtp (XML PolyData) with id,
// type, radius, v, omega, f and c_coord (compute contact/atom: particle neighbours only).
std::string vtk_dump_commands(long every_steps);
// The `fix property/global` lines edinburgh (EEPA) needs beyond the Hertz ones, for unloading
// stiffness k2 = k2_over_k1 k1 on every pair, no adhesion and exponents 1.5
// (core/eepa.hpp).
std::string eepa_property_lines(double k2_over_k1);
// The SJKR line (`cohesionEnergyDensity` on every pair).
std::string cohesion_property_line(double energy_density_j_m3);
// The sub-models of pair_style gran and fix wall/gran for a law, in the order LIGGGHTS takes
// them: "model hertz|edinburgh tangential history [cohesion sjkr] rolling_friction cdt".
std::string contact_model(const ContactLaw& law);

// The Hertz-Mindlin contact material of a deck, types 1 = grain and 2 = wall: the
// `fix property/global` lines youngsModulus and poissonsRatio (per type), coefficientRestitution,
// coefficientFriction and coefficientRollingFriction (per type pair). Every deck's material
// block starts with these lines, and so does the calibrated material's include file.
std::string material_property_lines(const MaterialSet& material);
// The elastic contact model those lines go with: "model hertz tangential history
// rolling_friction cdt" (for pair_style gran and fix wall/gran).
std::string elastic_contact_model();

// The whitelist every piece of user text passes before it may reach a deck.
// Throws ConfigError naming `field` when `text` is not a plain identifier.
std::string checked_identifier(const std::string& text, const std::string& field);

// LIGGGHTS wants prime random seeds above 10000: a distinct one per packing seed and stream.
std::uint64_t prime_seed(std::uint32_t packing_seed, int stream);

// A bounded loop of deck commands: run `chunk` steps until `condition` holds or `max_chunks`
// have run.
std::string run_until(const std::string& label, long chunk, long max_chunks, const std::string& condition);

// Numbers reach decks only through this: full precision, finite or ConfigError.
std::string number(double value, const std::string& field);

}  // namespace graincal::liggghts
