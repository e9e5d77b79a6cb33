#pragma once
// Errors at the boundaries: bad user input and failed external operations throw pbdvr::Error,
// whose message is one line naming the file, row and field; the CLI prints it and exits 1.

#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace pbdvr {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A command line that cannot be run as given (exit code 2). Thrown by the CLI and the Python
// bindings only, where a value is known to be typed by the user; library code throws Error.
class UsageError : public Error {
 public:
  using Error::Error;
};

// "FILE:ROW: field 'F': MESSAGE" (row or field omitted when row < 0 or field is empty).
std::string Located(std::string_view file, long row, std::string_view field,
                    std::string_view message);

template <class... Args>
[[noreturn]] void Fail(fmt::format_string<Args...> format, Args&&... args) {
  throw Error(fmt::format(format, std::forward<Args>(args)...));
}

[[noreturn]] void FailAt(std::string_view file, long row, std::string_view field,
                         std::string_view message);

}  // namespace pbdvr
