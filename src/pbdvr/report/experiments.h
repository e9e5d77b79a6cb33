#pragma once
// The settings and scenes of the report's experiments, each kept once in the repository
// checkout the report runs from (the binary's compiled-in source folder, as for the figure
// scripts and datasets/thesis): experiments/NAME.toml, resolved as `pbdvr run
// experiments/NAME.toml` gives it to a step (`--config` file, then the step's own flags), and
// datasets/scenes/NAME.json.

#include <string>

#include "pbdvr/nurbs/demo_fit.h"
#include "pbdvr/scene/scene.h"
#include "pbdvr/traj/learn.h"

namespace pbdvr {
class OptionRegistry;
}

namespace pbdvr::report {

// The repository's `relative` path (PBDVR_SOURCE_DIR/relative); throws a one-line pbdvr::Error
// naming it when it does not exist.
std::string RepositoryFile(const std::string& relative);

// Applies experiments/NAME.toml to `registry` (its sections; the others are left alone), then
// the `--section.key VALUE` flags of the one step of [experiment] steps that contains `step`
// (no step when empty), in that order, as the step's command resolves them. Throws when no
// step or several contain `step`, and when the step sets a key of `registry` through a short
// flag (`--control-points`), which only its command knows.
void ApplyExperiment(OptionRegistry& registry, const std::string& name,
                     const std::string& step = "");

// Sets the keys of `registry` that `step` (a pbdvr command line) spells `--section.key VALUE`;
// the command's other flags (-o, --demos) are skipped. Throws, naming `source`, for a short
// flag of one of the keys (`--control-points` for nurbs.control_points).
void ApplyStepFlags(OptionRegistry& registry, const std::string& step, const std::string& source);

// `pbdvr nurbs fit`'s options (section [nurbs]) in the step of experiment NAME containing `step`.
nurbs::DemoFitOptions ExperimentFit(const std::string& name, const std::string& step);
// `pbdvr learn`'s options in the step of experiment NAME containing `step`, before ApplySeed.
traj::LearnOptions ExperimentLearn(const std::string& name, const std::string& step);

// datasets/scenes/NAME.json.
scene::Scene RepositoryScene(const std::string& name);

}  // namespace pbdvr::report
