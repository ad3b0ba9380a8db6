#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "core/engine.hpp"

namespace graincal {
// "liggghts" or "native"; fills are cached under cache_dir/packings.
std::unique_ptr<Engine> make_engine(const std::string& name, int mpi_ranks, const std::filesystem::path& cache_dir);
}  // namespace graincal
