#include "verify/oedometer_crosscheck.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/job.hpp"
#include "core/pair_coefficients.hpp"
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
  SamePackingComparison out;
  if (!s.sizes.clumps()) {
    auto fill_dir = engine.fill(s, {});
    if (!fill_dir) return tl::unexpected(fill_dir.error());
    out.packing_dump = *fill_dir / liggghts::kPackingDump;
  } else {  // the clump deck fills and compresses in one run, and dumps its settled bodies
    out.packing_dump = work_dir / "liggghts" / liggghts::kPackingDump;
  }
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

std::vector<Sphere> column_packing(const Scenario& s, int columns, int layers, double ring_radius_m) {
  const double r = s.sizes.min_radius_m();
  // The piston mesh is a fan of kPistonMeshSegments triangles from the axis; a column under a
  // facet's middle touches one triangle, never an edge or the apex.
  const double facet = 2 * std::numbers::pi / liggghts::kPistonMeshSegments;
  const int step = liggghts::kPistonMeshSegments / columns;
  std::vector<Sphere> out;
  for (int c = 0; c < columns; ++c) {
    const double angle = (0.5 + step * c) * facet;
    for (int k = 0; k < layers; ++k)
      out.push_back({ring_radius_m * std::cos(angle), ring_radius_m * std::sin(angle), r + 2 * r * k, r,
                     s.material.particle.density_kg_m3, 0});
  }
  return out;
}

double column_piston_z_m(const Scenario& s, int columns, int layers, double force_n, double peak_force_n) {
  const MaterialSet& m = s.material;
  const double r = s.sizes.min_radius_m();
  const double weight = m.particle.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r * r * r * 9.81;
  // Hertz: F = 4/3 E* sqrt(R*) delta^1.5; a wall contact has R* = r, two equal spheres r / 2.
  const double k_wall = 4.0 / 3.0 * mix_pair(m.particle, m.wall, m.particle_wall).youngs_eff_pa * std::sqrt(r);
  const double k_pair = 4.0 / 3.0 * mix_pair(m.particle, m.particle, m.particle_particle).youngs_eff_pa * std::sqrt(r / 2);
  const double lambda_p = s.contact_plasticity_ratio, cohesion = s.cohesion_energy_density_j_m3;
  const auto overlap = [&](double k1, double load, double peak_load, bool wall) {
    if (lambda_p > 0 && peak_load > 0) {
      const double k2 = k1 / (1 - lambda_p);
      return std::pow(load / k2 + lambda_p * peak_load / k1, 2.0 / 3.0);
    }
    if (cohesion == 0) return std::pow(load / k1, 2.0 / 3.0);
    // SJKR: k1 delta^1.5 - k A(delta) = load, A = pi (2 R delta - delta^2) on a wall and
    // pi (R delta - delta^2 / 4) between two equal spheres; bisection (Hertz outgrows k A).
    const auto excess = [&](double d) {
      const double area = wall ? std::numbers::pi * (2 * r * d - d * d) : std::numbers::pi * (r * d - d * d / 4);
      return k1 * std::pow(d, 1.5) - cohesion * area - load;
    };
    double lo = 0, hi = r;
    for (int i = 0; i < 200; ++i) (excess(0.5 * (lo + hi)) > 0 ? hi : lo) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
  };
  double z = 2 * r * layers;
  const double f = force_n / columns, f_peak = peak_force_n / columns;
  for (int k = 0; k <= layers; ++k) {  // k = 0: piston contact; k = layers: base contact
    const bool wall = k == 0 || k == layers;
    const double above = k * weight;    // the spheres above contact k
    z -= overlap(wall ? k_wall : k_pair, f + above, peak_force_n > 0 ? f_peak + above : 0, wall);
  }
  return z;
}

Expected<ColumnComparison> compare_on_columns(const Scenario& s, int columns, int layers, double ring_radius_m,
                                              const liggghts::LiggghtsOptions& options, const fs::path& work_dir) {
  const std::vector<Sphere> spheres = column_packing(s, columns, layers, ring_radius_m);
  const liggghts::LiggghtsEngine engine(options);
  ColumnComparison out;
  auto ligg = engine.compress(s, Packing{spheres}, work_dir / "liggghts", {});
  if (!ligg) return tl::unexpected(ligg.error());
  out.liggghts = std::move(*ligg);
  std::vector<native::Sphere> packing;
  for (const Sphere& p : spheres) packing.push_back({p.x_m, p.y_m, p.z_m, p.radius_m});
  try {
    out.native = native::run_oedometer_from_packing(s, packing, {}, {}, native::PackingSettle::like_liggghts_deck);
  } catch (const std::exception& e) {
    return fail(Failure::Kind::engine_error, fmt::format("native run on the columns: {}", e.what()));
  }
  out.nrmse = curve_nrmse(s, out.liggghts, out.native);
  const auto heights = [&](const SimulationResult& r) {
    const auto& z = r.series.piston_z_m;
    const auto& f = r.series.piston_force_n;
    const double peak_force = *std::max_element(f.begin(), f.end());
    return ColumnComparison::Heights{*std::min_element(z.begin(), z.end()), z.back(),
                                     column_piston_z_m(s, columns, layers, peak_force),
                                     column_piston_z_m(s, columns, layers, f.back(), peak_force)};
  };
  out.liggghts_heights = heights(out.liggghts);
  out.native_heights = heights(out.native);
  return out;
}

}  // namespace graincal::verify
