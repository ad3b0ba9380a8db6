#pragma once
// The dryer sweep's plots (gnuplot, from sweep_table.csv and fields/<case>.csv): mass flow,
// dead-zone fraction and transit-time spread against wall friction, one line per particle
// friction; and each case's binned velocity field (speed as colour, arrows).
#include <filesystem>
#include <vector>

#include "study/dryer_sweep.hpp"

namespace graincal {

// The PNGs made in sweep.job.run_dir and its fields/ (empty where gnuplot is missing or failed).
std::vector<std::filesystem::path> plot_dryer_sweep(const DryerSweep& sweep);

}  // namespace graincal
