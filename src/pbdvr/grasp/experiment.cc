#include "pbdvr/grasp/experiment.h"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::grasp {

RecognitionExperimentResult RunRecognitionExperiment(const RecognitionExperimentOptions& options,
                                                     const PostureSet& training,
                                                     const PostureSet& test,
                                                     const std::vector<std::string>& experienced) {
  RecognitionExperimentResult r;
  const HeuristicConfig heuristics = DefaultHeuristics();
  std::map<std::string, GraspModel> models;
  auto model_of = [&](const std::string& user) -> const GraspModel& {
    auto it = models.find(user);
    if (it != models.end()) return it->second;
    GraspTrainOptions o = options.train;
    o.subject = user;
    return models.emplace(user, TrainGraspModel(o, training).model).first->second;
  };
  r.joints = model_of(options.expert_for_inexperienced).joints;
  int exp_correct = 0, nov_correct = 0;
  for (const auto& p : test.postures) {
    const bool is_expert =
        std::find(experienced.begin(), experienced.end(), p.subject) != experienced.end();
    const GraspModel& m = model_of(is_expert ? p.subject : options.expert_for_inexperienced);
    const Classification c = ClassifyPosture(m, p, options.use_heuristics ? &heuristics : nullptr);
    const Prediction pred{p.subject, p.trial, p.label, c.predicted};
    if (is_expert) {
      r.experienced.push_back(pred);
      exp_correct += pred.label == pred.predicted;
    } else {
      r.inexperienced.push_back(pred);
      nov_correct += pred.label == pred.predicted;
    }
  }
  if (r.experienced.empty() || r.inexperienced.empty()) {
    Fail("recognition experiment needs trials of experienced and inexperienced users");
  }
  r.experienced_rate = static_cast<double>(exp_correct) / r.experienced.size();
  r.inexperienced_rate = static_cast<double>(nov_correct) / r.inexperienced.size();
  r.inexperienced_confusion = Confusion(r.inexperienced);
  r.inexperienced_rates = Rates(r.inexperienced_confusion);
  r.summary = fmt::format("experienced {:.1f}% ({} trials), inexperienced {:.1f}% ({} trials), {}",
                          100 * r.experienced_rate, r.experienced.size(),
                          100 * r.inexperienced_rate, r.inexperienced.size(),
                          options.use_heuristics ? "with heuristics" : "without heuristics");
  return r;
}

}  // namespace pbdvr::grasp
