#pragma once
// The particle-particle forces of a whole half pair list, in passes that vectorise and split
// across threads while giving the same bits as resolve_contact called pair by pair in a plain
// loop, whatever the thread count:
//  0. the contact list: the pair list's entries that can touch before it is next rebuilt
//     (within the contact skin, a fraction of the list's skin; rebuilt when some particle has
//     moved far enough that a pair left out could close), with their histories;
//  1. each thread takes a range of contact-list entries and runs the contact law on all of them, in one
//     loop the compiler vectorises (with AVX2 gathers where the CPU has them), masking out the
//     pairs that do not touch instead of branching;
//  2. each thread takes a range of particles and sums its forces in the order of the plain
//     loop: first the entries where it is the partner (by increasing owner), then its own row.
#include <cstdint>
#include <vector>

#include "core/pair_coefficients.hpp"
#include "native/neighbor_list.hpp"
#include "native/particles.hpp"

namespace graincal::native {

// The contact skin: the pair-list entries within this fraction of the list's skin of touching
// form the contact list that the passes run on (docs/decisions/0006-native-pair-kernel.md).
inline constexpr double kContactSkinFraction = 0.1;

// What the passes keep between steps: the contact list (the pair list's entries that may touch
// before it is rebuilt, in the pair list's order) and the per-entry results.
struct PairForceScratch {
  std::size_t indexed_build = static_cast<std::size_t>(-1);  // NeighborList::builds() indexed
  std::size_t indexed_entries = 0;
  std::size_t indexed_generation = 0;                      // Particles::generation indexed
  std::size_t contact_list_builds = 0;                     // how often the list was built
  std::vector<double> x0, y0, z0;                          // positions when the list was built
  std::vector<std::uint32_t> owner, partner, pair_entry;   // i, j and the pair list's entry
  std::vector<std::uint32_t> row_start;                    // CSR rows by owner
  std::vector<std::uint32_t> column_start, column_entry;  // entries with q as partner, by owner
  // Per entry, constant while the radii and masses are: R*, m* and 1 / min(ri, rj); the
  // periodic image shift (NeighborList::shift_z, 0 when bounded).
  std::vector<double> reff_m, meff_kg, inv_min_radius_per_m, shift_z;
  // Per entry: the histories (NeighborList's, copied back after each pass).
  std::vector<double> shear_x, shear_y, shear_z, plastic_overlap_m, previous_overlap_m;
  // Per entry, zero where the pair does not touch: force and torques on i, torque on j.
  std::vector<double> fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz, overlap_ratio;
};

// Adds the pair forces and torques to p.f* and p.t*, updates the list's shear history (reset
// where a pair does not touch) and returns the largest overlap / min radius. `threads` > 1
// splits both passes (OpenMP); the result does not depend on it.
double add_pair_forces(const PairCoefficients& c, double dt_s, Particles& p, NeighborList& nl,
                       PairForceScratch& scratch, int threads = 1);

// Pass 1 alone, on one thread: the contact law of every contact-list entry, results left in
// the scratch (histories updated). Returns the largest overlap ratio. The benchmarks time it on a packing
// as the ceiling of the whole step: a step can only be as fast as its contact law.
double evaluate_contact_law(const PairCoefficients& c, double dt_s, const Particles& p, NeighborList& nl,
                            PairForceScratch& scratch);

// The same sums as a plain loop over the pairs, one resolve_contact each: the definition the
// passes above must reproduce bit for bit (tests), and the baseline that bench_engines times.
double add_pair_forces_plain(const PairCoefficients& c, double dt_s, Particles& p, NeighborList& nl);

}  // namespace graincal::native
