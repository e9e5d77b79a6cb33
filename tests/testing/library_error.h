#pragma once
// Library errors in tests (header-only, GoogleTest and pbdvr/core/error.h only).

#include <string>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"

namespace pbdvr::testing {

// The message of the pbdvr::Error that `f()` throws. A test failure when it throws nothing or a
// UsageError: library code throws Error only, since whether a bad value was typed on the command
// line is known only at the CLI (issue 17).
template <class F>
std::string LibraryErrorOf(F&& f) {
  try {
    f();
  } catch (const UsageError& e) {
    ADD_FAILURE() << "a library threw UsageError: " << e.what();
    return e.what();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no pbdvr::Error thrown";
  return {};
}

}  // namespace pbdvr::testing
