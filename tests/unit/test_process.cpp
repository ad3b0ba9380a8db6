// The process runner: exit codes, the wall-clock limit, and no run outliving its caller.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "runner/process.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("graincal_unit_process_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Alive and not a zombie (a container's init may not reap orphans).
bool running(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string pid_field, name, state;
  return stat >> pid_field >> name >> state && state != "Z" && state != "X";
}
}  // namespace

TEST(Process, ReportsTheExitCodeAndKillsAtTheLimit) {
  const fs::path dir = fresh_dir("limit");
  const ProcessOutcome ok = run_process({{"sh", "-c", "echo hello; exit 3"}, dir, dir / "out.txt", 10, {}});
  EXPECT_EQ(ok.exit_code, 3);
  EXPECT_FALSE(ok.timed_out);
  std::ifstream out(dir / "out.txt");
  std::string word;
  out >> word;
  EXPECT_EQ(word, "hello");
  const ProcessOutcome hung = run_process({{"sleep", "30"}, dir, dir / "hung.txt", 0.5, {}});
  EXPECT_TRUE(hung.timed_out);
  EXPECT_LT(hung.wall_time_s, 5.0);  // killed at 0.5 s (+0.5 s grace), not after 30 s
  EXPECT_TRUE(run_process({{"graincal-no-such-program"}, dir, dir / "none.txt", 10, {}}).failed_to_start);
}

TEST(Process, ARunDiesWithTheProcessThatStartedIt) {
  // A caller killed outright (SIGKILL: no handler runs) must not leave its run behind. The
  // run writes its pid and sleeps; the caller is killed; the run must be gone within 2 s.
  const fs::path dir = fresh_dir("orphan");
  const pid_t caller = fork();
  ASSERT_GE(caller, 0);
  if (caller == 0) {
    run_process({{"sh", "-c", "echo $$ > pid.txt; exec sleep 30"}, dir, dir / "out.txt", 60, {}});
    _exit(0);
  }
  pid_t run = 0;
  for (int i = 0; i < 100 && run == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream in(dir / "pid.txt");
    in >> run;
  }
  ASSERT_GT(run, 0) << "the run never started";
  ASSERT_TRUE(running(run));
  kill(caller, SIGKILL);
  waitpid(caller, nullptr, 0);
  bool gone = false;
  for (int i = 0; i < 40 && !gone; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    gone = !running(run);
  }
  if (!gone) kill(run, SIGKILL);
  EXPECT_TRUE(gone) << "pid " << run << " outlived its caller";
}
