#pragma once
// The particle-particle forces of a whole half pair list, in passes that vectorise and split
// across threads while giving the same bits as resolve_contact called pair by pair in a plain
// loop, whatever the thread count:
//  1. each thread takes a range of list entries and runs the contact law on all of them, in one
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

// What the passes keep between steps: the list's index structures and the per-entry results.
struct PairForceScratch {
  std::size_t indexed_build = static_cast<std::size_t>(-1);  // NeighborList::builds() indexed
  std::size_t indexed_entries = 0;
  std::size_t indexed_generation = 0;                      // Particles::generation indexed
  std::vector<std::uint32_t> owner;                        // i of each list entry (j: partner)
  std::vector<std::uint32_t> column_start, column_entry;  // entries with q as partner, by owner
  // Per entry, constant while the radii and masses are: R*, m* and 1 / min(ri, rj).
  std::vector<double> reff_m, meff_kg, inv_min_radius_per_m;
  // Per entry, zero where the pair does not touch: force and torques on i, torque on j.
  std::vector<double> fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz, overlap_ratio;
};

// Adds the pair forces and torques to p.f* and p.t*, updates the list's shear history (reset
// where a pair does not touch) and returns the largest overlap / min radius. `threads` > 1
// splits both passes (OpenMP); the result does not depend on it.
double add_pair_forces(const PairCoefficients& c, double dt_s, Particles& p, NeighborList& nl,
                       PairForceScratch& scratch, int threads = 1);

// Pass 1 alone, on one thread: the contact law of every entry, results left in the scratch
// (histories updated). Returns the largest overlap ratio. The benchmarks time it on a packing
// as the ceiling of the whole step: a step can only be as fast as its contact law.
double evaluate_contact_law(const PairCoefficients& c, double dt_s, const Particles& p, NeighborList& nl,
                            PairForceScratch& scratch);

// The same sums as a plain loop over the pairs, one resolve_contact each: the definition the
// passes above must reproduce bit for bit (tests), and the baseline that bench_engines times.
double add_pair_forces_plain(const PairCoefficients& c, double dt_s, Particles& p, NeighborList& nl);

}  // namespace graincal::native
