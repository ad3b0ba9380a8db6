// The micro-macro study at full size (data/examples/micromacro/job.toml: 5500 grains, 100 kPa,
// k_n 9 and 34 kN/m, k_t / k_n 0.1 to 1.0; native kernel, about 16 minutes on 2 cores) against
// what an elastic network must do: every isotropic state carries its walls' stress through its
// contacts, no specimen is stiffer than the Voigt estimate of its own contacts (uniform strain
// is an upper bound of a spring network's stiffness; sliding only softens it), and stiffer
// tangential springs give a stiffer assembly that expands less (both formulas' trend). The
// same checks on LIGGGHTS (`--engine liggghts`, from the native run's jammed gas; about 30
// minutes), but the contact stress, which its deck does not measure.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "io/micromacro_job.hpp"
#include "study/micromacro_study.hpp"

using namespace graincal;

namespace {

void expect_an_elastic_network(const std::string& engine) {
  MicroMacroJob job =
      load_micromacro_job(std::filesystem::path(GRAINCAL_SOURCE_DIR) / "data" / "examples" / "micromacro" / "job.toml");
  job.engine = engine;
  job.run_dir = std::filesystem::temp_directory_path() / ("graincal_micromacro_full_size_" + engine);
  const MicroMacroStudy study = run_micromacro_study(job, [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
  std::printf("%s", format_micromacro_study(study).c_str());
  ASSERT_EQ(study.failed, 0u);
  for (const MicroMacroCase& c : study.cases) {
    const TriaxialState& s = c.result.isotropic;
    // tests/unit/test_native_triaxial.cpp: the unbalanced forces leave about 1 % at most.
    if (engine == "native") {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.contact_stress_pa[k] / s.wall_stress_pa[k], 1, 0.02) << c.run.folder;
    }
    EXPECT_LT(c.measured.youngs_modulus_pa, c.voigt.youngs_modulus_pa) << c.run.folder;
  }
  const std::size_t ratios = job.stiffness_ratios.size();
  for (std::size_t k = 0; k < job.normal_stiffnesses_n_per_m.size(); ++k) {
    const MicroMacroCase& softest = study.cases[k * ratios];
    const MicroMacroCase& stiffest = study.cases[k * ratios + ratios - 1];
    EXPECT_GT(stiffest.measured.youngs_modulus_pa, 1.5 * softest.measured.youngs_modulus_pa);
    EXPECT_LT(stiffest.measured.poisson_ratio, softest.measured.poisson_ratio - 0.1);
  }
}

}  // namespace

TEST(MicroMacroFullSize, NoSpecimenIsStifferThanItsVoigtBound) { expect_an_elastic_network("native"); }

TEST(MicroMacroFullSize, NoLiggghtsSpecimenIsStifferThanItsVoigtBound) { expect_an_elastic_network("liggghts"); }
