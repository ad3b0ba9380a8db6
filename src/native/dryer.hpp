#pragma once
// The dryer channel of core/dryer.hpp on the native kernel: 3-sphere wheat grains poured onto
// a temporary floor between the steel wall with its baffles and the frictionless walls, the
// floor removed and z made periodic, then gravity flow, measured once it is steady.
#include <filesystem>
#include <functional>
#include <string>

#include "core/dryer.hpp"
#include "native/simulation.hpp"

namespace graincal::native {

using DryerProgressFn = std::function<void(const std::string&)>;

// The channel's walls on `sim`: the steel wall (x = 0) with the baffles at the wall
// friction, the frictionless wall (x = width) and slab faces (y = 0, depth).
void add_dryer_walls(Simulation& sim, const DryerTest& test);

// work_dir: ParaView files in work_dir/vtk (particle frames with a .pvd, the channel's walls,
// the binned field); empty path: none. Throws ConfigError for a channel that makes no sense
// and std::runtime_error for a run that fails (wall time limit, grains escaping the channel).
// vtk_dir/channel.vtp (the walls and baffles) and vtk_dir/flow_field.vti (the binned field of
// `result`), for a run on either engine.
void write_dryer_channel_vtk(const DryerTest& test, const DryerResult& result, const std::filesystem::path& vtk_dir);

DryerResult run_dryer(const DryerTest& test, const std::filesystem::path& work_dir, const DryerProgressFn& progress = {});

}  // namespace graincal::native
