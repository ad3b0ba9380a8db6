#include "liggghts/dryer_output.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/flow_record.hpp"
#include "liggghts/dryer_deck.hpp"

namespace graincal::liggghts {
namespace {

long whole(double value) { return std::lround(value); }

}  // namespace

Expected<DryerResult> dryer_result_from_outputs(const DryerTest& t, const DryerOutputs& o) {
  const double period = t.channel.height_m(), r = t.grain.member_radius_m, dt = dryer_timestep_s(t);
  const auto bad = [](const std::string& source, const std::string& what) { return fail(Failure::Kind::parse, source + ": " + what); };

  // Each grain's members at the window's start, and the one at its centre.
  const std::size_t mc = kDryerMemberColumns.size();
  if (o.members.values.size() != o.members.atoms * mc) return bad(o.members_name, "the frame is not one of id mol x y z");
  std::map<long, std::vector<std::pair<long, Vec3>>> members;
  for (std::size_t a = 0; a < o.members.atoms; ++a) {
    const double* v = &o.members.values[a * mc];
    members[whole(v[1])].push_back({whole(v[0]), {v[2], v[3], v[4]}});
  }
  std::map<long, long> middle;  // mol -> atom id
  for (auto& [mol, atoms] : members) {
    if (atoms.size() != 3) return bad(o.members_name, fmt::format("grain {} has {} members, not 3", mol, atoms.size()));
    Vec3 mean{0, 0, 0};
    for (auto& [id, p] : atoms) {
      p.z -= period * std::round((p.z - atoms.front().second.z) / period);  // the images nearest the first member
      mean += (1.0 / 3.0) * p;
    }
    const auto centre = std::min_element(atoms.begin(), atoms.end(), [&](const auto& a, const auto& b) {
      return norm(a.second - mean) < norm(b.second - mean);
    });
    // The dump's six digits place a member to 1e-6 m (1e-5 m in a period of metres); the end
    // members stand (aspect - 1) radii from the mean, the centre one at rounding from it.
    if (norm(centre->second - mean) > 0.05 * r)
      return bad(o.members_name, fmt::format("no member of grain {} sits at its centre (nearest {:.3g} m off)", mol,
                                             norm(centre->second - mean)));
    middle[mol] = centre->first;
  }
  const std::size_t grains = middle.size();
  if (grains == 0) return bad(o.members_name, "no grain");
  // The first sample starts the run, the window starts at the second (see the header).
  if (o.flow.size() < 3)
    return bad(o.flow_name, fmt::format("{} sample(s); the window needs two after the first", o.flow.size()));

  std::map<long, std::size_t> index;  // mol -> grain index, in mol order
  for (const auto& [mol, id] : middle) index.emplace(mol, index.size());
  FlowRecordSettings fs;
  fs.period_m = period;
  fs.width_m = t.channel.width_m;
  fs.depth_m = t.channel.depth_m;
  fs.bin_size_m = t.flow.bin_size_m;
  fs.dead_zone_interval_s = t.flow.dead_zone_interval_s;
  fs.dead_speed_fraction = t.flow.dead_speed_fraction;

  const std::size_t fc = kDryerFlowColumns.size();
  std::vector<Vec3> position(grains), velocity(grains), previous(grains);
  std::vector<double> mass(grains);
  std::optional<FlowRecord> record;
  double momentum_first = 0, momentum_last = 0;
  for (std::size_t f = 0; f + 1 < o.flow.size(); ++f) {
    const DumpFrame& frame = o.flow[f + 1];
    const std::string where = fmt::format("{}: step {}", o.flow_name, frame.step);
    if (frame.values.size() != frame.atoms * fc) return bad(where, "the frame is not one of " + fmt::format("{}", fmt::join(kDryerFlowColumns, " ")));
    if (frame.atoms != grains)
      return fail(Failure::Kind::parse, fmt::format("{}: {} grains, the window started with {}", where, frame.atoms, grains));
    std::vector<char> seen(grains, 0);
    double momentum = 0;
    for (std::size_t a = 0; a < frame.atoms; ++a) {
      const double* v = &frame.values[a * fc];
      const long id = whole(v[0]), mol = whole(v[1]);
      const auto it = index.find(mol);
      if (it == index.end()) return fail(Failure::Kind::parse, fmt::format("{}: grain {} was not there at the window's start", where, mol));
      if (id != middle.at(mol))
        return fail(Failure::Kind::parse,
                    fmt::format("{}: grain {} is sampled by atom {}, not by its centre member {}", where, mol, id, middle.at(mol)));
      const std::size_t g = it->second;
      if (seen[g]++) return fail(Failure::Kind::parse, fmt::format("{}: grain {} appears twice", where, mol));
      const Vec3 wrapped{v[2], v[3], v[4]};
      if (!(wrapped.x > -r && wrapped.x < t.channel.width_m + r && wrapped.y > -r && wrapped.y < t.channel.depth_m + r))
        return fail(Failure::Kind::engine_error, fmt::format("{}: grain {} left the channel (x {:.4g}, y {:.4g} m)", where, mol,
                                                             wrapped.x, wrapped.y));
      if (f == 0) {
        position[g] = wrapped;
        mass[g] = v[8];
      } else {
        double dz = wrapped.z - previous[g].z;
        dz -= period * std::round(dz / period);
        if (std::fabs(dz) > 0.4 * period)
          return fail(Failure::Kind::engine_error,
                      fmt::format("{}: grain {} moved {:.3g} m along the period between two samples, too far to tell its "
                                  "image: shorten [flow] sample_interval_s",
                                  where, mol, std::fabs(dz)));
        position[g] = {wrapped.x, wrapped.y, position[g].z + dz};
      }
      previous[g] = wrapped;
      velocity[g] = {v[5], v[6], v[7]};
      momentum += v[8] * v[7];
    }
    if (f == 0) {
      // One template: every grain weighs the same (LIGGGHTS' mass of the template).
      const auto [lo, hi] = std::minmax_element(mass.begin(), mass.end());
      if (!(*lo > 0) || *hi - *lo > 1e-6 * *hi)
        return bad(where, fmt::format("the grains' masses span {:.6g} to {:.6g} kg; one template makes them equal", *lo, *hi));
      fs.grain_mass_kg = *hi;
      fs.grain_volume_m3 = *hi / t.material.particle.density_kg_m3;
      record.emplace(fs);
      momentum_first = momentum;
    }
    momentum_last = momentum;
    record->add(static_cast<double>(frame.step) * dt, position, velocity);
  }

  DryerResult result;
  record->summarise(result);
  const long first = o.flow[1].step, last = o.flow.back().step;
  // The force rows of the window: one per sample interval, each the mean over its steps.
  double steel = 0, smooth = 0, baffles = 0;
  std::size_t rows = 0;
  for (const auto& row : o.forces) {
    if (row.size() != 4) return bad(o.forces_name, "expected rows of step and three forces");
    if (whole(row[0]) <= first || whole(row[0]) > last) continue;
    steel += row[1];
    smooth += row[2];
    baffles += row[3];
    ++rows;
  }
  if (rows != o.flow.size() - 2)
    return bad(o.forces_name, fmt::format("{} rows within the window's steps {} to {}, for {} sample intervals", rows, first, last,
                                          o.flow.size() - 2));
  result.steel_wall_force_z_n = steel / static_cast<double>(rows);
  result.smooth_wall_force_z_n = smooth / static_cast<double>(rows);
  result.baffle_force_z_n = baffles / static_cast<double>(rows);
  for (const auto& row : o.overlaps)
    if (row.size() == 2 && whole(row[0]) >= first && whole(row[0]) <= last)
      result.max_overlap_ratio = std::max(result.max_overlap_ratio, row[1] / r);
  result.grain_count = grains;
  result.grain_mass_kg = fs.grain_mass_kg;
  result.timestep_s = dt;
  result.steps = static_cast<std::size_t>(last);
  result.window_s = static_cast<double>(last - first) * dt;
  result.weight_n = static_cast<double>(grains) * fs.grain_mass_kg * kDryerGravity_m_s2;
  result.momentum_change_z_kg_m_s = momentum_last - momentum_first;
  return result;
}

}  // namespace graincal::liggghts
