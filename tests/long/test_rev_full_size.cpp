// The pea REV study at full size (data/examples/pea_rev/job.toml: 120 mm box, thicknesses 8,
// 21, 33 and 44 mm, five packing seeds each; native kernel, about 5 minutes on 2 cores) against
// what the walls must do: every run balances its forces, and the thinnest specimen (one grain
// thick) is looser and presses its walls of normal y less than the thickest, beyond the seed
// scatter, so that it cannot be representative.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "io/rev_job.hpp"
#include "numerics/statistics.hpp"
#include "study/rev_study.hpp"

using namespace graincal;

TEST(RevFullSize, TheThinnestSpecimenIsNotRepresentative) {
  RevJob job = load_rev_job(std::filesystem::path(GRAINCAL_SOURCE_DIR) / "data" / "examples" / "pea_rev" / "job.toml");
  job.run_dir = std::filesystem::temp_directory_path() / "graincal_rev_full_size";
  const RevStudy study = run_rev_study(job, make_chamber_runner("native"), [](const std::string& line) {
    std::fprintf(stderr, "%s\n", line.c_str());
  });
  std::printf("%s", format_rev_study(study).c_str());
  ASSERT_EQ(study.failed, 0u);
  for (const RevRun& r : study.runs)
    EXPECT_LT(r.observables.peak_force_balance_error, 0.02) << r.folder;  // tests/unit/test_native_chamber.cpp
  const RevDecision& d = study.decision;
  const std::size_t last = d.thicknesses_m.size() - 1;
  const auto quantity = [&](const std::string& key) -> const RevQuantity& {
    for (const RevQuantity& q : d.quantities)
      if (q.key == key) return q;
    throw std::runtime_error("no quantity " + key);
  };
  const RevQuantity& porosity = quantity("porosity");
  const RevQuantity& k_y = quantity("k_y");
  EXPECT_GT(porosity.statistics[0].mean, porosity.statistics[last].mean);
  EXPECT_LT(porosity.p_value[0], 0.05);
  EXPECT_LT(k_y.statistics[0].mean, k_y.statistics[last].mean);
  EXPECT_LT(k_y.p_value[0], 0.05);
  EXPECT_GT(d.first_representative, 0u);
}
