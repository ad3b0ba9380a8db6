#include "native/neighbor_list.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "numerics/error.hpp"

namespace graincal::native {

void NeighborList::set_periodic_z(double low_m, double length_m) {
  periodic_low_m_ = low_m;
  periodic_length_m_ = length_m;
  x0_.clear();  // the next step builds the list with the period
}

bool NeighborList::needs_rebuild(const Particles& p) const {
  if (x0_.size() != p.size()) return true;
  const double limit_sq = 0.25 * skin_m_ * skin_m_;  // (skin/2)^2
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i], dz = p.z[i] - z0_[i];
    if (dx * dx + dy * dy + dz * dz > limit_sq) return true;
  }
  return false;
}

void NeighborList::build(const Particles& p) {
  ++builds_;
  const std::size_t n = p.size();
  std::vector<std::uint32_t> old_start = std::move(row_start), old_partner = std::move(partner);
  const auto histories = history_arrays();
  std::array<std::vector<double>, kHistoryArrays> old_history;
  for (std::size_t h = 0; h < kHistoryArrays; ++h) old_history[h] = std::move(*histories[h]);
  row_start.assign(n + 1, 0);
  partner.clear();
  shift_z.clear();
  x0_ = p.x;
  y0_ = p.y;
  z0_ = p.z;
  if (n == 0) return;

  // Cells at least as large as the longest neighbour distance: 27 cells cover all pairs.
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  const double cell = 2 * rmax + skin_m_;
  const auto [xmin, xmax] = std::minmax_element(p.x.begin(), p.x.end());
  const auto [ymin, ymax] = std::minmax_element(p.y.begin(), p.y.end());
  const auto [zmin, zmax] = std::minmax_element(p.z.begin(), p.z.end());
  auto cells_along = [&](double a, double b) {
    return static_cast<int>(std::floor((b - a) / cell)) + 1;
  };
  const bool periodic = periodic_z();
  const double period = periodic_length_m_;
  int nc[3] = {cells_along(*xmin, *xmax), cells_along(*ymin, *ymax), cells_along(*zmin, *zmax)};
  double cell_size[3] = {cell, cell, cell};
  double lo[3] = {*xmin, *ymin, *zmin};
  if (periodic) {
    // Whole cells across the period, each at least `cell` high.
    nc[2] = static_cast<int>(std::floor(period / cell));
    if (nc[2] < 3)
      throw ConfigError(fmt::format("a periodic length of {} m holds fewer than three neighbour cells of {} m (2 r_max + skin)",
                                    period, cell));
    cell_size[2] = period / nc[2];
    lo[2] = periodic_low_m_;
  }
  const std::size_t ncells = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
  auto coord = [&](double v, int d) {
    if (periodic && d == 2) v -= period * std::floor((v - lo[2]) / period);
    return std::max(0, std::min(static_cast<int>((v - lo[d]) / cell_size[d]), nc[d] - 1));
  };

  // Counting sort of particles into cells.
  cell_of_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t c =
        (static_cast<std::size_t>(coord(p.z[i], 2)) * nc[1] + coord(p.y[i], 1)) * nc[0] +
        coord(p.x[i], 0);
    cell_of_[i] = static_cast<std::uint32_t>(c);
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) cell_items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  for (std::size_t i = 0; i < n; ++i) {
    const int cx = coord(p.x[i], 0), cy = coord(p.y[i], 1), cz = coord(p.z[i], 2);
    const std::size_t first = partner.size();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx, y = cy + dy;
          const int z = periodic ? (cz + dz + nc[2]) % nc[2] : cz + dz;
          if (x < 0 || y < 0 || z < 0 || x >= nc[0] || y >= nc[1] || z >= nc[2]) continue;
          const std::size_t c = (static_cast<std::size_t>(z) * nc[1] + y) * nc[0] + x;
          for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
            const std::uint32_t j = cell_items_[k];
            if (j <= i) continue;
            if (p.body[i] >= 0 && p.body[i] == p.body[j]) continue;  // members of one rigid body
            const double ddx = p.x[i] - p.x[j], ddy = p.y[i] - p.y[j];
            double ddz = p.z[i] - p.z[j];
            const double shift = periodic ? -period * std::round(ddz / period) : 0.0;
            ddz += shift;
            const double cut = p.radius[i] + p.radius[j] + skin_m_;
            if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) {
              partner.push_back(j);
              if (periodic) shift_z.push_back(shift);
            }
          }
        }
    if (periodic) {
      // Sort the row and its shifts together (a pair has one image within reach).
      std::vector<std::pair<std::uint32_t, double>> row;
      for (std::size_t k = first; k < partner.size(); ++k) row.emplace_back(partner[k], shift_z[k]);
      std::sort(row.begin(), row.end());
      for (std::size_t k = first; k < partner.size(); ++k) std::tie(partner[k], shift_z[k]) = row[k - first];
    }
    std::sort(partner.begin() + static_cast<std::ptrdiff_t>(first), partner.end());
    row_start[i + 1] = static_cast<std::uint32_t>(partner.size());
  }

  // Carry the history over: both rows are sorted, so a merge finds the surviving pairs.
  for (auto* h : histories) h->assign(partner.size(), 0);
  if (old_start.size() == n + 1) {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t a = old_start[i], b = row_start[i];
      while (a < old_start[i + 1] && b < row_start[i + 1]) {
        if (old_partner[a] < partner[b]) {
          ++a;
        } else if (partner[b] < old_partner[a]) {
          ++b;
        } else {
          for (std::size_t h = 0; h < kHistoryArrays; ++h) (*histories[h])[b] = old_history[h][a];
          ++a;
          ++b;
        }
      }
    }
  }
}

void NeighborList::compact(const std::vector<char>& keep) {
  const std::size_t n_old = keep.size();
  std::vector<std::uint32_t> new_index(n_old, 0);
  std::uint32_t count = 0;
  for (std::size_t i = 0; i < n_old; ++i)
    if (keep[i]) new_index[i] = count++;
  std::vector<std::uint32_t> start{0}, part;
  std::vector<double> shifts;
  const auto histories = history_arrays();
  std::array<std::vector<double>, kHistoryArrays> kept;
  for (std::size_t i = 0; i < n_old; ++i) {
    if (!keep[i]) continue;
    for (std::uint32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
      if (!keep[partner[k]]) continue;
      part.push_back(new_index[partner[k]]);  // order-preserving: rows stay sorted
      if (periodic_z()) shifts.push_back(shift_z[k]);
      for (std::size_t h = 0; h < kHistoryArrays; ++h) kept[h].push_back((*histories[h])[k]);
    }
    start.push_back(static_cast<std::uint32_t>(part.size()));
  }
  row_start = std::move(start);
  partner = std::move(part);
  shift_z = std::move(shifts);
  for (std::size_t h = 0; h < kHistoryArrays; ++h) *histories[h] = std::move(kept[h]);
  x0_.clear();  // forces a rebuild, which merges this history in
}

}  // namespace graincal::native
