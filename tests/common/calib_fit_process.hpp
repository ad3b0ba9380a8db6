#pragma once
// `calib fit` as a separate process on the CI-scale oedometer (tests/data/ci_scale), for the
// tests that kill, restart or fault it: the job text, starting the process, its exit code,
// and what its log says it finished.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "core/text_file.hpp"

extern char** environ;

namespace graincal::test_fit {

struct CiScaleJob {
  std::string name, engine, run_dir, measurement;
  std::string packing_seeds = "[2, 3]";
  double wall_time_limit_s = 300;
  int max_evaluations = 6;
};

// The 40 mm CI-scale oedometer with G and mu_s free (LM), sunflower's material.
inline std::string ci_scale_job_toml(const CiScaleJob& j) {
  return fmt::format(R"(name = "{}"
engine = "{}"
parallel_runs = 2
run_dir = "{}"
material = "{}"

[apparatus]
diameter_m = 0.040
height_m = 0.080
fill_height_m = 0.040

[protocol]
preload_force_n = 5.0
preload_speed_m_s = 4.16667e-4
target_force_n = 100.0
loading_speed_m_s = 8.33333e-3
unloading_speed_m_s = 8.33333e-3
end_force_n = 2.0

[particles]
distribution = "discrete"
radius_m = [0.0035, 0.0040, 0.0045]
mass_fraction = [0.3, 0.4, 0.3]

[numerics]
packing_seeds = {}
piston_speedup = 2.4
preload_speedup = 20.0
output_interval_s = 2.5e-4
wall_time_limit_s = {}

[numerics.fill]
insertion_time_s = 0.1
settle_time_s = 0.3
kinetic_energy_settled_j_per_particle = 1e-8

[[test]]
name = "d40"
measurement = "{}"

[[free]]
name = "shear_modulus_pa"
lower = 2e6
upper = 60e6
scale = "log"
start = 22e6

[[free]]
name = "static_friction"
lower = 0.1
upper = 1.0
start = 0.3

[optimizer]
algorithm = "lm"
max_evaluations = {}
)",
                     j.name, j.engine, j.run_dir,
                     (std::filesystem::absolute(GRAINCAL_TEST_DATA) / "../../data/materials/sunflower.toml").string(),
                     j.packing_seeds, j.wall_time_limit_s, j.measurement, j.max_evaluations);
}

// `calib fit job.toml` in `dir` in the background, its output appended to dir/fit.log, with
// `environment` ("NAME=value") replacing or adding to this process's variables.
inline pid_t start_calib_fit(const std::filesystem::path& dir, const std::vector<std::string>& environment = {}) {
  std::vector<std::string> env(environment);
  for (char** e = environ; *e; ++e) {
    const char* eq = std::strchr(*e, '=');
    const std::string name(*e, eq ? static_cast<std::size_t>(eq - *e) : std::strlen(*e));
    bool replaced = false;
    for (const auto& given : environment) replaced = replaced || given.rfind(name + "=", 0) == 0;
    if (!replaced) env.emplace_back(*e);
  }
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> envp;
    for (auto& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    const int log = ::open((dir / "fit.log").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(log, 1);
    dup2(log, 2);
    if (chdir(dir.c_str()) != 0) _exit(126);
    execle(GRAINCAL_CALIB_EXE, "calib", "fit", "job.toml", nullptr, envp.data());
    _exit(127);
  }
  return pid;
}

// The exit code, or 128 + the signal that ended it.
inline int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The simulations the processes of a fit log finished running, by key: one "simulation <key>
// done:" or "simulation <key> FAILED" line each (cache hits print none).
inline std::map<std::string, int> finished_runs(const std::string& log) {
  std::map<std::string, int> runs;
  static const std::regex line(R"(simulation ([0-9a-f]{12}) (done:|FAILED))");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator(); ++it)
    ++runs[(*it)[1].str()];
  return runs;
}

// How many simulations the processes of a fit log finished running, in all.
inline std::size_t finished_count(const std::string& log) {
  std::size_t n = 0;
  for (const auto& [key, times] : finished_runs(log)) n += static_cast<std::size_t>(times);
  return n;
}

// Starts `calib fit` in `dir` `kills` times and SIGKILLs each one: the first at a random moment
// in (0.02, 0.2) x straight_s (its fill, its first runs), each later one a random (0, 0.1) x
// straight_s after that process has finished a simulation of its own, so that every restart
// makes progress and leaves work for the next (a process killed in a fill starts it anew).
// straight_s: how long the fit takes uninterrupted. Returns the kills that found it running.
inline int kill_at_random_moments(const std::filesystem::path& dir, const std::vector<std::string>& environment,
                                  std::mt19937& rng, double straight_s, int kills) {
  const auto log = [&] { return graincal::read_text_file(dir / "fit.log"); };
  std::uniform_real_distribution<double> first_moment(0.02, 0.2), moment(0.0, 0.1);
  int landed = 0;
  for (int k = 0; k < kills; ++k) {
    const std::size_t before = finished_count(log());
    const pid_t pid = start_calib_fit(dir, environment);
    if (k > 0) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(2 * straight_s);
      while (finished_count(log()) == before && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>((k == 0 ? first_moment : moment)(rng) * straight_s));
    if (::kill(pid, SIGKILL) == 0) ++landed;
    wait_for(pid);
  }
  return landed;
}

}  // namespace graincal::test_fit
