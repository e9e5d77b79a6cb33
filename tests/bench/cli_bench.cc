// Whole pbdvr commands as a user runs them, one process each: the program's start-up, and
// `cluster` of issue 14's 1,500 demonstrations of 200 samples (the goal is its wall time on two
// cores). The CPU column is this process's only; the `child_cpu_s` counter is the CPU time of
// the pbdvr processes (all their threads) per run.

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_routes.h"
#include "pbdvr/session/demos.h"

extern char** environ;

namespace {

using namespace pbdvr;
namespace fs = std::filesystem;

double ChildrenCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Runs `pbdvr args...` with stdout and stderr to /dev/null; throws unless it exits 0.
void RunPbdvr(std::vector<std::string> args) {
  args.insert(args.begin(), PBDVR_BINARY);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&io, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&io);
  int status = 0;
  if (spawned != 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0) {
    throw std::runtime_error("pbdvr " + args[1] + " failed");
  }
}

void RunTimed(benchmark::State& state, const std::vector<std::string>& args) {
  const double cpu0 = ChildrenCpuSeconds();
  for (auto _ : state) RunPbdvr(args);
  state.counters["child_cpu_s"] =
      benchmark::Counter(ChildrenCpuSeconds() - cpu0, benchmark::Counter::kAvgIterations);
}

// bench_routes.h's demonstrations (cluster_bench.cc's input) written as a CSV.
std::string RoutesCsv(int count, int samples) {
  const std::string path =
      (fs::temp_directory_path() / ("pbdvr_cli_bench_" + std::to_string(count) + ".csv")).string();
  const std::vector<session::Demonstration> demos = bench::Routes(count, samples);
  session::WriteDemonstrationsCsv(path, demos, {});
  return path;
}

// `pbdvr --version`: loading the program and building its whole command line, nothing else.
void BM_ProgramStart(benchmark::State& state) { RunTimed(state, {"--version"}); }
BENCHMARK(BM_ProgramStart)->Unit(benchmark::kMillisecond)->UseRealTime();

// `pbdvr learn --version`: the same, building only the learn commands' group (what a command
// line builds) and no --section.key flag (none is given).
void BM_LearnStart(benchmark::State& state) { RunTimed(state, {"learn", "--version"}); }
BENCHMARK(BM_LearnStart)->Unit(benchmark::kMillisecond)->UseRealTime();

// `pbdvr cluster` of 1,500 x 200 (CSV reading, eq. 4.1, average link, clusters.csv).
void BM_ClusterCommand1500x200(benchmark::State& state) {
  const std::string csv = RoutesCsv(1500, 200);
  const std::string out = (fs::temp_directory_path() / "pbdvr_cli_bench_clusters.csv").string();
  RunTimed(state, {"cluster", csv, "--threshold", "0.05", "-o", out});
  fs::remove(csv);
  fs::remove(out);
}
BENCHMARK(BM_ClusterCommand1500x200)->Unit(benchmark::kMillisecond)->UseRealTime();

// `pbdvr learn` of ch4-exp4 (12 demonstrations of 159 samples), the thesis's size.
void BM_LearnCommandExp4(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "pbdvr_cli_bench_learn";
  fs::create_directories(dir);
  const std::string csv = (dir / "exp4.csv").string();
  RunPbdvr({"synth", "ch4-exp4", "--seed", "1", "-o", csv});
  RunTimed(state, {"learn", csv, "-o", (dir / "learned").string()});
  fs::remove_all(dir);
}
BENCHMARK(BM_LearnCommandExp4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
