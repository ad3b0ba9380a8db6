#include "core/flow_record.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace graincal {

namespace {

// Linear interpolation between order statistics (the "R-7" definition of a quantile).
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const double rank = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (rank - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

FlowRecord::FlowRecord(const FlowRecordSettings& settings) : s_(settings) {
  if (!(s_.period_m > 0 && s_.width_m > 0 && s_.depth_m > 0 && s_.bin_size_m > 0 && s_.grain_mass_kg > 0 &&
        s_.grain_volume_m3 > 0 && s_.dead_zone_interval_s > 0 && s_.dead_speed_fraction > 0))
    throw std::logic_error("FlowRecord: every setting must be positive");
  nx_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(s_.width_m / s_.bin_size_m)));
  nz_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(s_.period_m / s_.bin_size_m)));
  bin_x_ = s_.width_m / static_cast<double>(nx_);
  bin_z_ = s_.period_m / static_cast<double>(nz_);
  for (auto* v : {&bin_speed_sum_, &bin_speed_count_, &bin_mass_, &bin_momentum_x_, &bin_momentum_z_})
    v->assign(nx_ * nz_, 0.0);
}

double FlowRecord::level_of(double z_unwrapped) const { return std::floor(z_unwrapped / s_.period_m); }

std::size_t FlowRecord::bin_of(const Vec3& p) const {
  const double z = p.z - s_.period_m * std::floor(p.z / s_.period_m);
  const auto ix = std::min(nx_ - 1, static_cast<std::size_t>(std::max(0.0, p.x / bin_x_)));
  const auto iz = std::min(nz_ - 1, static_cast<std::size_t>(std::max(0.0, z / bin_z_)));
  return iz * nx_ + ix;
}

void FlowRecord::add(double time_s, const std::vector<Vec3>& position, const std::vector<Vec3>& velocity) {
  const std::size_t n = position.size();
  if (samples_ == 0) {
    first_time_s_ = time_s;
    first_level_.resize(n);
    crossing_times_s_.assign(n, {});
    for (std::size_t g = 0; g < n; ++g) first_level_[g] = level_of(position[g].z);
    last_level_ = first_level_;
    lowest_level_ = first_level_;
    mark_position_ = position;
    mark_time_s_ = time_s;
  } else {
    if (n != previous_position_.size() || !(time_s > previous_time_s_))
      throw std::logic_error("FlowRecord: samples must keep the grains and move forward in time");
    // Downward crossings of period boundaries since the last sample, interpolated.
    for (std::size_t g = 0; g < n; ++g) {
      const double level = level_of(position[g].z);
      const double z0 = previous_position_[g].z, z1 = position[g].z;
      // A level counts once, the first time the grain falls below it: a grain rattling about a
      // boundary crosses it back and forth, but passes it only once.
      for (double k = std::min(last_level_[g], lowest_level_[g]); k > level; --k) {
        const double boundary = k * s_.period_m;
        const double f = (z0 - boundary) / (z0 - z1);
        crossing_times_s_[g].push_back(previous_time_s_ + f * (time_s - previous_time_s_));
      }
      last_level_[g] = level;
      lowest_level_[g] = std::min(lowest_level_[g], level);
    }
    if (time_s - mark_time_s_ >= s_.dead_zone_interval_s * (1 - 1e-9)) {
      const double dt = time_s - mark_time_s_;
      std::vector<double> speed(n);
      double mean = 0;
      for (std::size_t g = 0; g < n; ++g) {
        speed[g] = norm(position[g] - mark_position_[g]) / dt;
        mean += speed[g];
      }
      mean /= static_cast<double>(n);
      std::size_t slow = 0;
      for (std::size_t g = 0; g < n; ++g) {
        if (speed[g] < s_.dead_speed_fraction * mean) ++slow;
        const std::size_t b = bin_of(mark_position_[g]);
        bin_speed_sum_[b] += speed[g];
        bin_speed_count_[b] += 1;
      }
      dead_fraction_sum_ += static_cast<double>(slow) / static_cast<double>(n);
      mean_speed_sum_ += mean;
      ++intervals_;
      mark_position_ = position;
      mark_time_s_ = time_s;
    }
  }
  double momentum = 0;
  for (std::size_t g = 0; g < n; ++g) {
    momentum -= velocity[g].z;
    const std::size_t b = bin_of(position[g]);
    bin_mass_[b] += s_.grain_mass_kg;
    bin_momentum_x_[b] += s_.grain_mass_kg * velocity[g].x;
    bin_momentum_z_[b] += s_.grain_mass_kg * velocity[g].z;
  }
  sample_time_s_.push_back(time_s);
  sample_flow_kg_s_.push_back(s_.grain_mass_kg * momentum / s_.period_m);
  previous_position_ = position;
  previous_time_s_ = time_s;
  last_time_s_ = time_s;
  ++samples_;
}

void FlowRecord::summarise(DryerResult& r) const {
  if (samples_ < 2) throw std::logic_error("FlowRecord: fewer than two samples");
  const double window = last_time_s_ - first_time_s_;
  const double middle = 0.5 * (first_time_s_ + last_time_s_);
  double all = 0, first = 0, second = 0;
  std::size_t n_first = 0, n_second = 0;
  for (std::size_t k = 0; k < samples_; ++k) {
    all += sample_flow_kg_s_[k];
    if (sample_time_s_[k] < middle) {
      first += sample_flow_kg_s_[k];
      ++n_first;
    } else {
      second += sample_flow_kg_s_[k];
      ++n_second;
    }
  }
  r.mass_flow_kg_s = all / static_cast<double>(samples_);
  r.mass_flow_first_half_kg_s = n_first ? first / static_cast<double>(n_first) : 0;
  r.mass_flow_second_half_kg_s = n_second ? second / static_cast<double>(n_second) : 0;
  double crossings = 0;
  for (std::size_t g = 0; g < first_level_.size(); ++g) crossings += first_level_[g] - last_level_[g];
  r.mass_flow_counted_kg_s = s_.grain_mass_kg * crossings / window;

  std::vector<double> transits;
  TransitTimes& t = r.transit;
  t = TransitTimes{};
  for (const auto& times : crossing_times_s_) {
    if (times.size() < 2) ++t.grains_without_passage;
    for (std::size_t k = 1; k < times.size(); ++k) transits.push_back(times[k] - times[k - 1]);
  }
  std::sort(transits.begin(), transits.end());
  t.passages = transits.size();
  if (!transits.empty()) {
    double sum = 0, sq = 0;
    for (double x : transits) sum += x;
    t.mean_s = sum / static_cast<double>(transits.size());
    for (double x : transits) sq += (x - t.mean_s) * (x - t.mean_s);
    t.sd_s = transits.size() > 1 ? std::sqrt(sq / static_cast<double>(transits.size() - 1)) : 0;
    t.p10_s = quantile(transits, 0.1);
    t.p50_s = quantile(transits, 0.5);
    t.p90_s = quantile(transits, 0.9);
  }
  r.dead_zone_fraction = intervals_ ? dead_fraction_sum_ / static_cast<double>(intervals_) : 0;
  r.mean_grain_speed_m_s = intervals_ ? mean_speed_sum_ / static_cast<double>(intervals_) : 0;

  FlowField& f = r.field;
  f.nx = nx_;
  f.nz = nz_;
  f.bin_x_m = bin_x_;
  f.bin_z_m = bin_z_;
  const std::size_t bins = nx_ * nz_;
  f.velocity_x_m_s.assign(bins, 0);
  f.velocity_z_m_s.assign(bins, 0);
  f.solid_fraction.assign(bins, 0);
  f.mean_grain_speed_m_s.assign(bins, 0);
  const double bin_volume = bin_x_ * bin_z_ * s_.depth_m;
  for (std::size_t b = 0; b < bins; ++b) {
    if (bin_mass_[b] > 0) {
      f.velocity_x_m_s[b] = bin_momentum_x_[b] / bin_mass_[b];
      f.velocity_z_m_s[b] = bin_momentum_z_[b] / bin_mass_[b];
    }
    f.solid_fraction[b] = bin_mass_[b] / s_.grain_mass_kg * s_.grain_volume_m3 / (bin_volume * static_cast<double>(samples_));
    if (bin_speed_count_[b] > 0) f.mean_grain_speed_m_s[b] = bin_speed_sum_[b] / bin_speed_count_[b];
  }
}

}  // namespace graincal
