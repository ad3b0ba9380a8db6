#pragma once
// Half pair list (j > i) from cell lists with a skin, holding each pair's shear history.
// Rebuilt when some particle has moved more than skin/2 since the last build (then no pair
// can have come within contact unseen). History survives a rebuild by matching (i, j).
#include <array>
#include <cstdint>
#include <vector>

#include "native/particles.hpp"

namespace graincal::native {

class NeighborList {
 public:
  explicit NeighborList(double skin_m = 0) : skin_m_(skin_m) {}

  bool needs_rebuild(const Particles& p) const;
  void build(const Particles& p);
  // After Particles::compact with the same mask: drops and renumbers pairs, keeps history.
  void compact(const std::vector<char>& keep);

  double skin_m() const { return skin_m_; }

  // Periodic along z with period length_m (0: bounded): a pair may be found across the period,
  // and shift_z holds, per pair, what to add to z_i - z_j for its nearest image (0 or
  // +-length). The owner (Simulation) brings positions back into [low_m, low_m + length) only
  // just before a build, so the shifts hold until the next one. Throws ConfigError where the
  // period holds fewer than three neighbour cells (a pair would be found twice).
  void set_periodic_z(double low_m, double length_m);
  bool periodic_z() const { return periodic_length_m_ > 0; }
  double periodic_low_m() const { return periodic_low_m_; }
  double periodic_length_m() const { return periodic_length_m_; }
  std::vector<double> shift_z;
  std::size_t builds() const { return builds_; }

  // CSR rows: pairs of i are [row_start[i], row_start[i+1]); partner[k] > i, sorted.
  std::vector<std::uint32_t> row_start, partner;
  // Per pair: shear displacement, and the EEPA law's history (native/normal_edinburgh.hpp).
  std::vector<double> shear_x, shear_y, shear_z;
  std::vector<double> plastic_overlap_m, previous_overlap_m;

 private:
  static constexpr std::size_t kHistoryArrays = 5;
  std::array<std::vector<double>*, kHistoryArrays> history_arrays() {
    return {&shear_x, &shear_y, &shear_z, &plastic_overlap_m, &previous_overlap_m};
  }
  double skin_m_;
  double periodic_low_m_ = 0, periodic_length_m_ = 0;
  std::size_t builds_ = 0;
  std::vector<double> x0_, y0_, z0_;  // positions at the last build
  std::vector<std::uint32_t> cell_of_, cell_start_, cell_items_;  // scratch, kept to reuse
};

}  // namespace graincal::native
