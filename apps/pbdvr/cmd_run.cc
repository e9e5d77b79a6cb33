// `pbdvr run experiments/NAME.toml -o OUTDIR`: runs the steps an experiment file names, each a
// pbdvr command line, into one output folder written atomically.

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/version.h"

namespace pbdvr::cli {
namespace {

// Splits a step into arguments: whitespace separates, double quotes group.
std::vector<std::string> SplitArgs(const std::string& line) {
  std::vector<std::string> args;
  std::string cur;
  bool quoted = false, have = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
      have = true;
    } else if (!quoted && (c == ' ' || c == '\t')) {
      if (have) args.push_back(cur);
      cur.clear();
      have = false;
    } else {
      cur += c;
      have = true;
    }
  }
  if (quoted) throw Error("unterminated quote in step: " + line);
  if (have) args.push_back(cur);
  return args;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) {
    s.replace(pos, from.size(), to);
  }
  return s;
}

// Runs `pbdvr ARGS` as a child. Its output passes through line by line with the temporary
// output folder's path replaced by the final one, so that messages name paths that exist
// after the run.
int RunSelf(const std::vector<std::string>& args, const std::string& temp_dir,
            const std::string& final_dir) {
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0) Fail("cannot start a step: pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) Fail("cannot start a step: fork failed");
  if (pid == 0) {
    ::dup2(out_pipe[1], 1), ::dup2(err_pipe[1], 2);
    ::close(out_pipe[0]), ::close(err_pipe[0]), ::close(out_pipe[1]), ::close(err_pipe[1]);
    std::vector<char*> argv;
    std::string self = "/proc/self/exe";
    argv.push_back(self.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv("/proc/self/exe", argv.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]), ::close(err_pipe[1]);
  struct Stream {
    int fd;
    FILE* to;
    std::string pending;
  };
  std::vector<Stream> streams = {{out_pipe[0], stdout, {}}, {err_pipe[0], stderr, {}}};
  auto flush = [&](Stream& st, bool all) {
    std::size_t nl;
    while ((nl = st.pending.find('\n')) != std::string::npos || (all && !st.pending.empty())) {
      const std::size_t n = nl == std::string::npos ? st.pending.size() : nl + 1;
      const std::string line = Replace(st.pending.substr(0, n), temp_dir, final_dir);
      std::fwrite(line.data(), 1, line.size(), st.to);
      st.pending.erase(0, n);
    }
    std::fflush(st.to);
  };
  for (int open = 2; open > 0;) {
    std::vector<pollfd> fds;
    for (auto& st : streams) fds.push_back({st.fd, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), -1) < 0 && errno != EINTR) break;
    for (std::size_t i = 0; i < streams.size(); ++i) {
      if (streams[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = ::read(streams[i].fd, buf, sizeof buf);
      if (n > 0) {
        streams[i].pending.append(buf, static_cast<std::size_t>(n));
        flush(streams[i], false);
      } else if (n == 0 || errno != EINTR) {
        flush(streams[i], true);
        ::close(streams[i].fd);
        streams[i].fd = -1;
        --open;
      }
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

void AddCommands_run(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand(
      "run",
      "Run an experiment file: each step of [experiment] steps is a pbdvr command line; "
      "{out} is the output folder, {config} the experiment file, {source} the source tree");
  SetExamples(cmd, {"pbdvr run experiments/ch4-exp4.toml -o ch4-exp4"});
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("EXPERIMENT", *config, "experiment TOML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", *out, "output folder (replaced atomically when all steps pass)")
      ->required();
  cmd->callback([config, out] {
    toml::table root;
    try {
      root = toml::parse_file(*config);
    } catch (const toml::parse_error& e) {
      Fail("{}:{}: not valid TOML: {}", *config, e.source().begin.line, e.description());
    }
    const auto* steps = root["experiment"]["steps"].as_array();
    if (!steps || steps->empty()) Fail("{}: [experiment] steps must be a non-empty list", *config);
    const std::string name = root["experiment"]["name"].value_or(
        std::string(std::filesystem::path(*config).stem().string()));
    AtomicDir dir(*out);
    const std::string config_abs = std::filesystem::absolute(*config).string();
    WriteFileAtomic(dir.Path("experiment.toml"), ReadFile(*config));
    nlohmann::json record = {{"experiment", name},
                             {"pbdvr_version", kVersion},
                             {"config", *config},
                             {"steps", nlohmann::json::array()}};
    Progress progress("run " + name, steps->size());
    for (size_t i = 0; i < steps->size(); ++i) {
      const auto* text = (*steps)[i].as_string();
      if (!text) Fail("{}: [experiment] steps[{}] must be a string", *config, i);
      std::string line = Replace(text->get(), "{out}", dir.temp_dir());
      line = Replace(line, "{config}", config_abs);
      line = Replace(line, "{source}", PBDVR_SOURCE_DIR);
      const auto args = SplitArgs(line);
      if (args.empty()) Fail("{}: [experiment] steps[{}] is empty", *config, i);
      progress.Set(i, args[0]);
      const auto t0 = std::chrono::steady_clock::now();
      const int rc = RunSelf(args, dir.temp_dir(), *out);
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      record["steps"].push_back({{"command", Replace(text->get(), "{config}", *config)},
                                 {"exit_code", rc},
                                 {"seconds", secs}});
      if (rc != 0) {
        Fail("{}: step {} ('{}') failed with exit code {}; nothing written to {}", *config, i + 1,
             text->get(), rc, *out);
      }
    }
    WriteFileAtomic(dir.Path("run.json"), record.dump(2) + "\n");
    dir.Commit();
    fmt::print("{}: {} steps ok, outputs in {}\n", name, steps->size(), *out);
  });
}

}  // namespace pbdvr::cli
