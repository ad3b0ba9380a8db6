#include "core/executor.hpp"

#include <regex>

namespace graincal {

std::string to_string(ExecutorSettings::Kind kind) { return kind == ExecutorSettings::Kind::slurm ? "slurm" : "local"; }

std::optional<ExecutorSettings::Kind> executor_kind_from_string(const std::string& text) {
  if (text == "local") return ExecutorSettings::Kind::local;
  if (text == "slurm") return ExecutorSettings::Kind::slurm;
  return std::nullopt;
}

std::optional<std::string> slurm_name_problem(const std::string& name) {
  static const std::regex pattern("[A-Za-z0-9][A-Za-z0-9_.-]{0,63}");
  if (std::regex_match(name, pattern)) return std::nullopt;
  return "'" + name + "' is not a Slurm name (1 to 64 of A-Z a-z 0-9 _ . -, starting with a letter or digit)";
}

std::optional<std::string> sbatch_arg_problem(const std::string& arg) {
  static const std::regex named("--(qos|constraint|reservation)=(.*)");
  static const std::regex memory("--(mem-per-cpu|mem)=[0-9]{1,9}[KMG]?");
  static const std::regex nice("--nice=[0-9]{1,5}");
  std::smatch m;
  if (std::regex_match(arg, m, named)) {
    if (auto problem = slurm_name_problem(m[2].str())) return "'" + arg + "': " + *problem;
    return std::nullopt;
  }
  if (arg == "--exclusive" || std::regex_match(arg, memory) || std::regex_match(arg, nice)) return std::nullopt;
  return "'" + arg +
         "' is not an sbatch option graincal passes on (--qos=NAME, --constraint=NAME, --reservation=NAME, "
         "--mem-per-cpu=N[K|M|G], --mem=N[K|M|G], --exclusive, --nice=N)";
}

}  // namespace graincal
