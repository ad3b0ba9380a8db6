#pragma once
// Pure text-to-data parsers for what the LIGGGHTS decks write.
#include <optional>
#include <string>
#include <vector>

#include "core/chamber.hpp"
#include "core/error.hpp"
#include "core/packing.hpp"
#include "core/result.hpp"

namespace graincal::liggghts {

// The last snapshot of a `dump custom` file with columns x y z radius and mass (or density).
Expected<Packing> parse_dump(const std::string& text, const std::string& source_name);

// Every frame of a `dump custom` file, with the named columns of each atom (values[atom *
// columns.size() + column]), time steps increasing.
struct DumpFrame {
  long step = 0;
  std::size_t atoms = 0;
  std::vector<double> values;
};
Expected<std::vector<DumpFrame>> parse_dump_frames(const std::string& text, const std::string& source_name,
                                                  const std::vector<std::string>& columns);

// The rows of a file of `columns` finite numbers per line ('#' lines are titles), as fix
// ave/time writes them.
Expected<std::vector<std::vector<double>>> parse_numeric_rows(const std::string& text, const std::string& source_name,
                                                             std::size_t columns);

// series.txt as the compression deck writes it (one row per output interval).
Expected<TimeSeries> parse_series(const std::string& text, const std::string& source_name);

// chamber_series.txt as the chamber deck writes it (liggghts/chamber_deck.hpp).
Expected<ChamberSeries> parse_chamber_series(const std::string& text, const std::string& source_name);

// Classifies a finished run from its screen log: an ERROR line, lost atoms, NaN values, or
// a graincal check in the deck. Returns nothing when the log shows no failure.
std::optional<Failure> classify_log(const std::string& log_text);

// True when a line of `text` starts with `marker` (a deck's print output, not its echo).
bool has_line_starting(const std::string& text, const std::string& marker);
// The number after "KEY " on the last line that starts so (the deck's print lines); none if
// no such line holds a finite number.
std::optional<double> logged_number(const std::string& text, const std::string& key);

// The banner's version, e.g. "LIGGGHTS-PUBLIC 3.8.0".
std::string parse_version(const std::string& log_text);

// The simulated time in the last row of a progress file (fill_progress.txt, series.txt), if any.
std::optional<double> last_series_time(const std::string& series_text);

}  // namespace graincal::liggghts
