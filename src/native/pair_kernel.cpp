#include "native/pair_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "native/contact.hpp"

namespace graincal::native {

namespace {

// The pair constants of one entry, in the operations the plain loop uses.
double effective_radius(double ri, double rj) { return ri * rj / (ri + rj); }
double effective_mass(double mi, double mj) { return mi * mj / (mi + mj); }
double inverse_min_radius(double ri, double rj) { return 1.0 / std::min(ri, rj); }

// The contact list: the pair-list entries whose gap was below the contact skin when it was
// built, with their own owner, partner, image shift, pair constants and histories, so that
// the contact law streams through contiguous arrays and skips the pairs that cannot touch
// (docs/decisions/0006-native-pair-kernel.md: 43 % of the pair list does not touch). A pair
// left out had a gap of at least the contact skin; it closes by at most twice the largest
// displacement since, so it cannot touch while that stays below kContactSkinMargin of the
// skin: the list is rebuilt before it could. Rebuilt too with the pair list and when the
// particles change. A pair left out does not touch now, so its history is cleared, as the
// plain loop clears an open pair's.
constexpr double kContactSkinMargin = 0.9;  // 10 % of the skin for rounding, far above it

double contact_skin_m(const NeighborList& nl) { return kContactSkinFraction * nl.skin_m(); }

bool contact_list_holds(const Particles& p, const NeighborList& nl, const PairForceScratch& s) {
  const std::size_t n = p.size();
  if (s.indexed_build != nl.builds() || s.indexed_entries != nl.partner.size() || s.row_start.size() != n + 1 ||
      s.indexed_generation != p.generation)
    return false;
  double max_displacement_sq = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = p.x[i] - s.x0[i], dy = p.y[i] - s.y0[i], dz = p.z[i] - s.z0[i];
    max_displacement_sq = std::max(max_displacement_sq, dx * dx + dy * dy + dz * dz);
  }
  const double allowed = 0.5 * kContactSkinMargin * contact_skin_m(nl);
  return max_displacement_sq < allowed * allowed;
}

void build_contact_list(const Particles& p, NeighborList& nl, PairForceScratch& s) {
  const std::size_t n = p.size();
  ++s.contact_list_builds;
  s.indexed_build = nl.builds();
  s.indexed_entries = nl.partner.size();
  s.indexed_generation = p.generation;
  s.x0 = p.x;
  s.y0 = p.y;
  s.z0 = p.z;
  for (auto* v : {&s.owner, &s.partner, &s.pair_entry}) v->clear();
  for (auto* v : {&s.shift_z, &s.shear_x, &s.shear_y, &s.shear_z, &s.plastic_overlap_m, &s.previous_overlap_m,
                  &s.reff_m, &s.meff_kg, &s.inv_min_radius_per_m})
    v->clear();
  s.row_start.assign(n + 1, 0);
  const double skin = contact_skin_m(nl);
  for (std::size_t i = 0; i < n; ++i) {
    s.row_start[i] = static_cast<std::uint32_t>(s.owner.size());
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::uint32_t j = nl.partner[k];
      const double shift = nl.periodic_z() ? nl.shift_z[k] : 0.0;
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j] + shift;
      if (std::sqrt(dx * dx + dy * dy + dz * dz) - (p.radius[i] + p.radius[j]) >= skin) {
        nl.shear_x[k] = nl.shear_y[k] = nl.shear_z[k] = 0;
        nl.plastic_overlap_m[k] = nl.previous_overlap_m[k] = 0;
        continue;
      }
      s.owner.push_back(static_cast<std::uint32_t>(i));
      s.partner.push_back(j);
      s.pair_entry.push_back(k);
      s.shift_z.push_back(shift);
      s.shear_x.push_back(nl.shear_x[k]);
      s.shear_y.push_back(nl.shear_y[k]);
      s.shear_z.push_back(nl.shear_z[k]);
      s.plastic_overlap_m.push_back(nl.plastic_overlap_m[k]);
      s.previous_overlap_m.push_back(nl.previous_overlap_m[k]);
      s.reff_m.push_back(effective_radius(p.radius[i], p.radius[j]));
      s.meff_kg.push_back(effective_mass(p.mass[i], p.mass[j]));
      s.inv_min_radius_per_m.push_back(inverse_min_radius(p.radius[i], p.radius[j]));
    }
  }
  const std::size_t m = s.owner.size();
  s.row_start[n] = static_cast<std::uint32_t>(m);
  s.column_start.assign(n + 1, 0);
  for (std::size_t k = 0; k < m; ++k) ++s.column_start[s.partner[k] + 1];
  for (std::size_t q = 0; q < n; ++q) s.column_start[q + 1] += s.column_start[q];
  s.column_entry.resize(m);
  std::vector<std::uint32_t> fill(s.column_start.begin(), s.column_start.end() - 1);
  for (std::size_t k = 0; k < m; ++k)  // k increases with the owner: columns come out by owner
    s.column_entry[fill[s.partner[k]]++] = static_cast<std::uint32_t>(k);
  for (auto* v : {&s.fx, &s.fy, &s.fz, &s.tix, &s.tiy, &s.tiz, &s.tjx, &s.tjy, &s.tjz, &s.overlap_ratio})
    v->resize(m);
}

void refresh_contact_list(const Particles& p, NeighborList& nl, PairForceScratch& s) {
  if (!contact_list_holds(p, nl, s)) build_contact_list(p, nl, s);
}

// The contact list's histories back into the pair list, which keeps them across its rebuilds
// and is what the rest of the simulation reads. Only the EEPA law changes its normal history.
void store_histories(const PairCoefficients& c, NeighborList& nl, const PairForceScratch& s, std::size_t begin,
                     std::size_t end) {
  for (std::size_t t = begin; t < end; ++t) {
    const std::uint32_t k = s.pair_entry[t];
    nl.shear_x[k] = s.shear_x[t];
    nl.shear_y[k] = s.shear_y[t];
    nl.shear_z[k] = s.shear_z[t];
  }
  if (!c.plastic()) return;
  for (std::size_t t = begin; t < end; ++t) {
    const std::uint32_t k = s.pair_entry[t];
    nl.plastic_overlap_m[k] = s.plastic_overlap_m[t];
    nl.previous_overlap_m[k] = s.previous_overlap_m[t];
  }
}

// The contact laws a loop is instantiated for: Hertz, Hertz with SJKR cohesion, EEPA (with its
// per-pair history), linear springs.
enum class Law { hertz, hertz_sjkr, eepa, hooke };

// The contact law of entries [begin, end), touching or not (whether two grains touch is a coin
// flip to the branch predictor, so every entry is computed and the open ones masked out): the
// loop the compiler vectorises. The AVX2 clone (with gathers) is chosen at run time where the
// CPU has it; FMA contraction is off for this file, so every clone gives the same bits.
// Returns the largest overlap / min radius.

// Periodic: the pair's z separation takes the list's image shift (NeighborList::shift_z).
template <Law L, bool Periodic = false>
[[gnu::always_inline]] inline double contact_loop_body(const PairCoefficients& c, double dt_s, const Particles& p,
                                                       PairForceScratch& s, std::size_t begin, std::size_t end) {
  const std::uint32_t* __restrict owner = s.owner.data();
  const std::uint32_t* __restrict partner = s.partner.data();
  const double* __restrict x = p.x.data();
  const double* __restrict y = p.y.data();
  const double* __restrict z = p.z.data();
  const double* __restrict shift_z = Periodic ? s.shift_z.data() : nullptr;
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict vz = p.vz.data();
  const double* __restrict wx = p.wx.data();
  const double* __restrict wy = p.wy.data();
  const double* __restrict wz = p.wz.data();
  const double* __restrict radius = p.radius.data();
  const double* __restrict reff = s.reff_m.data();
  const double* __restrict meff = s.meff_kg.data();
  const double* __restrict inv_min_radius = s.inv_min_radius_per_m.data();
  double* __restrict sx = s.shear_x.data();
  double* __restrict sy = s.shear_y.data();
  double* __restrict sz = s.shear_z.data();
  constexpr bool plastic = L == Law::eepa;
  double* __restrict plastic_overlap = plastic ? s.plastic_overlap_m.data() : nullptr;
  double* __restrict previous_overlap = plastic ? s.previous_overlap_m.data() : nullptr;
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  double* __restrict fz = s.fz.data();
  double* __restrict tix = s.tix.data();
  double* __restrict tiy = s.tiy.data();
  double* __restrict tiz = s.tiz.data();
  double* __restrict tjx = s.tjx.data();
  double* __restrict tjy = s.tjy.data();
  double* __restrict tjz = s.tjz.data();
  double* __restrict ratio = s.overlap_ratio.data();
  double max_ratio = 0;
  // Every output array is its own vector: no entry reads what another writes.
#pragma GCC ivdep
  for (std::size_t t = begin; t < end; ++t) {
    const std::uint32_t i = owner[t], j = partner[t];
    // The same inputs, in the same operations, as the plain pair loop builds.
    double dz = z[i] - z[j];
    if constexpr (Periodic) dz += shift_z[t];
    const Vec3 d{x[i] - x[j], y[i] - y[j], dz};
    const double ri = radius[i], rj = radius[j];
    const double radsum = ri + rj;
    const double rsq = dot(d, d);
    const bool touching = rsq < radsum * radsum;
    const double r = std::sqrt(rsq);
    ContactInput in;
    in.en = (1.0 / r) * d;
    in.overlap_m = radsum - r;
    in.reff_m = reff[t];
    in.meff_kg = meff[t];
    in.cri_m = ri - 0.5 * in.overlap_m;
    in.crj_m = rj - 0.5 * in.overlap_m;
    in.v_rel_m_s = Vec3{vx[i] - vx[j], vy[i] - vy[j], vz[i] - vz[j]};
    in.omega_i = Vec3{wx[i], wy[i], wz[i]};
    in.omega_j = Vec3{wx[j], wy[j], wz[j]};
    Vec3 shear{sx[t], sy[t], sz[t]};
    ContactOutput out;
    if constexpr (plastic) {
      NormalHistory history{plastic_overlap[t], previous_overlap[t]};
      out = resolve_plastic_contact(c, in, dt_s, shear, history);
      plastic_overlap[t] = touching ? history.plastic_overlap_m : 0.0;
      previous_overlap[t] = touching ? history.previous_overlap_m : 0.0;
    } else if constexpr (L == Law::hooke) {
      out = resolve_linear_contact(c, in, dt_s, shear);
    } else if constexpr (L == Law::hertz_sjkr) {
      in.cohesion_area_m2 = sjkr_pair_area_m2(r, ri, rj);
      out = resolve_cohesive_contact(c, in, dt_s, shear);
    } else {
      out = resolve_contact(c, in, dt_s, shear);
    }
    // An open contact has no force, adds nothing to the sums, and its history is reset
    // (surfacesClose).
    sx[t] = touching ? shear.x : 0.0;
    sy[t] = touching ? shear.y : 0.0;
    sz[t] = touching ? shear.z : 0.0;
    fx[t] = touching ? out.force_i.x : 0.0;
    fy[t] = touching ? out.force_i.y : 0.0;
    fz[t] = touching ? out.force_i.z : 0.0;
    tix[t] = touching ? out.torque_i.x : 0.0;
    tiy[t] = touching ? out.torque_i.y : 0.0;
    tiz[t] = touching ? out.torque_i.z : 0.0;
    tjx[t] = touching ? out.torque_j.x : 0.0;
    tjy[t] = touching ? out.torque_j.y : 0.0;
    tjz[t] = touching ? out.torque_j.z : 0.0;
    ratio[t] = touching ? in.overlap_m * inv_min_radius[t] : 0.0;
  }
  for (std::size_t t = begin; t < end; ++t) max_ratio = std::max(max_ratio, ratio[t]);
  return max_ratio;
}

[[gnu::target_clones("avx2", "default")]] double elastic_contact_loop(const PairCoefficients& c, double dt_s,
                                                                   const Particles& p, PairForceScratch& s,
                                                                   std::size_t begin, std::size_t end) {
  return contact_loop_body<Law::hertz>(c, dt_s, p, s, begin, end);
}

[[gnu::target_clones("avx2", "default")]] double cohesive_contact_loop(const PairCoefficients& c, double dt_s,
                                                                   const Particles& p, PairForceScratch& s,
                                                                   std::size_t begin, std::size_t end) {
  return contact_loop_body<Law::hertz_sjkr>(c, dt_s, p, s, begin, end);
}

[[gnu::target_clones("avx2", "default")]] double plastic_contact_loop(const PairCoefficients& c, double dt_s,
                                                                   const Particles& p, PairForceScratch& s,
                                                                   std::size_t begin, std::size_t end) {
  return contact_loop_body<Law::eepa>(c, dt_s, p, s, begin, end);
}

[[gnu::target_clones("avx2", "default")]] double linear_contact_loop(const PairCoefficients& c, double dt_s,
                                                                   const Particles& p, PairForceScratch& s,
                                                                   std::size_t begin, std::size_t end) {
  return contact_loop_body<Law::hooke>(c, dt_s, p, s, begin, end);
}

[[gnu::target_clones("avx2", "default")]] double periodic_elastic_contact_loop(const PairCoefficients& c, double dt_s,
                                                                   const Particles& p, PairForceScratch& s,
                                                                   std::size_t begin, std::size_t end) {
  return contact_loop_body<Law::hertz, true>(c, dt_s, p, s, begin, end);
}

double contact_loop(const PairCoefficients& c, double dt_s, const Particles& p, const NeighborList& nl,
                    PairForceScratch& s, std::size_t begin, std::size_t end) {
  if (nl.periodic_z()) {
    // The one apparatus with a period (the dryer channel) runs Hertz-Mindlin.
    if (c.linear() || c.plastic() || c.cohesive())
      throw std::logic_error("a periodic pair list runs the elastic Hertz law only");
    return periodic_elastic_contact_loop(c, dt_s, p, s, begin, end);
  }
  if (c.linear()) return linear_contact_loop(c, dt_s, p, s, begin, end);
  if (c.plastic()) return plastic_contact_loop(c, dt_s, p, s, begin, end);
  if (c.cohesive()) return cohesive_contact_loop(c, dt_s, p, s, begin, end);
  return elastic_contact_loop(c, dt_s, p, s, begin, end);
}

// Particle q's pair forces, added in the plain loop's order: that loop subtracts an entry's
// force from its partner when it meets the entry (owners below q, in order), and adds q's own
// row, summed from zero, when it reaches q. Contact-list entries that do not touch hold zeros:
// the plain loop skips them, and adding a zero changes no sum.
void sum_particle(std::size_t q, const PairForceScratch& s, Particles& p) {
  // In locals: through p.fx[q] the compiler would store and reload at every entry (it cannot
  // rule out that s.fx aliases it). The same operations in the same order.
  Vec3 column_f{p.fx[q], p.fy[q], p.fz[q]}, column_t{p.tx[q], p.ty[q], p.tz[q]};
  for (std::uint32_t c = s.column_start[q]; c < s.column_start[q + 1]; ++c) {
    const std::uint32_t t = s.column_entry[c];
    column_f.x -= s.fx[t];
    column_f.y -= s.fy[t];
    column_f.z -= s.fz[t];
    column_t.x += s.tjx[t];
    column_t.y += s.tjy[t];
    column_t.z += s.tjz[t];
  }
  p.fx[q] = column_f.x;
  p.fy[q] = column_f.y;
  p.fz[q] = column_f.z;
  p.tx[q] = column_t.x;
  p.ty[q] = column_t.y;
  p.tz[q] = column_t.z;
  Vec3 f{}, t{};
  for (std::uint32_t k = s.row_start[q]; k < s.row_start[q + 1]; ++k) {
    f += Vec3{s.fx[k], s.fy[k], s.fz[k]};
    t += Vec3{s.tix[k], s.tiy[k], s.tiz[k]};
  }
  p.fx[q] += f.x;
  p.fy[q] += f.y;
  p.fz[q] += f.z;
  p.tx[q] += t.x;
  p.ty[q] += t.y;
  p.tz[q] += t.z;
}

}  // namespace

double add_pair_forces(const PairCoefficients& c, double dt_s, Particles& p, NeighborList& nl,
                       PairForceScratch& s, int threads) {
  refresh_contact_list(p, nl, s);
  const std::size_t n = p.size(), m = s.owner.size();
  const int team = std::max(1, threads);
  double max_ratio = 0;
  const auto range = [](std::size_t total, int part, int parts) {
    return total * static_cast<std::size_t>(part) / static_cast<std::size_t>(parts);
  };
#ifdef _OPENMP
#pragma omp parallel num_threads(team) if (team > 1) reduction(max : max_ratio)
#endif
  {
#ifdef _OPENMP
    const int me = omp_get_thread_num(), size = omp_get_num_threads();
#else
    const int me = 0, size = 1;
#endif
    const std::size_t begin = range(m, me, size), end = range(m, me + 1, size);
    max_ratio = std::max(max_ratio, contact_loop(c, dt_s, p, nl, s, begin, end));
    store_histories(c, nl, s, begin, end);
#ifdef _OPENMP
#pragma omp barrier
#endif
    for (std::size_t q = range(n, me, size); q < range(n, me + 1, size); ++q) sum_particle(q, s, p);
  }
  return max_ratio;
}

double evaluate_contact_law(const PairCoefficients& c, double dt_s, const Particles& p, NeighborList& nl,
                            PairForceScratch& s) {
  refresh_contact_list(p, nl, s);
  const double max_ratio = contact_loop(c, dt_s, p, nl, s, 0, s.owner.size());
  store_histories(c, nl, s, 0, s.owner.size());
  return max_ratio;
}

double add_pair_forces_plain(const PairCoefficients& c, double dt_s, Particles& p, NeighborList& nl) {
  double max_ratio = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 xi = p.pos(i), vi = p.vel(i), wi = p.omega(i);
    const double ri = p.radius[i], mi = p.mass[i];
    Vec3 fi{}, ti{};
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::uint32_t j = nl.partner[k];
      Vec3 d = xi - p.pos(j);
      if (nl.periodic_z()) d.z += nl.shift_z[k];
      const double radsum = ri + p.radius[j];
      const double rsq = dot(d, d);
      if (rsq >= radsum * radsum) {
        // surfacesClose: the history of an open contact is reset
        nl.shear_x[k] = nl.shear_y[k] = nl.shear_z[k] = 0;
        nl.plastic_overlap_m[k] = nl.previous_overlap_m[k] = 0;
        continue;
      }
      const double r = std::sqrt(rsq);
      const double rj = p.radius[j], mj = p.mass[j];
      ContactInput in;
      in.en = (1.0 / r) * d;
      in.overlap_m = radsum - r;
      in.reff_m = effective_radius(ri, rj);
      in.meff_kg = effective_mass(mi, mj);
      in.cri_m = ri - 0.5 * in.overlap_m;
      in.crj_m = rj - 0.5 * in.overlap_m;
      in.v_rel_m_s = vi - p.vel(j);
      in.omega_i = wi;
      in.omega_j = p.omega(j);
      if (c.cohesive()) in.cohesion_area_m2 = sjkr_pair_area_m2(r, ri, rj);
      ContactHistory history{{nl.shear_x[k], nl.shear_y[k], nl.shear_z[k]},
                             {nl.plastic_overlap_m[k], nl.previous_overlap_m[k]}};
      const ContactOutput out = resolve_any_contact(c, in, dt_s, history);
      nl.shear_x[k] = history.shear_m.x;
      nl.shear_y[k] = history.shear_m.y;
      nl.shear_z[k] = history.shear_m.z;
      nl.plastic_overlap_m[k] = history.normal.plastic_overlap_m;
      nl.previous_overlap_m[k] = history.normal.previous_overlap_m;
      fi += out.force_i;
      ti += out.torque_i;
      p.fx[j] -= out.force_i.x;
      p.fy[j] -= out.force_i.y;
      p.fz[j] -= out.force_i.z;
      p.tx[j] += out.torque_j.x;
      p.ty[j] += out.torque_j.y;
      p.tz[j] += out.torque_j.z;
      max_ratio = std::max(max_ratio, in.overlap_m * inverse_min_radius(ri, rj));
    }
    p.fx[i] += fi.x;
    p.fy[i] += fi.y;
    p.fz[i] += fi.z;
    p.tx[i] += ti.x;
    p.ty[i] += ti.y;
    p.tz[i] += ti.z;
  }
  return max_ratio;
}

}  // namespace graincal::native
