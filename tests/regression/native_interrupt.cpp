// A long `scarp run` shows a progress line (simulated time, steps/s, ETA) after a few seconds, `--quiet` silences
// it, and Ctrl-C (SIGINT) ends the run after the current step with its files closed: the outputs are in place
// under their final names and readable, the log and the summary say it was interrupted, and the exit status is
// 130 (128 + SIGINT). Two runs in parallel, interrupted after 4 s (the progress line starts after 3 s).
#include "native_support.hpp"

#include <fcntl.h>
#include <signal.h>

#include <chrono>
#include <thread>

using namespace native_test;

namespace {

// The slope-beach case, made very long (it runs for minutes unless interrupted).
const std::string kLongCase = slope_beach_case(100000000, R"(
[output.frames]
every_steps = 1000

[output.gauges]
every_steps = 10

[[gauge]]
x = 0.25
)");

// Starts `scarp run [--quiet] --out OUT case.toml` in `dir` with stdout and stderr to files; returns its pid.
pid_t start(const fs::path& dir, bool quiet, const std::string& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(120);
    const int o = open((out + ".stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open((out + ".stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    if (quiet)
      execl(SCARP_BINARY, "scarp", "run", "--quiet", "--out", out.c_str(), "case.toml", static_cast<char*>(nullptr));
    else
      execl(SCARP_BINARY, "scarp", "run", "--out", out.c_str(), "case.toml", static_cast<char*>(nullptr));
    _exit(121);
  }
  return pid;
}

class Interrupt : public ScratchTest {};

TEST_F(Interrupt, ProgressLineThenCtrlCLeavesReadableOutputs) {
  copy_slope_beach_inputs(dir_);
  write_text(dir_ / "case.toml", kLongCase);
  const pid_t loud = start(dir_, false, "loud"), quiet = start(dir_, true, "quiet");
  ASSERT_GT(loud, 0);
  ASSERT_GT(quiet, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(4200));
  kill(loud, SIGINT);
  kill(quiet, SIGINT);
  int status_loud = 0, status_quiet = 0;
  waitpid(loud, &status_loud, 0);
  waitpid(quiet, &status_quiet, 0);
  ASSERT_TRUE(WIFEXITED(status_loud)) << "killed by signal " << WTERMSIG(status_loud);
  ASSERT_TRUE(WIFEXITED(status_quiet)) << "killed by signal " << WTERMSIG(status_quiet);
  EXPECT_EQ(WEXITSTATUS(status_loud), 130);
  EXPECT_EQ(WEXITSTATUS(status_quiet), 130);

  const std::string progress = slurp(dir_ / "loud.stderr");
  for (const char* w : {"t = ", "steps/s", "ETA"}) EXPECT_NE(progress.find(w), std::string::npos) << progress;
  EXPECT_EQ(slurp(dir_ / "quiet.stderr"), "");
  for (const char* run : {"loud", "quiet"}) {
    SCOPED_TRACE(run);
    const fs::path out = dir_ / run;
    const std::string summary = slurp(dir_ / (std::string(run) + ".stdout"));
    EXPECT_NE(summary.find("interrupted"), std::string::npos) << summary;
    EXPECT_NE(summary.find("mass balance"), std::string::npos) << summary;
    EXPECT_NE(slurp(out / "log.txt").find("interrupted (SIGINT)"), std::string::npos);
    for (auto& e : fs::directory_iterator(out)) EXPECT_NE(e.path().extension(), ".part") << e.path();
    // Every file opens and holds what was written: frames up to the interruption, the maxima, the gauges.
    const std::vector<double> t = read_all(out / "slpbeach1D_frames.nc", "time");
    ASSERT_GE(t.size(), 2u);
    const std::vector<double> volume = read_all(out / "slpbeach1D_frames.nc", "water_volume");
    EXPECT_EQ(volume.size(), t.size());
    const std::vector<double> gauge_t = read_all(out / "slpbeach1D_gauges.nc", "time");
    EXPECT_GE(gauge_t.size(), 100 * (t.size() - 1));
    const std::vector<double> maxe = read_all(out / "slpbeach1D_maxima.nc", "max_elevation");
    EXPECT_EQ(maxe.size(), 384u);
    double highest = 0;
    for (double e : maxe)
      if (!std::isnan(e)) highest = std::max(highest, e);
    EXPECT_GT(highest, 0.08);  // the wave ran up (at t = 17 s) before the interruption
  }
}

}  // namespace
