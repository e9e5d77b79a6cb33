// pbdvr hmm train | score | viterbi: hidden Markov models on their own (thesis appendix B),
// reading sequences CSV (seq,o1,o2,...) and the JSON model format of pbdvr/hmm/model_io.h.

#include <cmath>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "cli_options.h"
#include "pbdvr/core/atomic_file.h"
#include "pbdvr/core/csv.h"
#include "pbdvr/core/error.h"
#include "pbdvr/core/progress.h"
#include "pbdvr/hmm/inference.h"
#include "pbdvr/hmm/model_io.h"
#include "pbdvr/hmm/sequences_io.h"
#include "pbdvr/hmm/train.h"

namespace pbdvr::cli {
namespace {

// A model of either kind, as read from a JSON file.
struct AnyModel {
  bool discrete = false;
  hmm::GaussianMixtureHmm gmm;
  hmm::DiscreteHmm disc;
};

AnyModel ReadAnyModel(const std::string& path) {
  const Json json = ReadJsonFile(path);
  AnyModel m;
  m.discrete = hmm::IsDiscreteHmmJson(json);
  if (m.discrete) {
    m.disc = hmm::DiscreteHmmFromJson(json, path);
  } else {
    m.gmm = hmm::GmmHmmFromJson(json, path);
  }
  return m;
}

// A model and the sequences to decode with it (score, viterbi): read, checked against the
// model's observation width and, for a discrete model, turned into symbols.
struct ModelAndSequences {
  AnyModel m;
  hmm::SequenceSet set;
  std::vector<Eigen::MatrixXi> symbols;  // discrete models only
  std::string sequences_path;

  ModelAndSequences(const std::string& model_path, const std::string& path)
      : m(ReadAnyModel(model_path)), set(hmm::ReadSequencesCsv(path)), sequences_path(path) {
    const int want = m.discrete ? m.disc.num_streams() : m.gmm.dim;
    if (set.dim() != want) {
      Fail("{}: {} observation columns, but the model expects {}", path, set.dim(), want);
    }
    if (m.discrete) symbols = hmm::ToSymbols(set, path);
  }
  // f(model, sequence k) with either kind of model; an error names the sequence and its line.
  template <typename F>
  auto Run(size_t k, F f) const {
    try {
      return m.discrete ? f(m.disc, symbols[k]) : f(m.gmm, set.sequences[k]);
    } catch (const Error& e) {
      FailAt(sequences_path, set.first_lines[k], "seq",
             fmt::format("sequence '{}': {}", set.ids[k], e.what()));
    }
  }
};

// log P(O | lambda) as CSV text: "-inf" for an impossible sequence (never printed as a number).
std::string LoglikText(double v) { return std::isfinite(v) ? FormatNumber(v) : "-inf"; }

void AddTrain(CLI::App* group) {
  struct State : StageFlags<hmm::HmmTrainOptions> {
    std::string sequences, output, convergence, emission = "gmm";
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = group->add_subcommand(
      "train", "train an HMM by Baum-Welch on every sequence of a sequences CSV");
  SetExamples(cmd,
              {"pbdvr hmm train --sequences datasets/examples/sequences.csv --states 10 --mixtures "
               "2 -o model.json",
               "pbdvr hmm train --sequences datasets/examples/sequences.csv --states 4 --topology "
               "ergodic --seed 2 --convergence convergence.csv -o ergodic.json"},
              "datasets/examples/sequences.csv: 12 demonstrations of ch4-exp4 as seq,x,y,z "
              "(datasets/README.md).");
  st->Add(st->options, "hmm");
  st->Alias("hmm.states", "states");
  st->Alias("hmm.mixtures", "mixtures");
  st->Alias("hmm.topology", "topology");
  st->Alias("hmm.random_seed", "seed");
  st->Bind(cmd);
  cmd->add_option("--sequences", st->sequences, "sequences CSV: seq,o1,o2,... (one row per step)")
      ->required();
  cmd->add_option("-o,--output", st->output, "model JSON to write")->required();
  cmd->add_option("--emission", st->emission,
                  "gmm: Gaussian mixtures (the interchange format); discrete: one categorical "
                  "per column (observations must be integer symbols >= 0)")
      ->check(CLI::IsMember({"gmm", "discrete"}));
  cmd->add_option("--convergence", st->convergence,
                  "also write iteration,loglik (total log-likelihood per iteration) to this CSV");
  cmd->callback([st] {
    st->Resolve();
    const hmm::SequenceSet set = hmm::ReadSequencesCsv(st->sequences);
    // Checked here too so that the message names the sequence by its label and line.
    for (size_t k = 0; k < set.sequences.size(); ++k) {
      if (set.sequences[k].rows() < st->options.num_states) {
        FailAt(st->sequences, set.first_lines[k], "seq",
               fmt::format("sequence '{}' has {} frames, fewer than the {} states", set.ids[k],
                           set.sequences[k].rows(), st->options.num_states));
      }
    }
    std::string model_text, summary;
    std::vector<double> history;
    try {
      if (st->emission == "discrete") {
        const hmm::DiscreteTrainResult r =
            hmm::TrainDiscreteHmm(st->options, hmm::ToSymbols(set, st->sequences));
        model_text = hmm::DiscreteHmmToJson(r.model).dump(2) + "\n";
        summary = r.summary;
        history = r.loglik_history;
      } else {
        const hmm::GmmTrainResult r = hmm::TrainGmmHmm(st->options, set.sequences);
        model_text = hmm::GmmHmmToJson(r.model).dump(2) + "\n";
        summary = r.summary;
        history = r.loglik_history;
      }
    } catch (const Error& e) {
      Fail("{}: {}", st->sequences, e.what());
    }
    AtomicFile model(st->output);
    model.stream() << model_text;
    std::unique_ptr<AtomicFile> conv;
    if (!st->convergence.empty()) {
      conv = std::make_unique<AtomicFile>(st->convergence);
      CsvWriter csv(conv->stream());
      csv.Row({"iteration", "loglik"});
      for (size_t i = 0; i < history.size(); ++i) {
        csv << i << history[i];
        csv.End();
      }
    }
    model.Commit();
    if (conv) conv->Commit();
    fmt::print("{} -> {}\n", summary, st->output);
  });
}

void AddScore(CLI::App* group) {
  struct State {
    std::string model, sequences, output;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = group->add_subcommand(
      "score", "log P(O | lambda) of every sequence by the forward algorithm");
  SetExamples(cmd, {"pbdvr hmm train --sequences datasets/examples/sequences.csv --states 10 "
                    "--mixtures 2 -o model.json",
                    "pbdvr hmm score --model model.json --sequences "
                    "datasets/examples/sequences.csv -o scores.csv"});
  cmd->add_option("--model", st->model, "model JSON (Gaussian-mixture or discrete)")->required();
  cmd->add_option("--sequences", st->sequences, "sequences CSV: seq,o1,o2,...")->required();
  cmd->add_option("-o,--output", st->output, "scores CSV to write: seq,loglik")->required();
  cmd->callback([st] {
    const ModelAndSequences in(st->model, st->sequences);
    const hmm::SequenceSet& set = in.set;
    AtomicFile out(st->output);
    CsvWriter csv(out.stream());
    csv.Row({"seq", "loglik"});
    double best = -std::numeric_limits<double>::infinity();
    std::string best_id;
    int impossible = 0;
    for (size_t k = 0; k < set.sequences.size(); ++k) {
      const double ll =
          in.Run(k, [](const auto& model, const auto& o) { return hmm::LogLikelihood(model, o); });
      if (!std::isfinite(ll)) ++impossible;
      if (ll > best || best_id.empty()) {
        best = ll;
        best_id = set.ids[k];
      }
      csv.Row({set.ids[k], LoglikText(ll)});
    }
    out.Commit();
    if (impossible)
      Warn(fmt::format("{} sequence(s) have probability 0 under the model (loglik -inf)",
                       impossible));
    fmt::print("scored {} sequences (best '{}', loglik {}) -> {}\n", set.sequences.size(), best_id,
               LoglikText(best), st->output);
  });
}

void AddViterbi(CLI::App* group) {
  struct State {
    std::string model, sequences, output;
  };
  auto st = std::make_shared<State>();
  CLI::App* cmd = group->add_subcommand("viterbi", "most likely state path of every sequence");
  SetExamples(cmd, {"pbdvr hmm train --sequences datasets/examples/sequences.csv --states 10 "
                    "--mixtures 2 -o model.json",
                    "pbdvr hmm viterbi --model model.json --sequences "
                    "datasets/examples/sequences.csv -o paths.csv"});
  cmd->add_option("--model", st->model, "model JSON (Gaussian-mixture or discrete)")->required();
  cmd->add_option("--sequences", st->sequences, "sequences CSV: seq,o1,o2,...")->required();
  cmd->add_option("-o,--output", st->output, "path CSV to write: seq,t,state (t from 0)")
      ->required();
  cmd->callback([st] {
    const ModelAndSequences in(st->model, st->sequences);
    const hmm::SequenceSet& set = in.set;
    AtomicFile out(st->output);
    CsvWriter csv(out.stream());
    csv.Row({"seq", "t", "state"});
    size_t steps = 0;
    for (size_t k = 0; k < set.sequences.size(); ++k) {
      const hmm::ViterbiResult v =
          in.Run(k, [](const auto& model, const auto& o) { return hmm::Viterbi(model, o); });
      if (!std::isfinite(v.log_prob)) {
        FailAt(st->sequences, set.first_lines[k], "seq",
               fmt::format("sequence '{}' has probability 0 under the model: no state path",
                           set.ids[k]));
      }
      for (size_t t = 0; t < v.states.size(); ++t) {
        csv << set.ids[k] << t << v.states[t];
        csv.End();
      }
      steps += v.states.size();
    }
    out.Commit();
    fmt::print("decoded {} sequences ({} steps) -> {}\n", set.sequences.size(), steps, st->output);
  });
}

}  // namespace

void AddCommands_hmm(CLI::App& app, Context& ctx) {
  CLI::App* group = GetOrAddGroup(app, "hmm", "hidden Markov models: train, score, viterbi");
  SetExamples(
      group,
      {"pbdvr hmm train --sequences datasets/examples/sequences.csv --states 5 -o model.json",
       "pbdvr hmm score --model model.json --sequences datasets/examples/sequences.csv -o "
       "scores.csv",
       "pbdvr hmm viterbi --model model.json --sequences datasets/examples/sequences.csv -o "
       "paths.csv"});
  AddTrain(group);
  AddScore(group);
  AddViterbi(group);
}

}  // namespace pbdvr::cli
