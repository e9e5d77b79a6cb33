#pragma once
// Names of the enumerators of a choice (issue 17), in the manner of Ceres's XToString and
// StringToX: one table per enum gives each enumerator the name that flags, TOML files, --help,
// the resolved config and JSON outputs use, so code compares enums and only the edges see text.
//
//   enum class Profile { kTrapezoid, kMinJerk };
//   inline constexpr EnumName<Profile> kProfileNames[] = {{Profile::kTrapezoid, "trapezoid"},
//                                                         {Profile::kMinJerk, "minjerk"}};
//   inline std::string_view ToString(Profile p) { return NameOf(p, kProfileNames); }
//
// OptionRegistry::AddEnum registers a field with its table and shows its value by ToString
// (options.h).

#include <iterator>
#include <optional>
#include <span>
#include <string_view>
#include <type_traits>
#include <utility>

namespace pbdvr {

template <class E>
using EnumName = std::pair<E, std::string_view>;
template <class E>
using EnumNames = std::span<const EnumName<E>>;

// The name of `value`, or "" when the table does not name it (a cast from a bad integer).
template <class E>
constexpr std::string_view NameOf(E value, std::type_identity_t<EnumNames<E>> names) {
  for (const auto& [v, name] : names) {
    if (v == value) return name;
  }
  return {};
}

// The enumerator named `text`, or nothing when no entry has that name.
template <class Table>
constexpr auto FromName(std::string_view text, const Table& names)
    -> std::optional<std::remove_cvref_t<decltype(std::begin(names)->first)>> {
  for (const auto& [v, name] : names) {
    if (name == text) return v;
  }
  return std::nullopt;
}

}  // namespace pbdvr
