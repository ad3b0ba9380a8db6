#pragma once
#include <atomic>
#include <filesystem>
#include <memory>
#include <string>

#include "core/engine.hpp"
#include "core/executor.hpp"

namespace graincal {
// "liggghts" or "native"; fills are cached under cache_dir/packings. LIGGGHTS runs go where
// `executor` says (the native engine runs in graincal's own threads and ignores it); cancel
// true ends them (runner/interrupt.hpp).
std::unique_ptr<Engine> make_engine(const std::string& name, int mpi_ranks, const std::filesystem::path& cache_dir,
                                    const ExecutorSettings& executor = {}, const std::atomic<bool>* cancel = nullptr);
}  // namespace graincal
