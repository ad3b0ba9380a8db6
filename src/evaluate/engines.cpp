#include "evaluate/engines.hpp"

#include "core/error.hpp"
#include "liggghts/engine.hpp"
#include "native/engine.hpp"

namespace graincal {
std::unique_ptr<Engine> make_engine(const std::string& name, int mpi_ranks, const std::filesystem::path& cache_dir,
                                    const ExecutorSettings& executor, const std::atomic<bool>* cancel) {
  if (name == "liggghts")
    return std::make_unique<liggghts::LiggghtsEngine>(liggghts::LiggghtsOptions{
        "liggghts", mpi_ranks, std::filesystem::absolute(cache_dir) / "packings", executor, cancel});
  // A native run's cores are its threads (the same bits for any count).
  if (name == "native") return std::make_unique<native::NativeEngine>(native::KernelOptions{mpi_ranks});
  throw ConfigError("unknown engine '" + name + "' (expected liggghts or native)");
}
}  // namespace graincal
