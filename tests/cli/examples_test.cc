// The guard of issue 17: every worked example in every `--help` page and every pbdvr command
// in README.md's code blocks runs as written on the built binary and exits 0.
//
// Help pages: the command tree is walked from `pbdvr --help` (its "Subcommands:" list, then
// each subcommand's). A page's examples are the command lines of its "Example:" / "Examples:"
// section (SetExamples in apps/pbdvr/cli_options.h writes every one: two-space indent, " \"
// continuation lines). Each page runs in its own empty scratch folder, in order, so a page's
// examples make every file they read except what the repository ships.
//
// README.md: the lines of its fenced code blocks that start with `build/bin/pbdvr` or `pbdvr`
// (with their " \" continuation lines) and the inline `pbdvr ...` code spans of its tables
// run in order in one scratch folder, as a reader would type them from the repository root.
// A block whose opening fence says `not-run` (```sh not-run) is skipped: commands for real
// hardware or minutes of work; README.md says why beside it.
//
// The scratch folder sees only what the repository ships: symbolic links to its datasets/,
// experiments/, examples/, workflow/ and python/ folders, `pbdvr` on PATH and
// build/bin/pbdvr, both the binary under test. Any file an example reads that no earlier
// example made is therefore missing, and the example fails. Commands run with `bash -c` in
// their own process group (background jobs of a line are stopped when it ends), stdin from
// /dev/null, a time limit each.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cli_util.h"

extern char** environ;  // the environment the examples inherit (PATH changed)

namespace pbdvr::testing {
namespace {
namespace fs = std::filesystem;

bool StartsWith(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

struct ShellResult {
  int exit_code = -1;
  bool timed_out = false;
  std::string out, err;
};

// `bash -c command` in `cwd` with `bin_dir` first on PATH, in a new process group that is
// killed when the command returns (its background jobs with it) or runs past `limit`.
ShellResult RunShell(const std::string& command, const std::string& cwd, const std::string& bin_dir,
                     std::chrono::seconds limit) {
  const std::string out_path = cwd + "/.example-stdout", err_path = cwd + "/.example-stderr";
  // Everything the child needs is made before fork (other threads may hold malloc's lock).
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    if (!StartsWith(*e, "PATH=")) env.emplace_back(*e);
  }
  const char* path = std::getenv("PATH");
  env.push_back("PATH=" + bin_dir + ":" + (path ? path : "/usr/bin:/bin"));
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    const int in_fd = ::open("/dev/null", O_RDONLY);
    const int out_fd = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(in_fd, 0);
    ::dup2(out_fd, 1);
    ::dup2(err_fd, 2);
    ::execle("/bin/bash", "bash", "-c", command.c_str(), static_cast<char*>(nullptr), envp.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: no race with the child's own call
  ShellResult r;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (true) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      r.timed_out = true;
      ::killpg(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::killpg(pid, SIGKILL);  // what the line left running in the background
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadText(out_path);
  r.err = ReadText(err_path);
  fs::remove(out_path);
  fs::remove(err_path);
  return r;
}

// A scratch folder that sees what the repository ships and the binary under test.
class Scratch {
 public:
  Scratch() {
    for (const char* d : {"datasets", "experiments", "examples", "workflow", "python"}) {
      const fs::path src = fs::path(PBDVR_SOURCE_DIR) / d;
      if (fs::exists(src)) fs::create_directory_symlink(src, fs::path(dir_.dir()) / d);
    }
    fs::create_directories(bin_dir());
    fs::create_symlink(PBDVR_BINARY, bin_dir() + "/pbdvr");
    fs::create_directories(dir_.Path("build/bin"));
    fs::create_symlink(PBDVR_BINARY, dir_.Path("build/bin/pbdvr"));
  }
  const std::string& dir() const { return dir_.dir(); }
  std::string bin_dir() const { return dir_.Path(".bin"); }

 private:
  TempDir dir_;
};

struct Example {
  std::string where;    // "pbdvr hmm train --help" or "README.md:42"
  std::string command;  // as written, continuation lines joined
};

// Runs `examples` in order in one fresh scratch folder; returns one message per failure.
std::vector<std::string> RunInOrder(const std::vector<Example>& examples,
                                    std::chrono::seconds limit = std::chrono::seconds(120)) {
  Scratch scratch;
  std::vector<std::string> failures;
  for (size_t i = 0; i < examples.size(); ++i) {
    const Example& e = examples[i];
    const ShellResult r = RunShell(e.command, scratch.dir(), scratch.bin_dir(), limit);
    if (r.exit_code != 0 || r.timed_out) {
      std::string err = r.err.size() > 2000 ? "..." + r.err.substr(r.err.size() - 2000) : r.err;
      failures.push_back(e.where + ", example " + std::to_string(i + 1) + ": `" + e.command +
                         "`\n  " +
                         (r.timed_out ? "timed out" : "exit " + std::to_string(r.exit_code)) +
                         "; stderr:\n" + err);
    }
  }
  return failures;
}

// Lines of `text`.
std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.pop_back();
  size_t i = 0;
  while (i < s.size() && s[i] == ' ') ++i;
  return s.substr(i);
}

// Joins `lines[*i]` with its " \" continuation lines, advancing *i to the last one.
std::string JoinContinued(const std::vector<std::string>& lines, size_t* i) {
  std::string command = Trim(lines[*i]);
  while (!command.empty() && command.back() == '\\' && *i + 1 < lines.size()) {
    command.pop_back();
    command = Trim(command) + " " + Trim(lines[++*i]);
  }
  return command;
}

// The "Example:" / "Examples:" section of one --help text: its command lines, and the reason
// when the heading says "(not run by the tests: WHY)" (SetExamplesNotRun).
struct HelpSection {
  std::vector<std::string> commands;
  std::string not_run;  // why, or empty
};

HelpSection HelpExamples(const std::string& help) {
  const auto lines = Lines(help);
  HelpSection section;
  const std::string not_run = " (not run by the tests: ";
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& h = lines[i];
    const bool plain = h == "Example:" || h == "Examples:";
    const bool skipped =
        (StartsWith(h, "Example" + not_run) || StartsWith(h, "Examples" + not_run)) &&
        h.size() > 2 && h.substr(h.size() - 2) == "):";
    if (!plain && !skipped) continue;
    if (skipped) {
      const size_t from = h.find(not_run) + not_run.size();
      section.not_run = h.substr(from, h.size() - 2 - from);
    }
    for (size_t j = i + 1; j < lines.size() && StartsWith(lines[j], "  "); ++j) {
      if (StartsWith(lines[j], "  pbdvr ")) section.commands.push_back(JoinContinued(lines, &j));
    }
  }
  return section;
}

// The names in the "Subcommands:" list of one --help text.
std::vector<std::string> Subcommands(const std::string& help) {
  const auto lines = Lines(help);
  std::vector<std::string> names;
  bool in_list = false;
  for (const auto& line : lines) {
    if (line == "Subcommands:") {
      in_list = true;
    } else if (in_list && line.empty()) {
      in_list = false;
    } else if (in_list && StartsWith(line, "  ") && line.size() > 2 && line[2] != ' ') {
      names.push_back(line.substr(2, line.find(' ', 2) - 2));
    }
  }
  return names;
}

// The pbdvr command lines of README-style Markdown, with their line numbers, in file order:
// lines of fenced code blocks starting with `build/bin/pbdvr ` or `pbdvr ` (except in blocks
// whose opening fence says `not-run`), and the inline code spans that start so in the last
// cell of table rows (lines starting with `|`: the "worked example" column).
std::vector<std::pair<int, std::string>> MarkdownCommands(const std::string& markdown) {
  const auto lines = Lines(markdown);
  std::vector<std::pair<int, std::string>> commands;
  auto is_command = [](const std::string& s) {
    return StartsWith(s, "build/bin/pbdvr ") || StartsWith(s, "pbdvr ");
  };
  bool in_block = false, skip = false;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string line = Trim(lines[i]);
    const int number = static_cast<int>(i) + 1;
    if (StartsWith(line, "```")) {
      in_block = !in_block;
      skip = in_block && line.find("not-run") != std::string::npos;
      continue;
    }
    if (in_block) {
      if (!skip && is_command(line)) commands.emplace_back(number, JoinContinued(lines, &i));
      continue;
    }
    if (!StartsWith(line, "|")) continue;
    const size_t last = line.size() < 4 ? std::string::npos : line.rfind(" | ", line.size() - 3);
    if (last == std::string::npos) continue;
    const std::string cell = line.substr(last);
    for (size_t open = cell.find('`'); open != std::string::npos;) {
      const size_t close = cell.find('`', open + 1);
      if (close == std::string::npos) break;
      const std::string span = cell.substr(open + 1, close - open - 1);
      if (is_command(span)) commands.emplace_back(number, span);
      open = cell.find('`', close + 1);
    }
  }
  return commands;
}

struct Page {
  std::string path;  // "hmm train" ("" for pbdvr itself)
  std::vector<std::string> examples;
  std::string not_run;  // why its examples are not run, or empty
};

// Every page of the command tree, level by level (pbdvr, its commands, their subcommands),
// each level's --help texts read two at a time.
std::vector<Page> WalkHelp() {
  std::vector<Page> pages;
  std::vector<std::vector<std::string>> level = {{}};
  while (!level.empty()) {
    std::vector<RunResult> helps(level.size());
    std::atomic<size_t> next{0};
    auto worker = [&] {
      for (size_t k; (k = next++) < level.size();) {
        auto args = level[k];
        args.push_back("--help");
        helps[k] = RunPbdvr(args);
      }
    };
    std::thread a(worker), b(worker);
    a.join();
    b.join();
    std::vector<std::vector<std::string>> below;
    for (size_t k = 0; k < level.size(); ++k) {
      std::string path;
      for (const auto& w : level[k]) path += (path.empty() ? "" : " ") + w;
      EXPECT_EQ(helps[k].exit_code, 0) << "pbdvr " << path << " --help: " << helps[k].err;
      const HelpSection section = HelpExamples(helps[k].out);
      pages.push_back({path, section.commands, section.not_run});
      for (const auto& sub : Subcommands(helps[k].out)) {
        below.push_back(level[k]);
        below.back().push_back(sub);
      }
    }
    level = below;
  }
  return pages;
}

std::string PageName(const Page& p) {
  return "pbdvr " + (p.path.empty() ? "" : p.path + " ") + "--help";
}

// Runs each group of examples in its own scratch folder, two groups at a time.
std::vector<std::string> RunGroups(const std::vector<std::vector<Example>>& groups) {
  std::vector<std::vector<std::string>> failures(groups.size());
  std::mutex mu;
  size_t next = 0;
  auto worker = [&] {
    while (true) {
      size_t k;
      {
        std::lock_guard<std::mutex> lock(mu);
        if (next == groups.size()) return;
        k = next++;
      }
      failures[k] = RunInOrder(groups[k]);
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  std::vector<std::string> all;
  for (const auto& f : failures) all.insert(all.end(), f.begin(), f.end());
  return all;
}

std::string Joined(const std::vector<std::string>& messages) {
  std::string text;
  for (const auto& m : messages) text += m + "\n";
  return text;
}

// Commands whose examples are shown but not run, and why (their --help says so too).
const std::set<std::string> kNotRun = {
    "report",  // the full report runs minutes; `report thesis --help` runs --quick
};

TEST(Examples, EveryHelpPageHasItsOwn) {
  const auto pages = WalkHelp();
  ASSERT_GT(pages.size(), 40u) << "the command tree walk found too few pages";
  std::map<std::vector<std::string>, std::string> first_page;
  std::set<std::string> not_run;
  for (const auto& p : pages) {
    EXPECT_FALSE(p.examples.empty()) << PageName(p) << " has no Example: section";
    if (!p.not_run.empty()) not_run.insert(p.path);
    if (p.examples.empty()) continue;
    const auto [it, fresh] = first_page.emplace(p.examples, PageName(p));
    EXPECT_TRUE(fresh) << PageName(p) << " shows the same examples as " << it->second;
  }
  EXPECT_EQ(not_run, kNotRun) << "a page's examples were marked not run (or run again): update "
                                 "kNotRun with the reason";
}

TEST(Examples, HelpExamplesRun) {
  std::vector<std::vector<Example>> groups;
  size_t count = 0;
  for (const auto& p : WalkHelp()) {
    // The report example runs in ReportHelpExampleRunsAndOneThreadGivesTheSameReport.
    if (!p.not_run.empty() || p.path == "report thesis") continue;
    std::vector<Example> group;
    for (const auto& c : p.examples) group.push_back({PageName(p), c});
    count += group.size();
    if (!group.empty()) groups.push_back(group);
  }
  ASSERT_GT(count, 50u);
  const auto failures = RunGroups(groups);
  EXPECT_TRUE(failures.empty()) << failures.size() << " of " << count << " help examples failed:\n"
                                << Joined(failures);
}

// `pbdvr report thesis --help`: its example is the quick report, about a minute of work, so it
// runs here, as a test of its own, and not among the others. The same report is then made on
// one thread and must have the same bytes, but for the untracked run-time files: the example
// ran on the default threads (every core), so the suite makes the quick report twice, not once
// for this test and twice more for a threads test.
TEST(Examples, ReportHelpExampleRunsAndOneThreadGivesTheSameReport) {
  const RunResult r = RunPbdvr({"report", "thesis", "--help"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<Example> group;
  for (const auto& c : HelpExamples(r.out).commands)
    group.push_back({"pbdvr report thesis --help", c});
  ASSERT_EQ(group.size(), 1u);
  const std::string& example = group[0].command;
  const size_t o = example.find(" -o ");
  ASSERT_TRUE(example.starts_with("pbdvr report thesis --quick") && o != std::string::npos &&
              example.find(' ', o + 4) == std::string::npos)
      << "the check below needs the example to be `pbdvr report thesis --quick ... -o DIR`: "
      << example;
  const std::string out = example.substr(o + 4);
  group.push_back({"one thread", "pbdvr --threads 1 report thesis --quick -o one-thread"});
  group.push_back(
      {"same report on one thread",
       "diff -rq -x '*_timing.csv' " + out + " one-thread && test -s " + out + "/README.md"});
  const auto failures = RunInOrder(group, std::chrono::seconds(600));
  EXPECT_TRUE(failures.empty()) << Joined(failures);
}

TEST(Examples, ReadmeCommandsRun) {
  const std::string readme = ReadText(std::string(PBDVR_SOURCE_DIR) + "/README.md");
  std::vector<Example> examples;
  for (const auto& [line, command] : MarkdownCommands(readme)) {
    examples.push_back({"README.md:" + std::to_string(line), command});
  }
  ASSERT_GT(examples.size(), 10u);
  const auto failures = RunInOrder(examples);
  EXPECT_TRUE(failures.empty()) << failures.size() << " of " << examples.size()
                                << " README commands failed:\n"
                                << Joined(failures);
}

// The guard itself can fail: an example reading a file nothing made, one with a usage error,
// one that is fine, and one whose background job would outlive it.
TEST(Examples, GuardCatchesBrokenExamples) {
  const auto failures = RunInOrder({{"a", "pbdvr synth ch4-exp1 --seed 1 -o a.db"},
                                    {"b", "pbdvr info a.db"},
                                    {"c", "pbdvr info made_by_nothing.db"},
                                    {"d", "pbdvr synth --no-such-flag"},
                                    {"e", "sleep 30 & pbdvr info a.db"}});
  ASSERT_EQ(failures.size(), 2u) << Joined(failures);
  EXPECT_NE(failures[0].find("c, example 3: `pbdvr info made_by_nothing.db`"), std::string::npos)
      << failures[0];
  EXPECT_NE(failures[0].find("exit 1; stderr:\npbdvr: error: "), std::string::npos)
      << "the failure shows pbdvr's stderr: " << failures[0];
  EXPECT_NE(failures[1].find("exit 2"), std::string::npos) << failures[1];
  // A file in the repository root that is not in the folders the scratch sees is missing.
  EXPECT_EQ(RunInOrder({{"f", "pbdvr info README.md"}}).size(), 1u);
}

TEST(Examples, Parsers) {
  const std::string help =
      "Usage: pbdvr x\n\nSubcommands:\n  train   Train\n  score   Score a long\n"
      "                          description\n\nExamples:\n  pbdvr synth a -o b \\\n"
      "      --seed 2\n  pbdvr info b\nNotes: pbdvr not this\n  pbdvr nor this\n";
  EXPECT_EQ(Subcommands(help), (std::vector<std::string>{"train", "score"}));
  EXPECT_EQ(HelpExamples(help).commands,
            (std::vector<std::string>{"pbdvr synth a -o b --seed 2", "pbdvr info b"}));
  EXPECT_EQ(HelpExamples(help).not_run, "");
  const HelpSection skipped =
      HelpExamples("Example (not run by the tests: needs a glove):\n  pbdvr calibrate glove\n");
  EXPECT_EQ(skipped.commands, std::vector<std::string>{"pbdvr calibrate glove"});
  EXPECT_EQ(skipped.not_run, "needs a glove");
  const std::string md =
      "text pbdvr x\n```\nbuild/bin/pbdvr a \\\n    b\ncmake ..\n```\n```sh not-run\n"
      "pbdvr capture\n```\n    pbdvr indented\n```sh\npbdvr c # note\n```\n"
      "| `x` | `pbdvr not-this` | `pbdvr d -o e`; `cmake`; `pbdvr f` |\n";
  const auto cmds = MarkdownCommands(md);
  ASSERT_EQ(cmds.size(), 4u);
  EXPECT_EQ(cmds[0], (std::pair<int, std::string>{3, "build/bin/pbdvr a b"}));
  EXPECT_EQ(cmds[1], (std::pair<int, std::string>{12, "pbdvr c # note"}));
  EXPECT_EQ(cmds[2], (std::pair<int, std::string>{14, "pbdvr d -o e"}));
  EXPECT_EQ(cmds[3], (std::pair<int, std::string>{14, "pbdvr f"}));
}

}  // namespace
}  // namespace pbdvr::testing
