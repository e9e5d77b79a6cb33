#pragma once
// Checks shared by the capture tests.

#include <string>

#include <gtest/gtest.h>

#include "pbdvr/session/inspect.h"

namespace pbdvr::capture {

// The captured file passes `pbdvr validate` with its defaults (one failure per problem).
inline void ExpectValid(const std::string& path) {
  for (const auto& p : session::ValidateSession(path, {})) ADD_FAILURE() << p;
}

}  // namespace pbdvr::capture
