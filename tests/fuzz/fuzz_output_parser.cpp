// libFuzzer target: the parsers of what LIGGGHTS writes (dump, series, log) on arbitrary
// text. They report bad text as a Failure; they must never throw or touch bad memory.
#include <cstddef>
#include <cstdint>
#include <string>

#include "liggghts/output_parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  using namespace graincal::liggghts;
  (void)parse_dump(text, "fuzz.dump");
  (void)parse_series(text, "fuzz.series");
  (void)classify_log(text);
  (void)has_line_starting(text, "GRAINCAL_COMPRESSION_DONE");
  (void)logged_number(text, "GRAINCAL_BED_TOP");
  (void)parse_version(text);
  (void)last_series_time(text);
  return 0;
}
