#include "study/dryer_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/text_file.hpp"
#include "liggghts/dryer_deck.hpp"
#include "liggghts/engine.hpp"
#include "study/liggghts_frames.hpp"
#include "native/dryer.hpp"
#include "native/vtk_output.hpp"

namespace graincal {
namespace {

namespace fs = std::filesystem;

// Bump when the native dryer run's results change.
constexpr const char* kNativeEngine = "native graincal-dryer-1";
// Bump when the LIGGGHTS dryer deck or what is read from it changes.
constexpr const char* kLiggghtsGeneration = "graincal-dryer-deck-1";

DryerTest case_test(const DryerJob& job, double wall, double particle) {
  DryerTest t = job.base;
  t.grain_wall_friction = wall;
  t.particle_friction = particle;
  return t;
}

// A transit statistic, or "-" where no grain completed a passage.
std::string seconds_or_dash(double seconds, const TransitTimes& t, const char* format) {
  return t.passages ? fmt::format(fmt::runtime(format), seconds) : std::string("-");
}

double baffle_share(const DryerResult& r) { return r.weight_n > 0 ? r.baffle_force_z_n / r.weight_n : 0; }

}  // namespace

DryerRunner make_dryer_runner(const std::string& engine) {
  if (engine == "native")
    return {kNativeEngine, [](const DryerTest&) { return std::string(); },
            [](const DryerTest& t, const fs::path& dir, const std::function<void(const std::string&)>& progress) {
              return native::run_dryer(t, dir, progress);
            }};
  if (engine == "liggghts") {
    auto liggghts = std::make_shared<liggghts::LiggghtsEngine>(liggghts::LiggghtsOptions{});
    return {fmt::format("liggghts {} {}", liggghts->version(), kLiggghtsGeneration),
            [](const DryerTest& t) {
              std::string text;
              for (const auto& [name, contents] : liggghts::write_dryer_deck(t)) text += name + "\n" + contents;
              return "deck " + hash_hex(text) + "\n";
            },
            [liggghts](const DryerTest& t, const fs::path& dir, const std::function<void(const std::string&)>& progress) {
              auto result = liggghts->run_dryer(t, dir, progress);
              if (!result) throw std::runtime_error(result.error().message);
              write_liggghts_pvd(dir / "vtk", result->timestep_s);
              native::write_dryer_channel_vtk(t, *result, dir / "vtk");
              return *result;
            }};
  }
  throw ConfigError(fmt::format("engine '{}' is not 'native' or 'liggghts'", engine));
}

std::string DryerCase::name() const { return fmt::format("wall{:g}_particle{:g}", grain_wall_friction, particle_friction); }

DryerSweep run_dryer_sweep(const DryerJob& job, const std::function<void(const std::string&)>& progress) {
  const DryerRunner runner = make_dryer_runner(job.engine);
  DryerSweep sweep;
  sweep.job = job;
  sweep.engine = runner.engine;
  std::vector<KeptRun> runs;
  for (double particle : job.particle_frictions)
    for (double wall : job.wall_frictions) {
      DryerCase c;
      c.grain_wall_friction = wall;
      c.particle_friction = particle;
      KeptRun run;
      run.key = to_json(case_test(job, wall, particle)).dump(1) + "\nengine " + runner.engine + "\n" +
                runner.fingerprint(case_test(job, wall, particle));
      run.folder = job.run_dir / "cases" / fmt::format("{}_{}", c.name(), hash_hex(run.key).substr(0, 8));
      sweep.cases.push_back(c);
      runs.push_back(run);
    }
  KeptRunTally tally(runs.size(), job.parallel_runs);
  // Lines come from the workers' cases and from the batch: one at a time.
  std::mutex lines;
  const auto say = [&](const std::string& line) {
    std::lock_guard lock(lines);
    progress(line);
  };
  KeptRunHooks hooks;
  hooks.accept = [&](std::size_t i, const nlohmann::json& json) {
    DryerCase& c = sweep.cases[i];
    c.result = dryer_result_from_json(json);
    return c.result.grain_count > 0 && std::isfinite(c.result.mass_flow_kg_s);
  };
  hooks.simulate = [&](std::size_t i) {
    const DryerCase& c = sweep.cases[i];
    // The case's own progress lines (simulated time, share done, time left), as its engine gives them.
    std::function<void(const std::string&)> case_progress;
    if (progress) case_progress = say;
    return to_json(runner.run(case_test(job, c.grain_wall_friction, c.particle_friction), runs[i].folder, case_progress));
  };
  hooks.finished = [&](std::size_t i) {
    const KeptRun& run = runs[i];
    const DryerCase& c = sweep.cases[i];
    tally.finished(run);
    if (!progress) return;
    const DryerResult& r = c.result;
    const std::string what =
        run.ok ? fmt::format("{:.1f} g/s, dead zones {:.1f} %, median transit {} s (CV {}){}", 1e3 * r.mass_flow_kg_s,
                             100 * r.dead_zone_fraction, seconds_or_dash(r.transit.p50_s, r.transit, "{:.3f}"),
                             seconds_or_dash(r.transit.coefficient_of_variation(), r.transit, "{:.2f}"),
                             run.reused ? " (reused)" : fmt::format(" ({:.0f} s)", r.wall_time_s))
               : "FAILED: " + run.error;
    say(fmt::format("[sweep] {}/{} wall friction {:g}, particle friction {:g}: {}; {:.0f} s elapsed, about {:.0f} s left",
                         tally.done(), runs.size(), c.grain_wall_friction, c.particle_friction, what, tally.elapsed_s(), tally.left_s()));
  };
  run_kept(runs, job.parallel_runs, hooks);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    sweep.cases[i].run = runs[i];
    if (runs[i].reused) ++sweep.reused;
    else ++sweep.simulated;
    if (!runs[i].ok) ++sweep.failed;
  }
  sweep.wall_time_s = tally.elapsed_s();
  return sweep;
}

nlohmann::json DryerSweep::to_json() const {
  nlohmann::json cases_json = nlohmann::json::array();
  for (const DryerCase& c : cases) {
    nlohmann::json j = {{"grain_wall_friction", c.grain_wall_friction}, {"particle_friction", c.particle_friction},
                        {"folder", c.run.folder.string()}, {"ok", c.run.ok}, {"reused", c.run.reused}};
    if (!c.run.ok) {
      j["error"] = c.run.error;
    } else {
      const DryerResult& r = c.result;
      j.update({{"grain_count", r.grain_count}, {"mass_flow_kg_s", r.mass_flow_kg_s},
                {"mass_flow_counted_kg_s", r.mass_flow_counted_kg_s},
                {"mass_flow_halves_kg_s", {r.mass_flow_first_half_kg_s, r.mass_flow_second_half_kg_s}},
                {"mean_grain_speed_m_s", r.mean_grain_speed_m_s}, {"dead_zone_fraction", r.dead_zone_fraction},
                {"transit", {{"passages", r.transit.passages}, {"grains_without_passage", r.transit.grains_without_passage},
                             {"mean_s", r.transit.mean_s}, {"sd_s", r.transit.sd_s},
                             {"coefficient_of_variation", r.transit.coefficient_of_variation()},
                             {"p10_s", r.transit.p10_s}, {"p50_s", r.transit.p50_s}, {"p90_s", r.transit.p90_s}}},
                {"weight_carried",
                 {{"baffles", baffle_share(r)},
                  {"steel_wall", r.weight_n > 0 ? r.steel_wall_force_z_n / r.weight_n : 0},
                  {"frictionless_walls", r.weight_n > 0 ? r.smooth_wall_force_z_n / r.weight_n : 0}}},
                {"max_overlap_ratio", r.max_overlap_ratio}, {"steps", r.steps}, {"wall_time_s", r.wall_time_s}});
    }
    cases_json.push_back(j);
  }
  return {{"name", job.name},          {"engine", engine},          {"apparatus", "dryer_channel"},
          {"cases", cases_json},       {"simulated_runs", simulated}, {"reused_runs", reused},
          {"failed_runs", failed},     {"wall_time_s", wall_time_s}};
}

std::string format_dryer_sweep(const DryerSweep& s) {
  const DryerChannel& ch = s.job.base.channel;
  std::string out = fmt::format(
      "dryer sweep '{}' ({}, channel {:g} x {:g} mm, {} baffles of {:g} mm at {:g} deg every {:g} mm): {} cases ({} simulated, "
      "{} reused, {} failed) in {:.0f} s\n",
      s.job.name, s.engine, 1e3 * ch.width_m, 1e3 * ch.depth_m, ch.baffle_count, 1e3 * ch.baffle_length_m, ch.baffle_angle_deg,
      1e3 * ch.baffle_spacing_m, s.cases.size(), s.simulated, s.reused, s.failed, s.wall_time_s);
  out += fmt::format("{:>6} {:>6} {:>6} | {:>9} {:>9} {:>8} | {:>7} {:>9} | {:>7} {:>7} {:>7} {:>5} {:>6}\n", "wall", "grain",
                     "grains", "flow g/s", "counted", "speed", "dead %", "baffles %", "t10 s", "t50 s", "t90 s", "CV", "stuck");
  for (const DryerCase& c : s.cases) {
    if (!c.run.ok) {
      out += fmt::format("{:>6g} {:>6g}  failed: {}\n", c.grain_wall_friction, c.particle_friction, c.run.error);
      continue;
    }
    const DryerResult& r = c.result;
    const TransitTimes& t = r.transit;
    out += fmt::format("{:>6g} {:>6g} {:>6} | {:>9.2f} {:>9.2f} {:>8.4f} | {:>7.2f} {:>9.1f} | {:>7} {:>7} {:>7} {:>5} {:>6}\n",
                       c.grain_wall_friction, c.particle_friction, r.grain_count, 1e3 * r.mass_flow_kg_s,
                       1e3 * r.mass_flow_counted_kg_s, r.mean_grain_speed_m_s, 100 * r.dead_zone_fraction,
                       100 * baffle_share(r), seconds_or_dash(t.p10_s, t, "{:.3f}"), seconds_or_dash(t.p50_s, t, "{:.3f}"),
                       seconds_or_dash(t.p90_s, t, "{:.3f}"), seconds_or_dash(t.coefficient_of_variation(), t, "{:.2f}"),
                       t.grains_without_passage);
  }
  out += "flow: from the grains' momentum (counted: grains crossing the period's bottom); speed: the mean grain's, m/s; dead: "
         "grains below " + fmt::format("{:g}", s.job.base.flow.dead_speed_fraction) +
         " of it; baffles: the share of the weight the baffles carry (the steel wall the rest); t10/t50/t90: transit times "
         "through one period; stuck: grains without a complete passage\n";
  return out;
}

void write_dryer_sweep_files(const DryerSweep& s) {
  const fs::path dir = s.job.run_dir;
  fs::create_directories(dir / "fields");
  write_text_file(dir / "sweep.json", s.to_json().dump(2) + "\n");
  std::string table =
      "grain_wall_friction,particle_friction,ok,grain_count,mass_flow_kg_s,mass_flow_counted_kg_s,mass_flow_first_half_kg_s,"
      "mass_flow_second_half_kg_s,mean_grain_speed_m_s,dead_zone_fraction,transit_passages,grains_without_passage,"
      "transit_mean_s,transit_sd_s,transit_cv,transit_p10_s,transit_p50_s,transit_p90_s,max_overlap_ratio,"
      "baffle_weight_share\n";
  for (const DryerCase& c : s.cases) {
    if (!c.run.ok) {
      table += fmt::format("{},{},0{}\n", c.grain_wall_friction, c.particle_friction, std::string(17, ','));
      continue;
    }
    const DryerResult& r = c.result;
    const TransitTimes& t = r.transit;
    table += fmt::format("{},{},1,{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", c.grain_wall_friction, c.particle_friction,
                         r.grain_count, r.mass_flow_kg_s, r.mass_flow_counted_kg_s, r.mass_flow_first_half_kg_s,
                         r.mass_flow_second_half_kg_s, r.mean_grain_speed_m_s, r.dead_zone_fraction, t.passages,
                         t.grains_without_passage, t.mean_s, t.sd_s, t.coefficient_of_variation(), t.p10_s, t.p50_s, t.p90_s,
                         r.max_overlap_ratio, baffle_share(r));
    const FlowField& f = r.field;
    std::string field = "x_m,z_m,velocity_x_m_s,velocity_z_m_s,solid_fraction,mean_grain_speed_m_s\n";
    for (std::size_t iz = 0; iz < f.nz; ++iz)
      for (std::size_t ix = 0; ix < f.nx; ++ix) {
        const std::size_t b = iz * f.nx + ix;
        field += fmt::format("{},{},{},{},{},{}\n", (static_cast<double>(ix) + 0.5) * f.bin_x_m,
                             (static_cast<double>(iz) + 0.5) * f.bin_z_m, f.velocity_x_m_s[b], f.velocity_z_m_s[b],
                             f.solid_fraction[b], f.mean_grain_speed_m_s[b]);
      }
    write_text_file(dir / "fields" / (c.name() + ".csv"), field);
  }
  write_text_file(dir / "sweep_table.csv", table);
}

}  // namespace graincal
