#pragma once
// Runs one external program in a folder with a wall-clock limit. Knows nothing of LIGGGHTS.
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace graincal {

struct ProcessSpec {
  std::vector<std::string> argv;
  std::filesystem::path work_dir;
  std::filesystem::path output_path;  // stdout and stderr go here
  double time_limit_s = 3600;
  std::map<std::string, std::string> environment;  // added to the inherited environment
};

struct ProcessOutcome {
  int exit_code = -1;     // valid when neither signalled nor timed out
  int signal = 0;         // the signal that ended it, 0 if none
  bool timed_out = false;
  bool failed_to_start = false;
  bool cancelled = false;  // *cancel (the user's Ctrl-C) or something outside it (a scancel by
                           // hand, a node failure) ended it, not its limit or its own fault
  double wall_time_s = 0;
  std::string message;     // why it failed to start or ended, where the launcher knows (sbatch's error)
};

// Blocks until the program ends or its limit passes (then its whole process group is
// killed). `on_tick` runs about once a second while it runs, e.g. to report progress.
// Setting *cancel to true kills it early.
ProcessOutcome run_process(const ProcessSpec& spec, const std::function<void(double elapsed_s)>& on_tick = {},
                           const std::atomic<bool>* cancel = nullptr);

}  // namespace graincal
