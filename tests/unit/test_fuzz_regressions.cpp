// Inputs scripts/fuzz.sh found that broke a reader, each kept as a regression test: the reader
// must now refuse them with a clear message (tests/data/fuzz_regressions holds the inputs).
#include <gtest/gtest.h>

#include <string>

#include "core/text_file.hpp"
#include "liggghts/output_parser.hpp"

using namespace graincal;

TEST(FuzzRegressions, ASeriesStageBeyondIntRangeIsRefused) {
  // fuzz_output_parser: stage 1.2e47 was cast to int (undefined behaviour, UBSan).
  const std::string text =
      read_text_file(std::string(GRAINCAL_TEST_DATA) + "/fuzz_regressions/series_stage_out_of_int_range.txt");
  const auto series = liggghts::parse_series(text, "series.txt");
  ASSERT_FALSE(series.has_value());
  EXPECT_EQ(series.error().message,
            "series.txt:10: stage '122222222222222222222222222222222222222222222222' is not a stage number");
  // A fraction is no stage either.
  EXPECT_EQ(liggghts::parse_series("0 2.5 0 0 0 0 0 0 0\n", "s.txt").error().message,
            "s.txt:1: stage '2.5' is not a stage number");
}

TEST(FuzzRegressions, ADumpBodyIdBeyondLongRangeIsRefused) {
  // The same cast in the clump dump's mol column.
  const std::string dump = "ITEM: TIMESTEP\n0\nITEM: ATOMS id type mol x y z radius mass\n1 1 1e300 0 0 0.004 0.004 1e-4\n";
  const auto packing = liggghts::parse_dump(dump, "peak.dump");
  ASSERT_FALSE(packing.has_value());
  EXPECT_EQ(packing.error().message, "peak.dump:4: mol '1e300' is not a body id");
}
