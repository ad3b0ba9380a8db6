#include "numerics/sobol_sequence.hpp"

#include <array>
#include <bit>
#include <random>
#include <stdexcept>
#include <string>

namespace graincal {
namespace {

constexpr int bits = 32;

// Joe-Kuo new-joe-kuo-6.21201, dimensions 2..21: degree s, polynomial coefficient a, m_1..m_s.
struct DirectionSeed {
  unsigned degree;
  std::uint32_t polynomial;
  std::array<std::uint32_t, 7> m;
};
constexpr std::array<DirectionSeed, sobol_max_dimensions - 1> joe_kuo{{
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
}};

// Direction numbers V_1..V_32 of one dimension, scaled to 32 bits (Joe and Kuo 2008, eq. 2-3).
std::array<std::uint32_t, bits> direction_numbers(std::size_t dimension) {
  std::array<std::uint32_t, bits> v{};
  if (dimension == 0) {  // van der Corput: V_j = 2^(32-j)
    for (int j = 0; j < bits; ++j) v[j] = std::uint32_t{1} << (bits - 1 - j);
    return v;
  }
  const DirectionSeed& seed = joe_kuo[dimension - 1];
  const unsigned s = seed.degree;
  for (unsigned j = 0; j < s; ++j) v[j] = seed.m[j] << (bits - 1 - static_cast<int>(j));
  for (unsigned j = s; j < bits; ++j) {
    std::uint32_t value = v[j - s] ^ (v[j - s] >> s);
    for (unsigned l = 1; l < s; ++l)
      if ((seed.polynomial >> (s - 1 - l)) & 1u) value ^= v[j - l];
    v[j] = value;
  }
  return v;
}

}  // namespace

std::vector<std::vector<double>> sobol_points(std::size_t count, std::size_t dimensions,
                                              std::uint64_t digital_shift_seed) {
  if (dimensions == 0 || dimensions > sobol_max_dimensions)
    throw std::invalid_argument("sobol_points: dimensions must be 1.." +
                                std::to_string(sobol_max_dimensions) + ", got " +
                                std::to_string(dimensions));
  if (count > (std::uint64_t{1} << bits))
    throw std::invalid_argument("sobol_points: at most 2^32 points");

  std::vector<std::array<std::uint32_t, bits>> v(dimensions);
  std::vector<std::uint32_t> shift(dimensions, 0);
  std::mt19937_64 rng(digital_shift_seed);
  for (std::size_t d = 0; d < dimensions; ++d) {
    v[d] = direction_numbers(d);
    if (digital_shift_seed != 0) shift[d] = static_cast<std::uint32_t>(rng() >> 32);
  }

  constexpr double scale = 1.0 / 4294967296.0;  // 2^-32
  std::vector<std::vector<double>> points(count, std::vector<double>(dimensions));
  std::vector<std::uint32_t> x(dimensions, 0);
  for (std::size_t n = 0; n < count; ++n) {
    if (n > 0) {
      // Gray-code step: flip with V_c, c = position of the lowest zero bit of n - 1.
      const int c = std::countr_one(static_cast<std::uint64_t>(n - 1));
      for (std::size_t d = 0; d < dimensions; ++d) x[d] ^= v[d][c];
    }
    for (std::size_t d = 0; d < dimensions; ++d) points[n][d] = (x[d] ^ shift[d]) * scale;
  }
  return points;
}

}  // namespace graincal
