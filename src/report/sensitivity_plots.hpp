#pragma once
// PNG plots of a sensitivity study through gnuplot, each drawn from a data file written beside
// it: Morris mu*-sigma per observable, Sobol first-order and total bars with their bootstrap
// intervals, OAT bars of the relative derivative, heat maps of two-parameter grid sweeps, and
// profile likelihoods with the 95 % threshold.
#include <filesystem>

#include "study/sensitivity_study.hpp"

namespace graincal {

// Writes the plots under dir; returns how many PNGs gnuplot made (0 without gnuplot).
int plot_sensitivity(const SensitivityReport& report, const std::filesystem::path& dir);

}  // namespace graincal
