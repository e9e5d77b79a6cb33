#pragma once
// The options registry: one description of every stage's Options fields serves the command line
// (`--hmm.states 10`), experiment files (`[hmm] states = 10`), --help (default and comment) and
// the resolved config written beside each run's outputs. An Options struct describes itself:
//
//   void HmmOptions::Describe(OptionRegistry& r, std::string_view section) {
//     r.Add(section, "states", &num_states, "number of hidden states Q");
//   }
//
// A choice is an enum with a name table and a ToString (enum_names.h): flags, files, --help and
// the resolved config see the names, the code compares enumerators:
//
//     r.AddEnum(section, "mode", &mode, kSelectionModeNames, "HMM observations");
//
// Precedence: defaults < TOML file(s) < command-line flags.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace pbdvr {

class OptionRegistry {
 public:
  struct Field {
    std::string key;                   // "section.name"
    std::string type;                  // int, float, bool, string, choice
    std::string help;                  // one line
    std::string default_text;          // value at registration, as TOML text
    std::vector<std::string> choices;  // for type "choice"
    std::vector<std::string> aliases;  // extra long flags ("threshold" for "cluster.threshold")
    std::function<void(const std::string&)> set;  // parses text; throws pbdvr::Error
    std::function<std::string()> get;             // current value as TOML text
  };

  void Add(std::string_view section, std::string_view name, int* field, std::string help);
  void Add(std::string_view section, std::string_view name, int64_t* field, std::string help);
  void Add(std::string_view section, std::string_view name, uint64_t* field, std::string help);
  void Add(std::string_view section, std::string_view name, double* field, std::string help);
  void Add(std::string_view section, std::string_view name, bool* field, std::string help);
  void Add(std::string_view section, std::string_view name, std::string* field, std::string help);
  // A choice held as an enum: `names` (in --help's order) are the accepted values (type
  // "choice"; another value is the error "option 'key': 'x' is not one of a|b").
  // `names` must outlive the registry (a constexpr table); it may leave out enumerators that
  // only the C++ API offers. The value is shown as ToString(*field) (found next to the enum),
  // so such an enumerator still shows its name in the resolved config.
  template <class E>
  void AddEnum(std::string_view section, std::string_view name, E* field,
               std::type_identity_t<std::span<const std::pair<E, std::string_view>>> names,
               std::string help) {
    static_assert(std::is_enum_v<E>);
    std::vector<std::string> choices;
    for (const auto& entry : names) choices.emplace_back(entry.second);
    AddChoiceField(
        section, name, std::move(choices), [field, names](size_t i) { *field = names[i].first; },
        [field] { return std::string(ToString(*field)); }, std::move(help));
  }
  // A short flag name for an existing key: `--threshold` for `cluster.threshold`.
  void Alias(std::string_view key, std::string_view alias);
  // The old name of a key of `section` (`seed`, now `random_seed`): a TOML key, a Set() (the
  // Python options) or a command-line flag (cli::OptionBinding) of that name is a one-line
  // error naming the new key, not an unknown key. It is in no --help and no resolved config.
  void Renamed(std::string_view section, std::string_view old_name, std::string_view new_name);
  // The old value of the choice `key` (`bound`, now `errbound`): the same one-line error.
  void RenamedValue(std::string_view key, std::string_view old_value, std::string_view new_value);
  struct Rename {
    std::string old_key, new_key;  // "section.name"
  };
  const std::vector<Rename>& renamed() const { return renamed_; }

  const std::vector<Field>& fields() const { return fields_; }
  const Field* Find(std::string_view key) const;

  // Sets `key` from text; `source` names where the text came from for error messages.
  void Set(std::string_view key, const std::string& value, std::string_view source);
  // Applies a TOML file: keys of sections this registry knows must exist (typos are errors);
  // sections it does not know are left for other commands (for example [experiment]).
  void ApplyTomlFile(const std::string& path);
  void ApplyTomlText(std::string_view text, std::string_view source);
  // The resolved configuration as TOML, grouped by section, with each field's comment.
  std::string ToToml() const;

 private:
  Field& NewField(std::string_view section, std::string_view name, std::string type,
                  std::string help);
  // A choice among `choices`: set(i) stores choice i, current() names the stored value.
  void AddChoiceField(std::string_view section, std::string_view name,
                      std::vector<std::string> choices, std::function<void(size_t)> set,
                      std::function<std::string()> current, std::string help);
  const std::string* RenamedTo(std::string_view old_key) const;  // the new key, or null
  std::vector<Field> fields_;
  std::vector<Rename> renamed_;
};

}  // namespace pbdvr
