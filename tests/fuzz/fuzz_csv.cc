// Fuzzes the CSV reader and the demonstrations / plain-text importers' parsing: any input must
// give either data or a pbdvr::Error, never a crash or an undefined behaviour.

#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/session/demos.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const pbdvr::CsvTable t = pbdvr::ParseCsv(text, "fuzz.csv");
    for (size_t r = 0; r < t.num_rows(); ++r) {
      for (int c = 0; c < static_cast<int>(t.header.size()); ++c) {
        try {
          (void)t.Number(r, c);
        } catch (const pbdvr::Error&) {
        }
      }
    }
  } catch (const pbdvr::Error&) {
  }
  static const std::string path = "/tmp/pbdvr-fuzz-csv-" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  try {
    const auto demos = pbdvr::session::ReadDemonstrationsCsv(path);
    for (const auto& d : demos) {
      if (d.t_s.size() != d.position_m.size()) __builtin_trap();
    }
  } catch (const pbdvr::Error&) {
  }
  return 0;
}
