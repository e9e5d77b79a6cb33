#include "cli_options.h"

#include <algorithm>

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/version.h"

namespace pbdvr::cli {
namespace {

// The command line's words after the program's name; while unset, or when help is asked for,
// every flag counts as given.
std::vector<std::string_view> g_words;
bool g_every_flag = true;

// Whether `--name` is among the words, alone or as `--name=value`.
bool Given(std::string_view name) {
  if (g_every_flag) return true;
  return std::any_of(g_words.begin(), g_words.end(), [&](std::string_view w) {
    return w.substr(0, name.size()) == name && (w.size() == name.size() || w[name.size()] == '=');
  });
}

}  // namespace

void SetCommandLine(int argc, char** argv) {
  g_words.assign(argv + 1, argv + argc);
  g_every_flag = std::any_of(g_words.begin(), g_words.end(),
                             [](std::string_view w) { return w == "-h" || w == "--help"; });
}

OptionBinding::OptionBinding(CLI::App* cmd, OptionRegistry* registry) : registry_(registry) {
  cmd->add_option("--config", config_files_,
                  "experiment TOML file(s); keys [section] name = value, same as the flags")
      ->check(CLI::ExistingFile);
}

void OptionBinding::AddFieldFlags(CLI::App* cmd) {
  // Old names of keys (hidden): a usage error that names the new one.
  for (const auto& r : registry_->renamed()) {
    if (!Given("--" + r.old_key)) continue;
    cmd->add_option_function<std::string>(
           "--" + r.old_key,
           [r](const std::string&) {
             throw UsageError(fmt::format("--{} was renamed --{}", r.old_key, r.new_key));
           })
        ->group("");
  }
  for (const auto& f : registry_->fields()) {
    const auto given = [](const std::string& name) { return Given("--" + name); };
    if (!given(f.key) && std::none_of(f.aliases.begin(), f.aliases.end(), given)) continue;
    std::string names = "--" + f.key;
    for (const auto& a : f.aliases) names += ",--" + a;
    std::string help = f.help + " (default " + f.default_text + ")";
    if (!f.choices.empty()) {
      std::string c;
      for (const auto& x : f.choices) c += (c.empty() ? "" : "|") + x;
      help += " [" + c + "]";
    }
    const std::string key = f.key;
    auto* opt = cmd->add_option_function<std::string>(
        names, [this, key](const std::string& v) { flags_.emplace_back(key, v); }, help);
    opt->type_name(f.type == "choice"  ? "CHOICE"
                   : f.type == "float" ? "FLOAT"
                   : f.type == "int"   ? "INT"
                   : f.type == "bool"  ? "BOOL"
                                       : "TEXT");
    opt->group("Options (also [section] keys in --config files)");
  }
}

void OptionBinding::Resolve() {
  for (const auto& path : config_files_) registry_->ApplyTomlFile(path);
  for (const auto& [key, value] : flags_) {
    try {
      registry_->Set(key, value, "command line");
    } catch (const Error& e) {
      throw UsageError(e.what());
    }
  }
}

void Flags::Bind(CLI::App* cmd) {
  if (binding_) Fail("Flags::Bind called twice");
  binding_ = std::make_unique<OptionBinding>(cmd, &registry);
  cmd->preparse_callback([this, cmd](std::size_t) {
    binding_->AddFieldFlags(cmd);
    for (const auto& f : after_bind_) f();
  });
}

void Flags::Resolve() {
  binding_->Resolve();
  for (const auto& check : checks_) {
    RequireValid(check());
  }
}

void RequireValid(const std::string& why) {
  if (!why.empty()) throw UsageError(why);
}

CLI::App* GetOrAddGroup(CLI::App& app, const std::string& name, const std::string& description) {
  for (CLI::App* existing : app.get_subcommands([](CLI::App*) { return true; })) {
    if (existing->get_name() == name) return existing;
  }
  CLI::App* group = app.add_subcommand(name, description);
  group->require_subcommand(1);
  return group;
}

namespace {

// `line` broken at spaces outside quotes into pieces of at most `width` characters (a longer
// word, or an option with its value, stays whole), joined by " \\" and a newline with `indent`.
std::string WrapCommand(const std::string& line, size_t width, const std::string& indent) {
  std::vector<std::string> words;
  std::string word;
  char quote = 0;
  for (char c : line) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '\'' || c == '"') {
      quote = c;
    } else if (c == ' ') {
      if (!word.empty()) words.push_back(word);
      word.clear();
      continue;
    }
    word += c;
  }
  if (!word.empty()) words.push_back(word);
  // An option stays on one line with its value ("-o out.json", "--x -0.3").
  auto is_option = [](const std::string& w) {
    return w.size() > 1 && w[0] == '-' && !(w[1] >= '0' && w[1] <= '9') && w[1] != '.';
  };
  std::vector<std::string> units;
  for (size_t i = 0; i < words.size(); ++i) {
    if (is_option(words[i]) && i + 1 < words.size() && !is_option(words[i + 1])) {
      units.push_back(words[i] + " " + words[i + 1]);
      ++i;
    } else {
      units.push_back(words[i]);
    }
  }
  std::string out, current;
  for (const auto& w : units) {
    if (!current.empty() && current.size() + 1 + w.size() + 2 > width) {
      out += current + " \\\n" + indent;
      current.clear();
    }
    current += (current.empty() ? "" : " ") + w;
  }
  return out + current;
}

void Examples(CLI::App* cmd, const std::string& heading, const std::vector<std::string>& commands,
              std::string_view after, std::string_view before) {
  std::string text(before);
  if (!text.empty() && text.back() != '\n') text += '\n';
  text += heading + "\n";
  for (const auto& c : commands) text += "  " + WrapCommand(c, 94, "      ") + "\n";
  text += after;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  cmd->footer(text);
}

}  // namespace

void SetExamples(CLI::App* cmd, const std::vector<std::string>& commands, std::string_view after,
                 std::string_view before) {
  Examples(cmd, commands.size() == 1 ? "Example:" : "Examples:", commands, after, before);
}

void SetExamplesNotRun(CLI::App* cmd, std::string_view why,
                       const std::vector<std::string>& commands, std::string_view after,
                       std::string_view before) {
  Examples(cmd,
           std::string(commands.size() == 1 ? "Example" : "Examples") +
               " (not run by the tests: " + std::string(why) + "):",
           commands, after, before);
}

std::string ResolvedConfig(const OptionRegistry& registry, const Context& ctx, uint64_t seed) {
  std::string out = fmt::format("# resolved configuration written by pbdvr {}\n", kVersion);
  if (!ctx.argv_line.empty()) out += "# command: " + ctx.argv_line + "\n";
  if (seed) out += fmt::format("# seed: {}\n", seed);
  out += "\n" + registry.ToToml();
  return out;
}

}  // namespace pbdvr::cli
