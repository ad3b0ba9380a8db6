#include "core/job.hpp"

#include <functional>
#include <map>

#include "core/error.hpp"

namespace graincal {
namespace {

using Accessor = std::function<double&(Scenario&)>;

struct Target {
  Accessor field;
  const char* unit;  // SI
};

const std::map<std::string, Target>& accessors() {
  static const std::map<std::string, Target> table = {
      {"particle.shear_modulus_pa", {[](Scenario& s) -> double& { return s.material.particle.shear_modulus_pa; }, "Pa"}},
      {"particle.poisson_ratio", {[](Scenario& s) -> double& { return s.material.particle.poisson_ratio; }, "1"}},
      {"particle.density_kg_m3", {[](Scenario& s) -> double& { return s.material.particle.density_kg_m3; }, "kg/m3"}},
      {"particle_particle.restitution", {[](Scenario& s) -> double& { return s.material.particle_particle.restitution; }, "1"}},
      {"particle_particle.static_friction", {[](Scenario& s) -> double& { return s.material.particle_particle.static_friction; }, "1"}},
      {"particle_particle.rolling_friction", {[](Scenario& s) -> double& { return s.material.particle_particle.rolling_friction; }, "1"}},
      {"particle_wall.restitution", {[](Scenario& s) -> double& { return s.material.particle_wall.restitution; }, "1"}},
      {"particle_wall.static_friction", {[](Scenario& s) -> double& { return s.material.particle_wall.static_friction; }, "1"}},
      {"particle_wall.rolling_friction", {[](Scenario& s) -> double& { return s.material.particle_wall.rolling_friction; }, "1"}},
      {"compliance_m_per_n", {[](Scenario& s) -> double& { return s.compliance_m_per_n; }, "m/N"}},
      {"contact_plasticity_ratio", {[](Scenario& s) -> double& { return s.contact_plasticity_ratio; }, "1"}},
      {"cohesion_energy_density_j_m3", {[](Scenario& s) -> double& { return s.cohesion_energy_density_j_m3; }, "J/m3"}},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& known_targets() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& [name, target] : accessors()) out.push_back(name);
    return out;
  }();
  return names;
}

void set_target(Scenario& scenario, const std::string& target, double value) {
  const auto it = accessors().find(target);
  if (it == accessors().end()) throw ConfigError("unknown parameter target '" + target + "'");
  it->second.field(scenario) = value;
  // The fill uses the candidate material unless the job fills with the reference material.
  if (!scenario.numerics.fill.fill_with_reference_material) scenario.fill_material = scenario.material;
}

double get_target(const Scenario& scenario, const std::string& target) {
  const auto it = accessors().find(target);
  if (it == accessors().end()) throw ConfigError("unknown parameter target '" + target + "'");
  return it->second.field(const_cast<Scenario&>(scenario));
}

bool is_material_target(const std::string& target) {
  if (!accessors().count(target)) throw ConfigError("unknown parameter target '" + target + "'");
  return target.find('.') != std::string::npos;
}

std::string target_unit(const std::string& target) {
  const auto it = accessors().find(target);
  if (it == accessors().end()) throw ConfigError("unknown parameter target '" + target + "'");
  return it->second.unit;
}

}  // namespace graincal

namespace graincal {

int simulations_at_once(const CalibrationJob& job) {
  if (job.executor.kind == ExecutorSettings::Kind::slurm && job.executor.max_queued > 0) return job.executor.max_queued;
  return job.parallel_runs;
}

void set_executor_kind(CalibrationJob& job, const std::string& kind) {
  const auto parsed = executor_kind_from_string(kind);
  if (!parsed) throw ConfigError("--executor: '" + kind + "' is not 'local' or 'slurm'");
  job.executor.kind = *parsed;
  if (job.executor.slurm.tasks_per_run <= 0) job.executor.slurm.tasks_per_run = job.mpi_ranks;
}

}  // namespace graincal
