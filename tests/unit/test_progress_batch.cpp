// Long batches say how far they are: a batch of three or more simulations prints a line per
// finished run with the count and the time left; a cached run and a batch of two print none.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "evaluate/evaluator.hpp"
#include "evaluate/progress.hpp"
#include "native/reference_materials.hpp"
#include "analytic_engine.hpp"

using namespace graincal;

namespace {

std::vector<Scenario> scenarios(std::size_t count) {
  std::vector<Scenario> out;
  for (std::size_t k = 0; k < count; ++k) {
    Scenario s = native::sunflower_benchmark_scenario(100);
    s.packing_seed = static_cast<std::uint32_t>(k + 1);
    out.push_back(s);
  }
  return out;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(ProgressBatch, ABatchOfFourPrintsEachRunWithTheTimeLeft) {
  const auto dir = std::filesystem::temp_directory_path() / "graincal_progress_batch";
  std::filesystem::remove_all(dir);
  fakes::AnalyticEngine engine;
  std::ostringstream out;
  ProgressBoard board(out, 1e9);
  Evaluator evaluator(engine, dir, 1, &board);
  evaluator.run_all(scenarios(4));
  const std::string text = out.str();
  EXPECT_EQ(count(text, "batch: "), 4u) << text;
  EXPECT_NE(text.find("batch: 1 of 4 simulations done, ~"), std::string::npos) << text;
  EXPECT_NE(text.find("batch: 4 of 4 simulations done\n"), std::string::npos) << text;  // nothing left
  // Again: every run from the cache, no batch lines; a batch of two prints none either.
  std::ostringstream again;
  ProgressBoard quiet_board(again, 1e9);
  Evaluator cached(engine, dir, 1, &quiet_board);
  cached.run_all(scenarios(4));
  cached.run_all({scenarios(6)[4], scenarios(6)[5]});
  EXPECT_EQ(count(again.str(), "batch: "), 0u) << again.str();
}
