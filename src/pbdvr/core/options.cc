#include "pbdvr/core/options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"

namespace pbdvr {
namespace {

template <class T>
T ParseInt(const std::string& s, std::string_view key, std::string_view source) {
  T v{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    Fail("{}: option '{}': '{}' is not a whole number in range", source, key, s);
  }
  return v;
}

double ParseDouble(const std::string& s, std::string_view key, std::string_view source) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) {
    Fail("{}: option '{}': '{}' is not a finite number", source, key, s);
  }
  return v;
}

// Levenshtein distance: insertions, deletions and substitutions of one character.
size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// " (did you mean 'x'?)" for the key of `section` at most two edits from `name` (a typo or a
// renamed key such as speed_mps -> speed_m_s), else empty.
std::string DidYouMean(const std::vector<OptionRegistry::Field>& fields, const std::string& section,
                       std::string_view name) {
  std::string best;
  size_t best_distance = 3;
  for (const auto& f : fields) {
    if (f.key.compare(0, section.size() + 1, section + ".") != 0) continue;
    const std::string candidate = f.key.substr(section.size() + 1);
    if (const size_t d = EditDistance(name, candidate); d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

[[noreturn]] void NotAChoice(const std::string& key, const std::string& value,
                             const std::vector<std::string>& choices) {
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
  Fail("option '{}': '{}' is not one of {}", key, value, list);
}

}  // namespace

OptionRegistry::Field& OptionRegistry::NewField(std::string_view section, std::string_view name,
                                                std::string type, std::string help) {
  const std::string key = std::string(section) + "." + std::string(name);
  if (Find(key)) throw std::logic_error("option registered twice: " + key);
  Field f;
  f.key = key;
  f.type = std::move(type);
  f.help = std::move(help);
  fields_.push_back(std::move(f));
  return fields_.back();
}

void OptionRegistry::Add(std::string_view section, std::string_view name, int* field,
                         std::string help) {
  Field& f = NewField(section, name, "int", std::move(help));
  f.set = [field, key = f.key](const std::string& s) { *field = ParseInt<int>(s, key, "value"); };
  f.get = [field] { return std::to_string(*field); };
  f.default_text = f.get();
}

void OptionRegistry::Add(std::string_view section, std::string_view name, int64_t* field,
                         std::string help) {
  Field& f = NewField(section, name, "int", std::move(help));
  f.set = [field, key = f.key](const std::string& s) {
    *field = ParseInt<int64_t>(s, key, "value");
  };
  f.get = [field] { return std::to_string(*field); };
  f.default_text = f.get();
}

void OptionRegistry::Add(std::string_view section, std::string_view name, uint64_t* field,
                         std::string help) {
  Field& f = NewField(section, name, "int", std::move(help));
  f.set = [field, key = f.key](const std::string& s) {
    *field = ParseInt<uint64_t>(s, key, "value");
  };
  f.get = [field] { return std::to_string(*field); };
  f.default_text = f.get();
}

void OptionRegistry::Add(std::string_view section, std::string_view name, double* field,
                         std::string help) {
  Field& f = NewField(section, name, "float", std::move(help));
  f.set = [field, key = f.key](const std::string& s) { *field = ParseDouble(s, key, "value"); };
  f.get = [field] {
    std::string t = FormatNumber(*field);
    if (t.find_first_of(".eE") == std::string::npos) t += ".0";  // stays a TOML float
    return t;
  };
  f.default_text = f.get();
}

void OptionRegistry::Add(std::string_view section, std::string_view name, bool* field,
                         std::string help) {
  Field& f = NewField(section, name, "bool", std::move(help));
  f.set = [field, key = f.key](const std::string& s) {
    if (s == "true" || s == "1" || s == "on" || s == "yes") {
      *field = true;
    } else if (s == "false" || s == "0" || s == "off" || s == "no") {
      *field = false;
    } else {
      Fail("option '{}': '{}' is not true or false", key, s);
    }
  };
  f.get = [field] { return std::string(*field ? "true" : "false"); };
  f.default_text = f.get();
}

void OptionRegistry::Add(std::string_view section, std::string_view name, std::string* field,
                         std::string help) {
  Field& f = NewField(section, name, "string", std::move(help));
  f.set = [field](const std::string& s) { *field = s; };
  f.get = [field] { return Quote(*field); };
  f.default_text = f.get();
}

void OptionRegistry::AddChoiceField(std::string_view section, std::string_view name,
                                    std::vector<std::string> choices,
                                    std::function<void(size_t)> set,
                                    std::function<std::string()> current, std::string help) {
  Field& f = NewField(section, name, "choice", std::move(help));
  f.choices = choices;
  f.set = [set = std::move(set), choices, key = f.key](const std::string& s) {
    for (size_t i = 0; i < choices.size(); ++i) {
      if (choices[i] == s) {
        set(i);
        return;
      }
    }
    NotAChoice(key, s, choices);
  };
  f.get = [current = std::move(current)] { return Quote(current()); };
  f.default_text = f.get();
}

void OptionRegistry::Alias(std::string_view key, std::string_view alias) {
  for (auto& f : fields_) {
    if (f.key == key) {
      f.aliases.emplace_back(alias);
      return;
    }
  }
  throw std::logic_error("alias for unknown option " + std::string(key));
}

void OptionRegistry::Renamed(std::string_view section, std::string_view old_name,
                             std::string_view new_name) {
  const std::string prefix = std::string(section) + ".";
  Rename r{prefix + std::string(old_name), prefix + std::string(new_name)};
  if (!Find(r.new_key)) throw std::logic_error("renamed to unknown option " + r.new_key);
  if (Find(r.old_key)) throw std::logic_error("renamed option still registered: " + r.old_key);
  renamed_.push_back(std::move(r));
}

void OptionRegistry::RenamedValue(std::string_view key, std::string_view old_value,
                                  std::string_view new_value) {
  for (auto& f : fields_) {
    if (f.key != key) continue;
    if (f.type != "choice") break;
    f.set = [set = std::move(f.set), key = f.key, old_value = std::string(old_value),
             new_value = std::string(new_value)](const std::string& s) {
      if (s == old_value) Fail("option '{}': '{}' was renamed '{}'", key, old_value, new_value);
      set(s);
    };
    return;
  }
  throw std::logic_error("renamed value of an unknown choice " + std::string(key));
}

const std::string* OptionRegistry::RenamedTo(std::string_view old_key) const {
  for (const auto& r : renamed_) {
    if (r.old_key == old_key) return &r.new_key;
  }
  return nullptr;
}

const OptionRegistry::Field* OptionRegistry::Find(std::string_view key) const {
  for (const auto& f : fields_) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

void OptionRegistry::Set(std::string_view key, const std::string& value, std::string_view source) {
  const Field* f = Find(key);
  if (const std::string* renamed = f ? nullptr : RenamedTo(key)) {
    Fail("{}: option '{}' was renamed '{}'", source, key, *renamed);
  }
  if (!f) Fail("{}: unknown option '{}'", source, key);
  try {
    f->set(value);
  } catch (const Error& e) {
    Fail("{}: {}", source, e.what());
  }
}

void OptionRegistry::ApplyTomlText(std::string_view text, std::string_view source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    Fail("{}:{}: not valid TOML: {}", source, e.source().begin.line, e.description());
  }
  std::set<std::string> sections;
  for (const auto& f : fields_) sections.insert(f.key.substr(0, f.key.find('.')));
  for (const auto& [section_key, node] : root) {
    const std::string section(section_key.str());
    if (!sections.count(section)) continue;  // another command's section
    const toml::table* table = node.as_table();
    if (!table) Fail("{}: '{}' must be a [section]", source, section);
    for (const auto& [name_key, value] : *table) {
      const std::string key = section + "." + std::string(name_key.str());
      const Field* f = Find(key);
      if (const std::string* renamed = f ? nullptr : RenamedTo(key)) {
        Fail("{}: [{}] '{}' was renamed '{}'", source, section, name_key.str(),
             renamed->substr(section.size() + 1));
      }
      if (!f) {
        Fail("{}: [{}] has no key '{}'{}", source, section, name_key.str(),
             DidYouMean(fields_, section, name_key.str()));
      }
      std::string text_value;
      if (auto s = value.as_string()) {
        text_value = s->get();
      } else if (auto i = value.as_integer()) {
        text_value = std::to_string(i->get());
      } else if (auto d = value.as_floating_point()) {
        text_value = FormatNumber(d->get());
      } else if (auto b = value.as_boolean()) {
        text_value = b->get() ? "true" : "false";
      } else {
        Fail("{}: [{}] {}: expected a number, string or boolean", source, section, name_key.str());
      }
      Set(key, text_value, source);
    }
  }
}

void OptionRegistry::ApplyTomlFile(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    if (e.source().begin.line == 0) Fail("{}: cannot read: {}", path, e.description());
    Fail("{}:{}: not valid TOML: {}", path, e.source().begin.line, e.description());
  }
  std::ostringstream ss;
  ss << root;
  ApplyTomlText(ss.str(), path);
}

std::string OptionRegistry::ToToml() const {
  std::map<std::string, std::vector<const Field*>> by_section;
  std::vector<std::string> order;
  for (const auto& f : fields_) {
    const std::string section = f.key.substr(0, f.key.find('.'));
    if (!by_section.count(section)) order.push_back(section);
    by_section[section].push_back(&f);
  }
  std::string out;
  for (const auto& section : order) {
    out += "[" + section + "]\n";
    for (const Field* f : by_section[section]) {
      out += "# " + f->help + "\n";
      out += f->key.substr(section.size() + 1) + " = " + f->get() + "\n";
    }
    out += "\n";
  }
  return out;
}

}  // namespace pbdvr
