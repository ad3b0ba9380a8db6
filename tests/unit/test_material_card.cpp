// The calibrated material beside result.json: material_calibrated.toml read back by the
// material reader, material_calibrated.liggghts included by a LIGGGHTS deck, and `calib run`
// taking the calibrated material as it is.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/hash.hpp"
#include "core/version.hpp"
#include "core/text_file.hpp"
#include "io/config.hpp"
#include "liggghts/deck_writer.hpp"
#include "native/engine.hpp"
#include "report/material_card.hpp"
#include "runner/process.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

const std::string kData = GRAINCAL_TEST_DATA;
constexpr double kFittedG = 12345678.901234567;
constexpr double kFittedMu = 0.41234567890123451;
constexpr const char* kTime = "2026-12-03T10:20:30Z";

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The config tests' job, its friction shared by both pairs, and a result as calibrate() would
// leave it: G pinned, the friction not.
struct Fitted {
  CalibrationJob job = load_job_file(kData + "/config/good_job.toml");
  CalibrationResult result;
  Fitted() {
    job.free[1].targets = {"particle_particle.static_friction", "particle_wall.static_friction"};
    ParameterEstimate g;
    g.name = "shear_modulus_pa";
    g.value = kFittedG;
    g.lower_95 = 11e6;
    g.upper_95 = 13.5e6;
    ParameterEstimate mu;
    mu.name = "static_friction";
    mu.value = kFittedMu;
    mu.lower_95 = 0.1;
    mu.upper_95 = 1.0;
    mu.identifiable = false;
    mu.reason = "the curve barely moves with it";
    mu.suggestion = "direct shear box test";
    result.parameters = {g, mu};
  }
};

}  // namespace

TEST(MaterialCard, RoundTripsThroughTheMaterialReaderWithTheFittedValues) {
  const Fitted f;
  const fs::path dir = fresh_dir("graincal-test-material-card");
  const std::string text = material_card_toml(f.job, f.result, kTime);
  write_text_file(dir / kMaterialCardFile, text);
  const MaterialSet in = f.job.tests[0].scenario.material;
  const MaterialSet out = load_material_file(dir / kMaterialCardFile);
  EXPECT_EQ(out.particle.shear_modulus_pa, kFittedG);
  EXPECT_EQ(out.particle_particle.static_friction, kFittedMu);
  EXPECT_EQ(out.particle_wall.static_friction, kFittedMu);
  // Everything else is the job's material.
  EXPECT_EQ(out.name, in.name);
  EXPECT_EQ(out.particle.name, in.particle.name);
  EXPECT_EQ(out.particle.poisson_ratio, in.particle.poisson_ratio);
  EXPECT_EQ(out.particle.density_kg_m3, in.particle.density_kg_m3);
  EXPECT_EQ(out.wall.shear_modulus_pa, in.wall.shear_modulus_pa);
  EXPECT_EQ(out.wall.poisson_ratio, in.wall.poisson_ratio);
  EXPECT_EQ(out.wall.density_kg_m3, in.wall.density_kg_m3);
  EXPECT_EQ(out.particle_particle.restitution, in.particle_particle.restitution);
  EXPECT_EQ(out.particle_particle.rolling_friction, in.particle_particle.rolling_friction);
  EXPECT_EQ(out.particle_wall.restitution, in.particle_wall.restitution);
  EXPECT_EQ(out.particle_wall.rolling_friction, in.particle_wall.rolling_friction);
  // The source keeps the original and appends the provenance.
  const std::string provenance = fmt::format(
      "Calibrated by graincal {} ({}) from job {} (config-test), tests d100 ({}), on {}; fitted: shear_modulus_pa = "
      "{} [11000000, 13500000], static_friction = {} [0.1, 1] (not pinned).",
      graincal_version(), graincal_git_commit(), fs::path(kData + "/config/good_job.toml").lexically_normal().string(),
      fs::path(kData + "/instron/basic.csv").lexically_normal().string(), kTime, kFittedG, kFittedMu);
  EXPECT_EQ(out.source, in.source + "\n" + provenance);
  // Each fitted field says its interval, and NOT PINNED where it is not.
  EXPECT_NE(text.find(fmt::format("shear_modulus_pa = {}  # fitted shear_modulus_pa: 95 % [11000000, 13500000]\n", kFittedG)),
            std::string::npos)
      << text;
  const std::string friction_line = fmt::format(
      "static_friction = {}  # fitted static_friction: 95 % [0.1, 1]; NOT PINNED: the curve barely moves with it; "
      "suggested test: direct shear box test\n",
      kFittedMu);
  const auto first = text.find(friction_line);
  ASSERT_NE(first, std::string::npos) << text;
  EXPECT_NE(text.find(friction_line, first + 1), std::string::npos) << "both pairs' friction lines";
}

TEST(MaterialCard, ASourceWithQuotesBackslashesAndNewlinesSurvives) {
  MaterialSet m = Fitted().job.tests[0].scenario.material;
  m.name = "sun\"flower\\ \"\"\" seed";
  m.source = "\"quoted\" at the start, a backslash \\ and \\n (not a newline),\nthree quotes \"\"\" a tab\tand\r\n"
             "a control \x01 char, unicode \xc2\xb5m, and a trailing quote\"";
  const fs::path dir = fresh_dir("graincal-test-material-escape");
  write_text_file(dir / "m.toml", material_toml(m, {"a comment\nwith a newline"}));
  const MaterialSet out = load_material_file(dir / "m.toml");
  EXPECT_EQ(out.name, m.name);
  EXPECT_EQ(out.source, m.source);
  // An empty source, and a source that starts with a newline.
  for (const char* source : {"", "\nsecond line\n"}) {
    m.source = source;
    write_text_file(dir / "m.toml", material_toml(m));
    EXPECT_EQ(load_material_file(dir / "m.toml").source, source);
  }
}

TEST(MaterialCard, ScenarioTargetsAreListedInAComment) {
  Fitted f;
  f.job.free.push_back({"compliance", {"compliance_m_per_n"}, 0, 1e-6, 1e-7, Scale::linear});
  ParameterEstimate c;
  c.name = "compliance";
  c.value = 2e-8;
  c.lower_95 = 1e-8;
  c.upper_95 = 3e-8;
  f.result.parameters.push_back(c);
  EXPECT_TRUE(is_material_target("particle_wall.static_friction"));
  EXPECT_FALSE(is_material_target("compliance_m_per_n"));
  const std::string text = material_card_toml(f.job, f.result, kTime);
  EXPECT_NE(text.find("\n# Not in this file (a setting of the scenario, not of the material): compliance = 2e-08 "
                      "[1e-08, 3e-08] sets compliance_m_per_n (m/N)\n"),
            std::string::npos)
      << text;
  EXPECT_NE(material_card_liggghts(f.job, f.result, kTime)
                .find("# Not included (a setting of the scenario, not of the contact material): compliance = 2e-08"),
            std::string::npos);
  const fs::path dir = fresh_dir("graincal-test-material-scenario-target");
  write_text_file(dir / kMaterialCardFile, text);
  EXPECT_EQ(load_material_file(dir / kMaterialCardFile).particle.shear_modulus_pa, kFittedG);
}

TEST(MaterialCard, LiggghtsIncludeHasTheFittedValuesAndTheDecksLines) {
  const Fitted f;
  const std::string include = material_card_liggghts(f.job, f.result, kTime);
  const MaterialSet m = calibrated_material(f.job, f.result);
  const std::string youngs = fmt::format("{:.17g}", 2 * kFittedG * (1 + m.particle.poisson_ratio));
  EXPECT_NE(include.find(fmt::format("fix m1 all property/global youngsModulus peratomtype {} {:.17g}\n", youngs,
                                     m.wall.youngs_modulus_pa())),
            std::string::npos)
      << include;
  const std::string mu = fmt::format("{:.17g}", kFittedMu);
  EXPECT_NE(include.find(fmt::format("fix m4 all property/global coefficientFriction peratomtypepair 2 {0} {0} {0} {0}\n", mu)),
            std::string::npos)
      << include;
  EXPECT_NE(include.find("#   pair_style gran model hertz tangential history rolling_friction cdt\n#   pair_coeff * *\n"),
            std::string::npos);
  // The property lines are the decks' own: a deck of the calibrated material carries them unchanged.
  const std::string lines = liggghts::material_property_lines(m);
  EXPECT_EQ(include.substr(include.size() - lines.size()), lines);
  Scenario s = f.job.tests[0].scenario;
  s.material = s.fill_material = m;
  EXPECT_NE(liggghts::write_fill_deck(s).at(liggghts::kDeckName).find(lines), std::string::npos);
}

// A few grains on a plane in a tiny deck that includes the file, as its comments say.
TEST(MaterialCardLiggghts, ATinyDeckIncludingTheFileRuns) {
  if (std::system("command -v liggghts > /dev/null 2>&1") != 0) GTEST_SKIP() << "liggghts is not installed";
  const Fitted f;
  const fs::path dir = fresh_dir("graincal-test-material-include");
  write_text_file(dir / kMaterialIncludeFile, material_card_liggghts(f.job, f.result, kTime));
  const std::string model = liggghts::elastic_contact_model();
  // Two grains resting on the plane with a small overlap and one on top of them: contacts from
  // the first step, so every coefficient is used.
  write_text_file(dir / "in.tiny", fmt::format(R"(atom_style granular
atom_modify map array sort 0 0
boundary f f f
newton off
communicate single vel yes
units si
region box block -0.02 0.02 -0.02 0.02 -0.01 0.03 units box
create_box 2 box
neighbor 0.001 bin
neigh_modify delay 0
hard_particles yes
include {}
pair_style gran {}
pair_coeff * *
timestep 1e-6
create_atoms 1 single -0.004 0.0 0.00398 units box
create_atoms 1 single 0.004 0.0 0.00398 units box
create_atoms 1 single 0.0 0.0 0.0108 units box
set type 1 diameter 0.008 density 759
fix base all wall/gran {} primitive type 2 zplane 0.0
fix integr all nve/sphere
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
run 200
)",
                                                kMaterialIncludeFile, model, model));
  ProcessSpec spec;
  spec.argv = {"liggghts", "-in", "in.tiny", "-log", "log.tiny"};
  spec.work_dir = dir;
  spec.output_path = dir / "screen.txt";
  spec.time_limit_s = 60;
  const ProcessOutcome out = run_process(spec);
  const std::string log = read_text_file(dir / "log.tiny");
  EXPECT_EQ(out.exit_code, 0) << read_text_file(spec.output_path);
  EXPECT_EQ(log.find("ERROR"), std::string::npos) << log;
  EXPECT_NE(log.find("Loop time"), std::string::npos) << log;  // the run finished
}

// `calib run` on a scenario whose material is a written material_calibrated.toml.
TEST(MaterialCardCli, CalibRunTakesTheCalibratedMaterialAsItIs) {
  Fitted f;
  f.result.parameters[0].value = 14e6;  // a plausible sunflower G for a short native run
  const fs::path dir = fresh_dir("graincal-test-material-run");
  write_text_file(dir / kMaterialCardFile, material_card_toml(f.job, f.result, kTime));
  // The CI-scale scenario with its material line pointing at the calibrated file.
  std::string scenario = read_text_file(kData + "/ci_scale/scenario.toml");
  const std::string line = "material = \"../../../data/materials/sunflower.toml\"";
  ASSERT_NE(scenario.find(line), std::string::npos);
  scenario.replace(scenario.find(line), line.size(), fmt::format("material = \"{}\"", kMaterialCardFile));
  write_text_file(dir / "scenario.toml", scenario);
  const std::string command = fmt::format("cd '{}' && '{}' run scenario.toml --engine native --work work > out.json 2> err.txt",
                                          dir.string(), GRAINCAL_CALIB_EXE);
  ASSERT_EQ(std::system(command.c_str()), 0) << read_text_file(dir / "err.txt");
  const auto j = nlohmann::json::parse(read_text_file(dir / "out.json"));
  // The run's folder is the hash of its scenario: the one with the calibrated material.
  Scenario s = load_scenario_file(dir / "scenario.toml");
  EXPECT_EQ(s.material.particle.shear_modulus_pa, 14e6);
  EXPECT_EQ(s.material.particle_wall.static_friction, kFittedMu);
  s.packing_seed = 1;
  EXPECT_EQ(fs::path(j.at("folder").get<std::string>()).filename().string(),
            hash_hex(native::NativeEngine().fingerprint(s)));
  EXPECT_GT(j.at("particle_count").get<int>(), 50);
}
