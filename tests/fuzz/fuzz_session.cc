// Fuzzes the session reader and validator on arbitrary bytes (seeded with real sessions): any
// file must open and validate, or give a pbdvr::Error, never a crash.

#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "pbdvr/core/error.h"
#include "pbdvr/session/demos.h"
#include "pbdvr/session/inspect.h"
#include "pbdvr/session/session.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/pbdvr-fuzz-session-" + std::to_string(::getpid()) + ".db";
  for (const char* side : {"-wal", "-shm", "-journal"}) ::unlink((path + side).c_str());
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    pbdvr::session::SessionReader r(path);
    (void)r.Meta();
    (void)r.Devices();
    (void)r.Objects();
    (void)r.Frames();
    (void)r.TrackerSamples();
    (void)r.GloveSamples();
    (void)r.ObjectPoses();
    (void)r.Contacts();
    (void)r.Gaps();
    (void)r.Calibrations();
    (void)pbdvr::session::SessionSummary(r);
    try {
      (void)pbdvr::session::ExtractDemonstrations(r);
    } catch (const pbdvr::Error&) {
    }
  } catch (const pbdvr::Error&) {
  }
  (void)pbdvr::session::ValidateSession(path, {});
  return 0;
}
