#include "liggghts/triaxial_output.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "liggghts/triaxial_deck.hpp"

namespace graincal::liggghts {
namespace {

// Columns of a row (triaxial_deck.hpp: kTriaxialRowColumns).
enum Column : std::size_t { kStep = 0, kLx, kLy, kLz, kSxlo, kSxhi, kSylo, kSyhi, kSzlo, kSzhi, kContacts, kUnbalanced, kOverlap };

}  // namespace

Expected<std::vector<double>> triaxial_isotropic_row(const std::string& log_text, const std::string& log_name) {
  std::istringstream lines(log_text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string key;
    if (!(words >> key)) continue;
    if (key == "GRAINCAL_TRIAXIAL_NO_EQUILIBRIUM")
      return fail(Failure::Kind::engine_error,
                  log_name + ": the servo walls found no isotropic equilibrium within 20 million steps");
    if (key != "GRAINCAL_TRIAXIAL_ISOTROPIC") continue;
    std::vector<double> row;
    for (double v; words >> v;) row.push_back(v);
    if (row.size() != kTriaxialRowColumns || !words.eof())
      return fail(Failure::Kind::parse, fmt::format("{}: the GRAINCAL_TRIAXIAL_ISOTROPIC line holds {} numbers, not {}: '{}'",
                                                    log_name, row.size(), kTriaxialRowColumns, line));
    return row;
  }
  return fail(Failure::Kind::parse, log_name + ": no GRAINCAL_TRIAXIAL_ISOTROPIC line (the run ended before the isotropic state)");
}

Expected<TriaxialResult> triaxial_result_from_outputs(const TriaxialTest& t, const TriaxialPacking& start,
                                                      const TriaxialOutputs& o) {
  if (o.isotropic.size() != kTriaxialRowColumns)
    return fail(Failure::Kind::parse, fmt::format("{}: an isotropic row of {} numbers", o.log_name, o.isotropic.size()));
  for (const auto& row : o.loading)
    if (row.size() != kTriaxialRowColumns)
      return fail(Failure::Kind::parse, fmt::format("{}: a row of {} numbers, not {}", o.series_name, row.size(), kTriaxialRowColumns));
  TriaxialResult r;
  r.particle_count = start.spheres.size();
  r.timestep_s = triaxial_timestep_s(t);
  const std::vector<double>& iso = o.isotropic;
  r.compaction_steps = static_cast<std::size_t>(iso[kStep]);
  double solid = 0, radius_sum = 0, r_min = std::numeric_limits<double>::infinity();
  for (const Sphere& s : start.spheres) {
    solid += 4.0 / 3.0 * std::numbers::pi * s.radius_m * s.radius_m * s.radius_m;
    radius_sum += s.radius_m;
    r_min = std::min(r_min, s.radius_m);
  }
  TriaxialState& st = r.isotropic;
  st.volume_m3 = iso[kLx] * iso[kLy] * iso[kLz];
  st.solid_fraction = solid / st.volume_m3;
  st.contacts = static_cast<std::size_t>(std::lround(iso[kContacts]));
  st.coordination = 2.0 * static_cast<double>(st.contacts) / static_cast<double>(r.particle_count);
  st.mean_radius_m = radius_sum / static_cast<double>(r.particle_count);
  for (int k = 0; k < 3; ++k) st.wall_stress_pa[k] = 0.5 * (iso[kSxlo + 2 * k] + iso[kSxlo + 2 * k + 1]);
  st.unbalanced_force_ratio = iso[kUnbalanced];

  const double end = t.protocol.loading_strain * contact_strain_scale(t);
  TriaxialSeries& out = r.loading;
  double max_overlap = iso[kOverlap];
  long last_step = static_cast<long>(iso[kStep]);
  const auto sample = [&](const std::vector<double>& row) {
    out.axial_strain.push_back((iso[kLz] - row[kLz]) / iso[kLz]);
    out.lateral_strain_x.push_back((iso[kLx] - row[kLx]) / iso[kLx]);
    out.lateral_strain_y.push_back((iso[kLy] - row[kLy]) / iso[kLy]);
    out.axial_stress_pa.push_back(0.5 * (row[kSzlo] + row[kSzhi]));
    out.lateral_stress_x_pa.push_back(0.5 * (row[kSxlo] + row[kSxhi]));
    out.lateral_stress_y_pa.push_back(0.5 * (row[kSylo] + row[kSyhi]));
    max_overlap = std::max(max_overlap, row[kOverlap]);
    last_step = static_cast<long>(row[kStep]);
  };
  sample(iso);
  for (const auto& row : o.loading) {
    if (row[kStep] <= iso[kStep]) continue;
    sample(row);
    if (out.axial_strain.back() >= end) break;
  }
  if (out.axial_strain.back() < end)
    return fail(Failure::Kind::parse, fmt::format("{}: the loading ends at axial strain {:.4g}, short of loading_strain {:.4g} "
                                                  "(the run was cut short)",
                                                  o.series_name, out.axial_strain.back(), end));
  r.loading_steps = static_cast<std::size_t>(last_step) - r.compaction_steps;
  r.max_overlap_ratio = max_overlap / r_min;
  return r;
}

}  // namespace graincal::liggghts
