#include "cli_options.h"

#include <fmt/format.h>

#include "pbdvr/core/error.h"
#include "pbdvr/version.h"

namespace pbdvr::cli {

OptionBinding::OptionBinding(CLI::App* cmd, OptionRegistry* registry) : registry_(registry) {
  cmd->add_option("--config", config_files_,
                  "experiment TOML file(s); keys [section] name = value, same as the flags")
      ->check(CLI::ExistingFile);
  for (const auto& f : registry->fields()) {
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

CLI::App* GetOrAddGroup(CLI::App& app, const std::string& name, const std::string& description) {
  for (CLI::App* existing : app.get_subcommands([](CLI::App*) { return true; })) {
    if (existing->get_name() == name) return existing;
  }
  CLI::App* group = app.add_subcommand(name, description);
  group->require_subcommand(1);
  return group;
}

std::string ResolvedConfig(const OptionRegistry& registry, const Context& ctx, uint64_t seed) {
  std::string out = fmt::format("# resolved configuration written by pbdvr {}\n", kVersion);
  if (!ctx.argv_line.empty()) out += "# command: " + ctx.argv_line + "\n";
  if (seed) out += fmt::format("# seed: {}\n", seed);
  out += "\n" + registry.ToToml();
  return out;
}

}  // namespace pbdvr::cli
