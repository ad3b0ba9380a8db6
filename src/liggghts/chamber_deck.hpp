#pragma once
// The LIGGGHTS deck of the cuboid chamber test (core/chamber.hpp): the same pour, levelling,
// settling and lid protocol as native/chamber.cpp, in one deck. Pure text generation.
#include "core/chamber.hpp"
#include "liggghts/deck_writer.hpp"

namespace graincal::liggghts {

inline constexpr const char* kChamberSeriesFile = "chamber_series.txt";

// in.deck and lid.stl (the lid is a moving mesh; the floor and the four walls are primitives). The log carries "GRAINCAL_CHAMBER_FILL <grains> <mass kg> <solid m3>" after the
// fill and GRAINCAL_CHAMBER_DONE at the end; chamber_series.txt one row per output interval:
// time, stage, lid z, lid force, base force, the four walls' normal forces (x-, x+, y-, y+),
// the walls' vertical force on the bed, kinetic energy.
DeckFiles write_chamber_deck(const ChamberTest& test);

}  // namespace graincal::liggghts
