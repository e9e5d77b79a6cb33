#pragma once
// JSON model files.
// Gaussian-mixture model (the interchange format; any writer's file is accepted), exactly:
//   {"states": Q, "mixtures": M, "dim": D, "prior": [Q], "transmat": [Q][Q],
//    "weights": [Q][M], "means": [Q][M][D], "variances": [Q][M][D]}   (diagonal variances)
// Discrete multi-stream model (pbdvr's own format):
//   {"type": "discrete", "states": Q, "streams": S, "symbols": [L_1..L_S],
//    "prior": [Q], "transmat": [Q][Q], "emissions": [S][Q][L_s]}
// Reading validates shapes, finite numbers, stochastic rows (within 1e-6; entries >= 0) and
// positive variances; errors name the file and the key ("m.json: 'transmat[2]': ...").

#include <string>

#include "pbdvr/core/json.h"
#include "pbdvr/hmm/model.h"

namespace pbdvr::hmm {

Json GmmHmmToJson(const GaussianMixtureHmm& model);
GaussianMixtureHmm GmmHmmFromJson(const Json& json, const std::string& source);
Json DiscreteHmmToJson(const DiscreteHmm& model);
DiscreteHmm DiscreteHmmFromJson(const Json& json, const std::string& source);

// True for a discrete-model document ("type": "discrete" or an "emissions" key).
bool IsDiscreteHmmJson(const Json& json);

void WriteGmmHmm(const std::string& path, const GaussianMixtureHmm& model);  // atomic
GaussianMixtureHmm ReadGmmHmm(const std::string& path);
void WriteDiscreteHmm(const std::string& path, const DiscreteHmm& model);  // atomic
DiscreteHmm ReadDiscreteHmm(const std::string& path);

}  // namespace pbdvr::hmm
