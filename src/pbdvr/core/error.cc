#include "pbdvr/core/error.h"

namespace pbdvr {

std::string Located(std::string_view file, long row, std::string_view field,
                    std::string_view message) {
  std::string out(file);
  if (row >= 0) out += fmt::format(":{}", row);
  out += ": ";
  if (!field.empty()) out += fmt::format("field '{}': ", field);
  out += message;
  return out;
}

void FailAt(std::string_view file, long row, std::string_view field, std::string_view message) {
  throw Error(Located(file, row, field, message));
}

}  // namespace pbdvr
