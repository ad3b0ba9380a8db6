#pragma once
// The micro-macro study's plots (gnuplot, from micromacro_table.csv): E r / (2 k_n) and nu
// against k_t / k_n, the simulation's points beside the Voigt and best-fit estimates, one
// colour per k_n (the paper's Figs. 1 and 2).
#include <filesystem>
#include <vector>

#include "study/micromacro_study.hpp"

namespace graincal {

// The PNGs made in study.job.run_dir (empty where gnuplot is missing or failed).
std::vector<std::filesystem::path> plot_micromacro_study(const MicroMacroStudy& study);

}  // namespace graincal
