#pragma once
// What the report's chapters share: a scratch folder for the data they generate, the generator
// call, and the provenance line of a synthetic table.

#include <cstdint>
#include <filesystem>
#include <string>

namespace pbdvr::report {

// A fresh folder under the system temp dir (unique per report run and chapter), removed with its
// contents on destruction.
class ScratchDir {
 public:
  ScratchDir(const std::string& tag, uint64_t seed);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& dir() const { return dir_; }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

// Runs the synthetic generator `name` (`pbdvr synth NAME --seed SEED -o OUT --overwrite`);
// returns its summary line.
std::string GenerateSynthetic(const std::string& name, uint64_t seed, const std::string& out);

// "synthetic (pbdvr synth GENERATOR, seed SEED)", the source line of a table.
std::string SyntheticSource(const std::string& generator, uint64_t seed);

}  // namespace pbdvr::report
