// A plugin for plugin_test.cc: libpbdvr_coretest.so in the test's own folder.

#include "pbdvr/core/plugin.h"
#include "plugin_test_api.h"

namespace {
int Twice(int x) { return 2 * x; }
const pbdvr::testing::CoreTestApi kApi{&Twice};
}  // namespace

PBDVR_PLUGIN_ENTRY(coretest, pbdvr::testing::CoreTestApi, kApi)
