#include "verify/oedometer_crosscheck.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/job.hpp"
#include "analysis/objective.hpp"
#include "liggghts/deck_writer.hpp"
#include "native/oedometer.hpp"

namespace graincal::verify {
namespace fs = std::filesystem;
namespace {

TestCase reference_test(const Scenario& s, const SimulationResult& reference) {
  TestCase t;
  t.name = "crosscheck";
  t.measured = simulated_curve(reference, s.compliance_m_per_n);
  t.measured_is_synthetic = true;
  t.scenario = s;
  return t;
}

// Root mean square over both branches of a per-grid-point quantity, normalised by scale.
double branch_rms(const TestComparison& cmp, const auto& value) {
  double sum = 0;
  std::size_t count = 0;
  for (const BranchComparison* b : {&cmp.loading, &cmp.unloading})
    for (std::size_t g = 0; g < b->force_n.size(); ++g) {
      const double v = value(*b, g) / cmp.scale_m;
      sum += v * v;
      ++count;
    }
  return count ? std::sqrt(sum / static_cast<double>(count)) : 0;
}

}  // namespace

double curve_nrmse(const Scenario& s, const SimulationResult& a, const SimulationResult& b) {
  const std::vector<std::vector<SimulationResult>> replicates(1, std::vector<SimulationResult>{b});
  return evaluate_objective({reference_test(s, a)}, replicates, ObjectiveSettings{}).nrmse;
}

Expected<SamePackingComparison> compare_same_packing(const Scenario& s, const liggghts::LiggghtsOptions& options,
                                                     const fs::path& work_dir) {
  const liggghts::LiggghtsEngine engine(options);
  auto fill_dir = engine.fill(s, {});
  if (!fill_dir) return tl::unexpected(fill_dir.error());
  SamePackingComparison out;
  out.packing_dump = *fill_dir / liggghts::kPackingDump;
  auto ligg = engine.run(s, work_dir / "liggghts", {});
  if (!ligg) return tl::unexpected(ligg.error());
  out.liggghts = std::move(*ligg);
  try {
    out.native = native::run_oedometer_from_packing(s, native::read_liggghts_dump(out.packing_dump), {}, {},
                                                    native::PackingSettle::like_liggghts_deck);
  } catch (const std::exception& e) {
    return fail(Failure::Kind::engine_error, fmt::format("native run on {}: {}", out.packing_dump.string(), e.what()));
  }
  out.nrmse = curve_nrmse(s, out.liggghts, out.native);
  return out;
}

Expected<IndependentFillComparison> compare_independent_fills(const Scenario& s,
                                                              const liggghts::LiggghtsOptions& options,
                                                              const std::vector<std::uint32_t>& seeds,
                                                              const fs::path& work_dir) {
  if (seeds.size() < 2) return fail(Failure::Kind::engine_error, "independent fills need at least two seeds");
  const liggghts::LiggghtsEngine engine(options);
  IndependentFillComparison out;
  out.seeds = seeds;
  for (const std::uint32_t seed : seeds) {
    Scenario sc = s;
    sc.packing_seed = seed;
    auto ligg = engine.run(sc, work_dir / fmt::format("liggghts_seed{}", seed), {});
    if (!ligg) return tl::unexpected(ligg.error());
    out.liggghts.push_back(std::move(*ligg));
    try {
      out.native.push_back(native::run_oedometer(sc, {}));
    } catch (const std::exception& e) {
      return fail(Failure::Kind::engine_error, fmt::format("native run, seed {}: {}", seed, e.what()));
    }
  }
  // One grid for both: that of the first LIGGGHTS curve (the objective aligns every curve at
  // the grid's first loading force).
  const std::vector<TestCase> tests{reference_test(s, out.liggghts.front())};
  const ObjectiveValue l = evaluate_objective(tests, {out.liggghts}, ObjectiveSettings{});
  const ObjectiveValue nv = evaluate_objective(tests, {out.native}, ObjectiveSettings{});
  const TestComparison& cl = l.tests.front();
  const TestComparison& cn = nv.tests.front();
  const auto& other = [&](const BranchComparison& b) -> const BranchComparison& {
    return &b == &cl.loading ? cn.loading : cn.unloading;
  };
  out.mean_difference_nrmse =
      branch_rms(cl, [&](const BranchComparison& b, std::size_t g) { return other(b).mean_m[g] - b.mean_m[g]; });
  out.liggghts_scatter_nrmse = branch_rms(cl, [](const BranchComparison& b, std::size_t g) { return b.scatter_m[g]; });
  out.native_scatter_nrmse = branch_rms(cn, [](const BranchComparison& b, std::size_t g) { return b.scatter_m[g]; });
  const double n = static_cast<double>(seeds.size());
  out.band_nrmse = 2 * std::sqrt((std::pow(out.liggghts_scatter_nrmse, 2) + std::pow(out.native_scatter_nrmse, 2)) / n);
  return out;
}

}  // namespace graincal::verify
