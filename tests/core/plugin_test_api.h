#pragma once
// The interface of the test plugin of plugin_test.cc.

namespace pbdvr::testing {

struct CoreTestApi {
  static constexpr const char* kName = "coretest";
  static constexpr int kAbi = 7;
  int (*twice)(int) = nullptr;
};

}  // namespace pbdvr::testing
