// Every LIGGGHTS deck graincal writes for the test suite's and the examples' job and scenario
// files, and every cache key (the scenario JSON and the native fingerprint), hashed and
// compared with tests/data/deck_hashes.txt. The list was recorded before the layer redesign
// (docs/decisions/0001-layers-and-effect-modules.md); a refactoring that changes one byte of a
// deck or of a cache key fails here. A deliberate change of the decks rewrites the list from
// the file this test leaves in its working folder (deck_hashes.actual.txt).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/scenario_json.hpp"
#include "core/text_file.hpp"
#include "io/config.hpp"
#include "liggghts/deck_writer.hpp"
#include "liggghts/impact_deck.hpp"
#include "native/engine.hpp"
#include "support/deck_variants.hpp"
#include "core/parameter_space.hpp"
#include "verify/impact_golden.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = GRAINCAL_SOURCE_DIR;

// A fixed packing for the compression decks: a square lattice of the distribution's radii in
// turn, inside the cylinder up to the fill height (the decks only print its numbers).
Packing lattice_packing(const Scenario& s) {
  Packing p;
  const double r_max = s.sizes.max_radius_m();
  const double pitch = 2.05 * r_max;
  const double inner = s.apparatus.diameter_m / 2 - r_max;
  std::size_t k = 0;
  for (double z = r_max; z + r_max <= s.apparatus.fill_height_m; z += pitch)
    for (double x = -inner; x <= inner; x += pitch)
      for (double y = -inner; y <= inner; y += pitch) {
        if (x * x + y * y > inner * inner) continue;
        const double r = s.sizes.radius_m[k++ % s.sizes.radius_m.size()];
        p.spheres.push_back({x, y, z, r, s.material.particle.density_kg_m3, 0});
      }
  return p;
}

std::string hash_files(const liggghts::DeckFiles& files) {
  std::string all;
  for (const auto& [name, text] : files) all += name + "\n" + text + "\n";
  return hash_hex(all);
}

// Hash lines of one scenario: its decks, its JSON and the native engine's fingerprint. An
// error (a deck the writer refuses) is recorded by its message.
void hash_scenario(const std::string& label, const Scenario& s, std::vector<std::string>& out) {
  const auto record = [&](const std::string& what, const std::function<std::string()>& make) {
    std::string value;
    try {
      value = make();
    } catch (const std::exception& e) {
      value = std::string("error: ") + e.what();
    }
    out.push_back(label + " " + what + " " + value);
  };
  record("scenario_json", [&] { return hash_hex(to_json(s).dump()); });
  record("native_fingerprint", [&] { return hash_hex(native::NativeEngine().fingerprint(s)); });
  if (s.sizes.clumps()) {
    record("clump_deck", [&] { return hash_files(liggghts::write_clump_deck(s)); });
  } else {
    record("fill_deck", [&] { return hash_files(liggghts::write_fill_deck(s)); });
    record("compression_deck", [&] { return hash_files(liggghts::write_compression_deck(s, lattice_packing(s))); });
  }
}

void hash_effect_variants(const std::string& label, const Scenario& base, std::vector<std::string>& out) {
  for (const auto& v : test_support::effect_deck_variants(base)) {
    const std::string variant_label = label + " effect=" + v.label;
    if (v.error.empty()) hash_scenario(variant_label, v.scenario, out);
    else out.push_back(variant_label + " apply_error " + v.error);
  }
}

// The scenarios a job's evaluations write: at the start, the lower and the upper bounds of
// its free parameters, for its first two packing seeds and the first and last perturbation.
void hash_job(const std::string& name, const CalibrationJob& job, std::vector<std::string>& out) {
  const ParameterSpace space(job.free);
  std::vector<std::pair<std::string, std::vector<double>>> points;
  std::vector<double> lower, upper;
  for (const auto& p : job.free) {
    lower.push_back(p.lower);
    upper.push_back(p.upper);
  }
  points.emplace_back("start", space.to_physical(space.start_unit()));
  points.emplace_back("lower", lower);
  points.emplace_back("upper", upper);
  for (std::size_t t = 0; t < job.tests.size(); ++t)
    for (const auto& [point_name, physical] : points) {
      const Scenario base = space.apply(job.tests[t].scenario, physical);
      const std::size_t seeds = std::min<std::size_t>(2, job.packing_seeds.size());
      const int last = base.numerics.perturbation_replicates - 1;
      const std::vector<int> perturbations = last == 0 ? std::vector<int>{0} : std::vector<int>{0, last};
      for (std::size_t k = 0; k < seeds; ++k)
        for (int perturbation : perturbations) {
          Scenario s = base;
          s.packing_seed = job.packing_seeds[k];
          s.perturbation = static_cast<std::uint32_t>(perturbation);
          hash_scenario(fmt::format("{} test={} point={} seed={} perturbation={}", name, job.tests[t].name, point_name,
                                    s.packing_seed, perturbation),
                        s, out);
        }
      // The diagnosis's engine effects at their example values, on the first seed.
      Scenario s = base;
      s.packing_seed = job.packing_seeds.front();
      hash_effect_variants(fmt::format("{} test={} point={}", name, job.tests[t].name, point_name), s, out);
    }
}

std::vector<fs::path> toml_files() {
  std::vector<fs::path> files;
  for (const fs::path& dir : {kSource / "tests" / "data", kSource / "data" / "examples"})
    for (const auto& entry : fs::recursive_directory_iterator(dir))
      if (entry.path().extension() == ".toml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// A job template whose measurement the tests write first (tests/data/*/job.toml), loaded with
// a stand-in measurement and the repository's materials, so that its decks are covered too.
std::optional<CalibrationJob> load_job_template(const fs::path& file) {
  std::string text = read_text_file(file);
  const std::string basic = (kSource / "tests" / "data" / "instron" / "basic.csv").string();
  text = std::regex_replace(text, std::regex("measurement = \"[^\"]*\""), "measurement = \"" + basic + "\"");
  text = std::regex_replace(text, std::regex("material = \"(\\.\\./)+(data/)?materials/"),
                            "material = \"" + (kSource / "data" / "materials").string() + "/");
  const fs::path copy = fs::temp_directory_path() / "graincal-deck-hashes" / file.parent_path().filename() / file.filename();
  fs::create_directories(copy.parent_path());
  std::ofstream(copy) << text;
  try {
    return load_job_file(copy);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::vector<std::string> all_hash_lines() {
  std::vector<std::string> out;
  for (const fs::path& file : toml_files()) {
    const std::string name = fs::relative(file, kSource).string();
    // A job file, else a scenario file, else a job template; a file that is none of them (a
    // material, a broken case) is recorded as such.
    try {
      hash_job(name, load_job_file(file), out);
      continue;
    } catch (const std::exception&) {
      try {
        Scenario s = load_scenario_file(file);
        hash_scenario(name + " scenario", s, out);
        Scenario with_frames = s;
        with_frames.numerics.vtk_output = true;
        hash_scenario(name + " scenario vtk_output", with_frames, out);
        hash_effect_variants(name + " scenario", s, out);
      } catch (const std::exception&) {
        if (const auto job = load_job_template(file)) hash_job(name + " (template)", *job, out);
        else out.push_back(name + " not_a_job");
      }
    }
  }
  for (const auto& name : verify::golden_impact_cases()) {
    const auto gc = verify::load_golden_case(verify::golden_impact_dir() / (name + ".toml"));
    out.push_back("golden_impact " + name + " " + hash_files(liggghts::write_impact_deck(gc.input).files));
  }
  return out;
}

}  // namespace

TEST(DeckHashes, EveryDeckAndCacheKeyIsAsRecorded) {
  const std::vector<std::string> actual = all_hash_lines();
  {
    std::ofstream dump("deck_hashes.actual.txt");
    for (const auto& line : actual) dump << line << "\n";
  }
  std::ifstream in(kSource / "tests" / "data" / "deck_hashes.txt");
  ASSERT_TRUE(in.good()) << "tests/data/deck_hashes.txt is missing";
  // "<label> <hash>" by label: every recorded deck must still be written, byte for byte; a deck
  // that did not exist when the list was recorded (a new file, a new effect) is listed, not
  // compared.
  const auto by_label = [](const std::vector<std::string>& lines) {
    std::map<std::string, std::string> out;
    for (const auto& line : lines) {
      const auto space = line.rfind(' ');
      out[line.substr(0, space)] = line.substr(space + 1);
    }
    return out;
  };
  std::vector<std::string> recorded_lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line.front() != '#') recorded_lines.push_back(line);
  const auto recorded = by_label(recorded_lines), now = by_label(actual);
  std::size_t shown = 0, added = 0;
  for (const auto& [label, hash] : recorded) {
    const auto it = now.find(label);
    if (it != now.end() && it->second == hash) continue;
    if (shown++ < 20) ADD_FAILURE() << label << "\n  recorded: " << hash << "\n  now:      " << (it == now.end() ? "(not written)" : it->second);
  }
  for (const auto& [label, hash] : now)
    if (!recorded.count(label) && added++ < 40) std::cout << "[ new deck ] " << label << " " << hash << "\n";
  EXPECT_EQ(shown, 0u) << shown << " recorded deck(s) changed or no longer written";
  EXPECT_GT(recorded.size(), 100u);  // the list covers the suite, not a handful of decks
}
