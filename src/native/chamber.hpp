#pragma once
// The cuboid chamber test on the native kernel (seeds/pea_rev_uniaxial_compression_brief.md):
// pour against a side wall, level, settle, lid down to the target pressure, lid back up.
#include <filesystem>

#include "core/chamber.hpp"
#include "native/oedometer.hpp"

namespace graincal::native {

// work_dir: VTK frames (particles after the fill, at the peak and at the end, with a .pvd) go
// to work_dir/vtk; empty path: no files. Throws ConfigError for a chamber the grains do not fit
// and std::runtime_error for a run that fails (the wall time limit, grains escaping).
ChamberResult run_chamber(const ChamberTest& test, const std::filesystem::path& work_dir,
                          const ProgressFn& on_progress = {}, const KernelOptions& kernel = {});

// The random non-overlapping column the pour starts from: centres over the pour's part of the
// width and the whole thickness, from the floor up.
std::vector<Sphere> insert_chamber_column(const ChamberTest& test);

}  // namespace graincal::native
