#include "liggghts/engine.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "core/text_file.hpp"
#include "core/hash.hpp"
#include "core/run_folder.hpp"
#include "core/scenario_json.hpp"
#include "liggghts/chamber_deck.hpp"
#include "liggghts/deck_writer.hpp"
#include "liggghts/dryer_deck.hpp"
#include "liggghts/dryer_output.hpp"
#include "liggghts/output_parser.hpp"
#include "liggghts/triaxial_deck.hpp"
#include "liggghts/triaxial_output.hpp"
#include "runner/launcher.hpp"
#include "runner/process.hpp"

namespace graincal::liggghts {
namespace fs = std::filesystem;
namespace {

// Bump when the decks change in a way their text does not show (none so far).
constexpr const char* kDeckFormat = "graincal-deck-1";
// Bump when what is read from a finished run changes (cache keys of runs, not of fills).
// 2: the bed height of a sphere bed filled by mass is its mean surface (Packing::surface_m).
constexpr const char* kResultFormat = "graincal-result-2";

void write_files(const fs::path& dir, const DeckFiles& files) {
  fs::create_directories(dir);
  for (const auto& [name, text] : files) write_file_atomically(dir / name, text);
}

// One lock per packing hash: parallel evaluations that need the same fill wait for it.
std::mutex& fill_lock(const std::string& key) {
  static std::mutex table_mutex;
  static std::map<std::string, std::mutex> locks;
  std::lock_guard guard(table_mutex);
  return locks[key];
}

}  // namespace

LiggghtsEngine::LiggghtsEngine(LiggghtsOptions options) : options_(std::move(options)) {
  // Under Slurm each run asks for a task per MPI rank (its mpirun runs inside the allocation).
  if (options_.executor.slurm.tasks_per_run <= 0) options_.executor.slurm.tasks_per_run = options_.mpi_ranks;
  launcher_ = make_launcher(options_.executor);
}

std::string LiggghtsEngine::version() const {
  // Parallel evaluations ask at once: probe once, under a lock (a race here once gave one
  // run the version "unknown", hence another cache key, and a needless rerun on resume).
  std::lock_guard guard(version_mutex_);
  if (version_.empty()) {
    // `liggghts -h` prints the banner and exits; the version is part of every cache key.
    const fs::path tmp = fs::temp_directory_path() / fmt::format("graincal-version-{}", ::getpid());
    fs::create_directories(tmp);
    ProcessSpec spec{{options_.executable, "-h"}, tmp, tmp / "out.txt", 30, {}};
    run_process(spec);
    version_ = parse_version(read_text_file(tmp / "out.txt"));
    fs::remove_all(tmp);
  }
  return version_;
}

std::string LiggghtsEngine::fingerprint(const Scenario& scenario) const {
  // The compression deck follows from the scenario and the packing, and the packing from
  // the fill deck; hashing the fill deck and the whole scenario covers both.
  const DeckFiles first = scenario.apparatus.is_chamber() ? write_chamber_deck(chamber_test_of(scenario))
                          : scenario.sizes.clumps()        ? write_clump_deck(scenario)
                                                           : write_fill_deck(scenario);
  return std::string(kDeckFormat) + "\n" + kResultFormat + "\n" + version() + "\n" + first.at(kDeckName) + "\n" +
         to_json(scenario).dump();
}

namespace {

ProcessSpec liggghts_process(const LiggghtsOptions& options, const fs::path& dir, double limit_s) {
  ProcessSpec spec;
  if (options.mpi_ranks > 1) {
    spec.argv = {"mpirun", "-np", std::to_string(options.mpi_ranks), "--oversubscribe", "--bind-to", "none"};
    spec.environment = {{"OMPI_ALLOW_RUN_AS_ROOT", "1"}, {"OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1"},
                        {"OMPI_MCA_btl_vader_single_copy_mechanism", "none"}};
  }
  for (const char* arg : {options.executable.c_str(), "-in", kDeckName, "-log", kLogFile}) spec.argv.push_back(arg);
  spec.work_dir = dir;
  spec.output_path = dir / "screen.txt";
  spec.time_limit_s = limit_s;
  return spec;
}

// Turns a finished process into a failure, if it was one.
std::optional<Failure> check_run(const ProcessOutcome& outcome, const fs::path& dir, const std::string& done_marker,
                                 double limit_s) {
  const std::string log = read_text_file(dir / kLogFile) + "\n" + read_text_file(dir / "screen.txt");
  if (outcome.timed_out)
    return Failure{Failure::Kind::timeout, fmt::format("LIGGGHTS did not finish within {:.0f} s in {}", limit_s, dir.string())};
  // Interrupted or refused runs are not the deck's fault (not remembered by the cache).
  if (outcome.cancelled)
    return Failure{Failure::Kind::not_run, outcome.message.empty()
                                               ? "LIGGGHTS run cancelled (interrupted) in " + dir.string()
                                               : "LIGGGHTS run cut short: " + outcome.message + " (in " + dir.string() + ")"};
  if (outcome.failed_to_start && !outcome.message.empty())  // the launcher's reason: sbatch refused the job
    return Failure{Failure::Kind::not_run, "could not submit LIGGGHTS: " + outcome.message + " (in " + dir.string() + ")"};
  if (outcome.failed_to_start)
    return Failure{Failure::Kind::crashed, "could not start LIGGGHTS (is it installed? see scripts/setup.sh)"};
  if (auto failure = classify_log(log)) {
    failure->message += fmt::format(" (in {})", dir.string());
    return failure;
  }
  if (outcome.signal != 0)
    return Failure{Failure::Kind::crashed, fmt::format("LIGGGHTS was killed by signal {} in {}", outcome.signal, dir.string())};
  if (outcome.exit_code != 0)
    return Failure{Failure::Kind::crashed, fmt::format("LIGGGHTS exited with code {} in {}", outcome.exit_code, dir.string())};
  if (!has_line_starting(log, done_marker))
    return Failure{Failure::Kind::engine_error, fmt::format("LIGGGHTS stopped before {} in {}", done_marker, dir.string())};
  return std::nullopt;
}

}  // namespace

Expected<fs::path> LiggghtsEngine::fill(const Scenario& scenario, const ProgressFn& progress) const {
  const DeckFiles deck = write_fill_deck(scenario);
  const std::string key = hash_hex(std::string(kDeckFormat) + version() + deck.at(kDeckName));
  const fs::path dir = options_.packing_cache_dir / key;
  std::lock_guard guard(fill_lock(key));
  if (fs::exists(dir / "done")) return dir;
  const double limit = scenario.numerics.wall_time_limit_s;
  const ProcessSpec spec = liggghts_process(options_, dir, limit);
  // A fill a killed session left queued or running on Slurm is waited for, not started anew.
  if (!launcher_->holds_earlier_run(dir, spec.output_path)) {
    fs::remove_all(dir);
    write_files(dir, deck);
  }
  const auto tick = [&](double elapsed) {
    if (!progress) return;
    Progress p{"fill", 0, 0, 0, 0, elapsed};
    if (auto t = last_series_time(read_text_file(dir / "fill_progress.txt"))) p.simulated_time_s = *t;
    progress(p);
  };
  const ProcessOutcome outcome = launcher_->run(spec, tick, options_.cancel);
  if (auto failure = check_run(outcome, dir, "GRAINCAL_FILL_DONE", limit)) return tl::unexpected(*failure);
  write_file_atomically(dir / "done", "ok\n");
  return dir;
}

Expected<SimulationResult> LiggghtsEngine::run(const Scenario& s, const fs::path& work_dir,
                                               const ProgressFn& progress) const {
  if (s.apparatus.is_chamber()) {
    // The chamber's own deck (pour, level, lid); its series read as an oedometer test's.
    ChamberTest test;
    try {
      test = chamber_test_of(s);
    } catch (const ConfigError& e) {
      return fail(Failure::Kind::engine_error, e.what());
    }
    auto chamber = run_chamber(test, work_dir);
    if (!chamber) return tl::unexpected(chamber.error());
    SimulationResult r = simulation_result_of(*chamber, s);
    r.engine = name();
    r.engine_version = version();
    return r;
  }
  Packing packing;
  DeckFiles deck;
  if (s.sizes.clumps()) {
    if (options_.mpi_ranks > 1)
      return tl::unexpected(Failure{Failure::Kind::engine_error,
                                    "clumps need a serial LIGGGHTS run: PUBLIC LIGGGHTS runs fix multisphere on one rank"});
    deck = write_clump_deck(s);
  } else {
    auto fill_dir = fill(s, progress);
    if (!fill_dir) return tl::unexpected(fill_dir.error());
    auto read = parse_dump(read_text_file(*fill_dir / kPackingDump), (*fill_dir / kPackingDump).string());
    if (!read) return tl::unexpected(read.error());
    packing = std::move(*read);
    deck = write_compression_deck(s, packing);
  }
  return run_deck(s, deck, packing, work_dir, progress);
}

Expected<SimulationResult> LiggghtsEngine::compress(const Scenario& s, const Packing& packing, const fs::path& work_dir,
                                                    const ProgressFn& progress) const {
  if (s.sizes.clumps()) return fail(Failure::Kind::engine_error, "a given packing is compressed as spheres, not clumps");
  return run_deck(s, write_compression_deck(s, packing), packing, work_dir, progress);
}

Expected<SimulationResult> LiggghtsEngine::run_deck(const Scenario& s, const DeckFiles& deck, const Packing& packing,
                                                    const fs::path& work_dir, const ProgressFn& progress) const {
  const double limit = s.numerics.wall_time_limit_s;
  const ProcessSpec spec = liggghts_process(options_, work_dir, limit);
  // The same deck as a killed session's job, still queued or running: leave its files be.
  if (!launcher_->holds_earlier_run(work_dir, spec.output_path)) {
    write_files(work_dir, deck);
    write_file_atomically(work_dir / "scenario.json", to_json(s).dump(2) + "\n");
  }
  const auto tick = [&](double elapsed) {
    if (!progress) return;
    Progress p{"compress", 0, 0, 0, 0, elapsed};
    const std::string text = read_text_file(work_dir / kSeriesFile);
    const auto end = text.find_last_not_of("\n ");
    if (end != std::string::npos) {
      std::istringstream row(text.substr(text.rfind('\n', end) + 1));
      double t = 0, stage = 0, z = 0, f = 0;
      if (row >> t >> stage >> z >> f) {
        p.simulated_time_s = t;
        p.stage = static_cast<int>(stage);
        p.piston_force_n = f;
        // Loading dominates the run; count it by force reached, unloading as the last tenth.
        p.fraction_done = stage < 3 ? 0.05 : stage < 4 ? 0.05 + 0.85 * std::min(1.0, f / s.protocol.target_force_n) : 0.95;
      }
    }
    progress(p);
  };
  const ProcessOutcome outcome = launcher_->run(spec, tick, options_.cancel);
  if (auto failure = check_run(outcome, work_dir, "GRAINCAL_COMPRESSION_DONE", limit)) return tl::unexpected(*failure);

  auto series = parse_series(read_text_file(work_dir / kSeriesFile), (work_dir / kSeriesFile).string());
  if (!series) return tl::unexpected(series.error());
  auto peak = parse_dump(read_text_file(work_dir / kPeakDump), (work_dir / kPeakDump).string());
  if (!peak) return tl::unexpected(peak.error());

  SimulationResult result;
  result.series = std::move(*series);
  const double radius = s.apparatus.diameter_m / 2;
  const std::string log_text = read_text_file(work_dir / kLogFile);
  if (s.sizes.clumps()) {
    // The deck printed the settled bed's top; the peak dump gives each member its body and
    // the body's mass (read back as mass / member volume: the parser's density).
    const auto bed_top = logged_number(log_text, "GRAINCAL_BED_TOP");
    if (!bed_top)
      return tl::unexpected(Failure{Failure::Kind::parse, "the clump deck's log lacks GRAINCAL_BED_TOP in " + work_dir.string()});
    std::map<long, double> body_mass_kg;
    for (const auto& m : peak->spheres)
      body_mass_kg[m.body_id] = m.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * m.radius_m * m.radius_m * m.radius_m;
    result.particle_count = body_mass_kg.size();
    result.particle_mass_kg = 0;
    for (const auto& [body, mass] : body_mass_kg) result.particle_mass_kg += mass;
    result.bed_height_after_fill_m = *bed_top;
  } else {
    result.particle_count = packing.spheres.size();
    result.particle_mass_kg = packing.solid_volume_m3() * s.material.particle.density_kg_m3;
    // Levelled beds are cut at the fill height; a bed of known mass has the height a lab
    // would measure on it, its mean surface (the top grain stands about a grain above it).
    result.bed_height_after_fill_m = s.sample_mass_kg > 0 ? packing.surface_m(radius) : s.apparatus.fill_height_m;
  }
  const double solid_volume = result.particle_mass_kg / s.material.particle.density_kg_m3;
  result.fill_porosity = 1 - solid_volume / (std::numbers::pi * radius * radius * result.bed_height_after_fill_m);
  // Overlaps at peak load, where they are largest.
  double peak_piston_z = 0;
  if (const auto z = logged_number(log_text, "GRAINCAL_PEAK_PISTON_Z")) peak_piston_z = *z;
  const OverlapStats overlaps = overlap_stats(*peak, radius, peak_piston_z);
  result.max_overlap_ratio = overlaps.max_ratio;
  result.mean_overlap_ratio = overlaps.mean_ratio;
  result.timestep_s = timestep_s(s);
  result.rayleigh_time_s = rayleigh_time_s(s.material.particle, s.sizes.min_contact_radius_m());
  result.steps = result.series.time_s.empty() ? 0 : result.series.time_s.back() / result.timestep_s;
  result.wall_time_s = outcome.wall_time_s;
  result.engine = name();
  result.engine_version = version();
  return result;
}

Expected<ChamberResult> LiggghtsEngine::run_chamber(const ChamberTest& test, const fs::path& work_dir) const {
  const double limit = test.numerics.wall_time_limit_s;
  const ProcessSpec spec = liggghts_process(options_, work_dir, limit);
  if (!launcher_->holds_earlier_run(work_dir, spec.output_path)) write_files(work_dir, write_chamber_deck(test));
  const ProcessOutcome outcome = launcher_->run(spec, {}, options_.cancel);
  if (auto failure = check_run(outcome, work_dir, "GRAINCAL_CHAMBER_DONE", limit)) return tl::unexpected(*failure);
  auto series = parse_chamber_series(read_text_file(work_dir / kChamberSeriesFile), (work_dir / kChamberSeriesFile).string());
  if (!series) return tl::unexpected(series.error());
  // "GRAINCAL_CHAMBER_FILL <grains> <mass kg> <solid m3>", printed once after the fill.
  const std::string log_text = read_text_file(work_dir / kLogFile);
  std::optional<std::array<double, 3>> fill;
  std::istringstream lines(log_text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string key;
    std::array<double, 3> v{};
    if (words >> key && key == "GRAINCAL_CHAMBER_FILL" && words >> v[0] >> v[1] >> v[2]) fill = v;
  }
  if (!fill) return tl::unexpected(Failure{Failure::Kind::parse, "the chamber deck's log lacks GRAINCAL_CHAMBER_FILL in " + work_dir.string()});
  ChamberResult result;
  result.series = std::move(*series);
  result.particle_count = static_cast<std::size_t>((*fill)[0]);
  result.particle_mass_kg = (*fill)[1];
  result.solid_volume_m3 = (*fill)[2];
  const CuboidChamber& c = test.chamber;
  result.fill_porosity = 1 - result.solid_volume_m3 / (c.width_m * c.thickness_m * c.fill_height_m);
  result.timestep_s = chamber_timestep_s(test);
  result.steps = result.series.time_s.empty() ? 0 : result.series.time_s.back() / result.timestep_s;
  result.particle_steps = result.steps * static_cast<double>(result.particle_count);
  result.wall_time_s = outcome.wall_time_s;
  return result;
}

Expected<DryerResult> LiggghtsEngine::run_dryer(const DryerTest& test, const fs::path& work_dir,
                                                const std::function<void(const std::string&)>& progress) const {
  if (options_.mpi_ranks > 1)
    return fail(Failure::Kind::engine_error, "the dryer's grains need a serial LIGGGHTS run: PUBLIC LIGGGHTS runs fix multisphere on one rank");
  const double limit = test.numerics.wall_time_limit_s;
  const ProcessSpec spec = liggghts_process(options_, work_dir, limit);
  if (!launcher_->holds_earlier_run(work_dir, spec.output_path)) write_files(work_dir, write_dryer_deck(test));
  const DryerDeckSteps steps = dryer_deck_steps(test);
  const double total_s =
      static_cast<double>(steps.pour + steps.warm_up + steps.sample_every * steps.samples) * dryer_timestep_s(test);
  const std::string label = fmt::format("dryer (wall friction {:g}, particle friction {:g})", test.grain_wall_friction,
                                        test.particle_friction);
  double last_said_s = 0;
  const auto tick = [&](double elapsed) {
    if (!progress || elapsed < last_said_s + 30) return;
    const auto t = last_series_time(read_text_file(work_dir / kDryerProgressFile));
    if (!t || !(*t > 0)) return;
    last_said_s = elapsed;
    progress(fmt::format("{}: LIGGGHTS t = {:.2f} of {:.2f} s ({:.0f} %), {:.0f} s left", label, *t, total_s,
                         100 * *t / total_s, elapsed * (total_s - *t) / *t));
  };
  const ProcessOutcome outcome = launcher_->run(spec, tick, options_.cancel);
  if (auto failure = check_run(outcome, work_dir, "GRAINCAL_DRYER_DONE", limit)) return tl::unexpected(*failure);
  DryerOutputs o;
  o.members_name = (work_dir / kDryerMembersDump).string();
  o.flow_name = (work_dir / kDryerFlowDump).string();
  o.forces_name = (work_dir / kDryerForcesFile).string();
  auto members = parse_dump_frames(read_text_file(work_dir / kDryerMembersDump), o.members_name, kDryerMemberColumns);
  if (!members) return tl::unexpected(members.error());
  if (members->size() != 1) return fail(Failure::Kind::parse, o.members_name + ": expected one frame");
  o.members = std::move(members->front());
  auto flow = parse_dump_frames(read_text_file(work_dir / kDryerFlowDump), o.flow_name, kDryerFlowColumns);
  if (!flow) return tl::unexpected(flow.error());
  o.flow = std::move(*flow);
  auto forces = parse_numeric_rows(read_text_file(work_dir / kDryerForcesFile), o.forces_name, 4);
  if (!forces) return tl::unexpected(forces.error());
  o.forces = std::move(*forces);
  const fs::path overlap_path = work_dir / kDryerOverlapFile;
  auto overlaps = parse_numeric_rows(read_text_file(overlap_path), overlap_path.string(), 2);
  if (!overlaps) return tl::unexpected(overlaps.error());
  o.overlaps = std::move(*overlaps);
  auto result = dryer_result_from_outputs(test, o);
  if (!result) return result;
  result->wall_time_s = outcome.wall_time_s;
  return result;
}

Expected<TriaxialResult> LiggghtsEngine::run_triaxial(const TriaxialTest& test, const TriaxialPacking& start,
                                                      const fs::path& work_dir) const {
  const double limit = test.numerics.wall_time_limit_s;
  LiggghtsOptions serial = options_;
  serial.mpi_ranks = 1;
  const ProcessSpec spec = liggghts_process(serial, work_dir, limit);
  if (!launcher_->holds_earlier_run(work_dir, spec.output_path)) write_files(work_dir, write_triaxial_deck(test, start));
  const ProcessOutcome outcome = launcher_->run(spec, {}, options_.cancel);
  if (auto failure = check_run(outcome, work_dir, "GRAINCAL_TRIAXIAL_DONE", limit)) return tl::unexpected(*failure);
  TriaxialOutputs o;
  o.log_name = (work_dir / kLogFile).string();
  o.series_name = (work_dir / kTriaxialSeriesFile).string();
  auto isotropic = triaxial_isotropic_row(read_text_file(work_dir / kLogFile), o.log_name);
  if (!isotropic) return tl::unexpected(isotropic.error());
  o.isotropic = std::move(*isotropic);
  auto rows = parse_numeric_rows(read_text_file(work_dir / kTriaxialSeriesFile), o.series_name, kTriaxialRowColumns);
  if (!rows) return tl::unexpected(rows.error());
  o.loading = std::move(*rows);
  auto result = triaxial_result_from_outputs(test, start, o);
  if (!result) return result;
  result->wall_time_s = outcome.wall_time_s;
  return result;
}

}  // namespace graincal::liggghts
