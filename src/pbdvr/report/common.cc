#include "pbdvr/report/common.h"

#include <system_error>

#include <fmt/format.h>

#include "pbdvr/core/random.h"
#include "pbdvr/synth/registry.h"

namespace pbdvr::report {

ScratchDir::ScratchDir(const std::string& tag, uint64_t seed) {
  // The object's address mixed into the name: two chapters (or two reports) running at once
  // never share a folder.
  dir_ = std::filesystem::temp_directory_path() /
         fmt::format("pbdvr-{}-{}-{}", tag, seed,
                     Rng(seed ^ reinterpret_cast<uintptr_t>(this)).NextU64());
  std::filesystem::create_directories(dir_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

std::string GenerateSynthetic(const std::string& name, uint64_t seed, const std::string& out) {
  synth::GeneratorRequest request;
  request.random_seed = seed;
  request.out = out;
  request.overwrite = true;
  return synth::FindGenerator(name).run(request);
}

std::string SyntheticSource(const std::string& generator, uint64_t seed) {
  return fmt::format("synthetic (pbdvr synth {}, seed {})", generator, seed);
}

}  // namespace pbdvr::report
