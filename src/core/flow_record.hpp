#pragma once
// The observables of a periodic gravity flow (the dryer channel, core/dryer.hpp) from samples
// of its grains: positions with z unwrapped (where a grain would be without the period) and
// velocities, equal grains. Pure arithmetic on the samples: the engine only feeds them.
//  - mass flow from momentum: through any cross-section of a period of height H, the mean
//    downward flux is (1/H) sum m (-v_z) (the flux integrated over the height), averaged
//    over the samples; and from counting: grains crossing a period boundary downward (a level
//    k H of unwrapped z), times m, over the window.
//  - transit times: the time between a grain's first crossings of successive levels (one
//    period's height), each interpolated linearly between the two samples around it.
//  - dead zones: every dead_zone_interval_s, each grain's mean speed over the interval (its
//    displacement / interval); the fraction of grains below dead_speed_fraction x the mean
//    over the grains, averaged over the intervals.
//  - the field: mass-weighted mean velocity (x, z) and solid fraction per bin of the plane x-z
//    (y averaged), and the grains' mean interval speed per bin.
#include <cstddef>
#include <vector>

#include "core/dryer.hpp"
#include "numerics/vec3.hpp"

namespace graincal {

struct FlowRecordSettings {
  double period_m = 0;          // H
  double width_m = 0;           // bins span x in [0, width)
  double depth_m = 0;           // the slab's thickness (solid fraction)
  double bin_size_m = 0;        // bins of about this size that tile width x H exactly
  double grain_mass_kg = 0;
  double grain_volume_m3 = 0;
  double dead_zone_interval_s = 0;
  double dead_speed_fraction = 0;
};

class FlowRecord {
 public:
  explicit FlowRecord(const FlowRecordSettings& settings);
  // One sample; every call has the same grains in the same order, times increasing.
  void add(double time_s, const std::vector<Vec3>& position_unwrapped_m, const std::vector<Vec3>& velocity_m_s);
  // Fills the flow observables of `result` (mass flows, mean speed, dead-zone fraction,
  // transit times, field); throws std::logic_error with fewer than two samples.
  void summarise(DryerResult& result) const;

 private:
  FlowRecordSettings s_;
  std::size_t nx_ = 0, nz_ = 0;
  double bin_x_ = 0, bin_z_ = 0;
  std::size_t bin_of(const Vec3& position) const;
  double level_of(double z_unwrapped) const;

  std::size_t samples_ = 0;
  double first_time_s_ = 0, last_time_s_ = 0;
  std::vector<double> sample_time_s_, sample_flow_kg_s_;
  std::vector<Vec3> previous_position_;
  double previous_time_s_ = 0;
  std::vector<double> first_level_, last_level_, lowest_level_;
  std::vector<std::vector<double>> crossing_times_s_;  // per grain
  // Dead zones: the positions at the last interval mark.
  std::vector<Vec3> mark_position_;
  double mark_time_s_ = 0;
  std::size_t intervals_ = 0;
  double dead_fraction_sum_ = 0, mean_speed_sum_ = 0;
  std::vector<double> bin_speed_sum_, bin_speed_count_;
  // Field sums over the samples.
  std::vector<double> bin_mass_, bin_momentum_x_, bin_momentum_z_;
};

}  // namespace graincal
