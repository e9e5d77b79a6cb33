// `pbdvr calibrate registration POINTS.csv -o registration.json`: world_from_transmitter from
// tracker readings at known world positions (thesis 3.1: the Polhemus frame matched with the
// virtual environment), by least squares, with the residual of every point.

#include <fmt/format.h>

#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/hand/registration.h"

namespace pbdvr::cli {

void AddCommands_calibrate_registration(CLI::App& app, Context& ctx) {
  auto* group =
      GetOrAddGroup(app, "calibrate", "Calibrations: glove sensors, tracker registration");
  SetExamples(
      group,
      {"pbdvr calibrate registration datasets/examples/registration_pairs.csv -o "
       "registration.json"},
      "The registration takes a capture's tracker frame into its scene's (--registration of\n"
      "pbdvr grasping and pbdvr tasks). Glove calibration needs the glove on a hand: pbdvr\n"
      "calibrate glove --help.");
  auto* cmd = group->add_subcommand(
      "registration",
      "world_from_transmitter from point pairs (CSV tracker_x,tracker_y,tracker_z,world_x,"
      "world_y,world_z, metres) by least squares; residuals reported");
  SetExamples(
      cmd,
      {"pbdvr calibrate registration datasets/examples/registration_pairs.csv -o registration.json",
       "pbdvr calibrate registration datasets/examples/registration_pairs.csv "
       "--registration.max_rms_residual_m 0.002 -o checked.json"},
      "Exit status 1 also when the RMS residual exceeds registration.max_rms_residual_m (the "
      "file\nis written). `pbdvr grasping` and `pbdvr tasks` take the result with --registration.");
  struct State : StageFlags<hand::RegistrationOptions> {
    std::string in, out;
  };
  auto st = std::make_shared<State>();
  cmd->add_option("POINTS", st->in, "point pairs CSV")->required();
  cmd->add_option("-o,--output", st->out, "registration JSON to write")->required();
  st->Bind(cmd, "registration");
  cmd->callback([st, &ctx] {
    st->Resolve();
    const auto result = hand::RegisterTransmitter(st->options, hand::ReadPointPairs(st->in));
    WriteFileAtomic(st->out, hand::RegistrationToJsonText(result));
    if (result.status != hand::RegistrationResult::Status::kOk) {
      Warn(result.message);
      ctx.exit_code = 1;
    }
    fmt::print("wrote {}: {}\n", st->out, result.summary);
  });
}

}  // namespace pbdvr::cli
