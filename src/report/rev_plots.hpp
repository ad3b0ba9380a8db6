#pragma once
// The REV study's plots (gnuplot, from the CSV files write_rev_files wrote): sigma_z against
// volumetric strain per run; per thickness along loading, k_x, k_y and the per-step modulus
// with their seed scatter; porosity, E, k_x and k_y against the thickness with theirs.
#include <filesystem>
#include <vector>

#include "study/rev_study.hpp"

namespace graincal {

// The PNGs made in study.job.run_dir (empty where gnuplot is missing or failed).
std::vector<std::filesystem::path> plot_rev_study(const RevStudy& study);

}  // namespace graincal
