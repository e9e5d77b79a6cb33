#pragma once
// An environment variable set for the life of a test's object, then as it was before (unset if
// it was unset): for the variables pbdvr reads (PBDVR_PLUGIN_DIR), and the pbdvr runs of the
// test inherit it.

#include <cstdlib>
#include <optional>
#include <string>

namespace pbdvr::testing {

class ScopedEnv {
 public:
  ScopedEnv(std::string name, const std::string& value) : name_(std::move(name)) {
    if (const char* old = std::getenv(name_.c_str())) old_ = old;
    ::setenv(name_.c_str(), value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_.c_str(), old_->c_str(), 1);
    } else {
      ::unsetenv(name_.c_str());
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> old_;
};

}  // namespace pbdvr::testing
