#pragma once
// A compact Sobol low-discrepancy sequence (Sobol 1967) with the Joe-Kuo direction numbers
// (S. Joe and F. Y. Kuo, SIAM J. Sci. Comput. 30:2635, 2008; table new-joe-kuo-6.21201),
// generated in Gray-code order (Antonov and Saleev 1979) with 32-bit integers.
#include <cstdint>
#include <vector>

namespace graincal {

// The number of dimensions the built-in direction-number table covers.
inline constexpr std::size_t sobol_max_dimensions = 21;

// The first `count` points of the `dimensions`-dimensional Sobol sequence in [0,1)^d,
// point 0 included (the origin before shifting). A nonzero `digital_shift_seed` XORs every
// coordinate with one random 32-bit word per dimension (a random digital shift, which keeps
// the (t,m,s)-net stratification; Owen 1995); 0 gives the plain sequence.
// Throws std::invalid_argument beyond sobol_max_dimensions or 2^32 points.
std::vector<std::vector<double>> sobol_points(std::size_t count, std::size_t dimensions,
                                              std::uint64_t digital_shift_seed = 0);

}  // namespace graincal
