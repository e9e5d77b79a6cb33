#include "pbdvr/hmm/model_io.h"

#include <cmath>

#include <fmt/format.h>

#include "pbdvr/core/error.h"

namespace pbdvr::hmm {
namespace {

[[noreturn]] void Bad(const std::string& source, const std::string& key, const std::string& what) {
  Fail("{}: '{}': {}", source, key, what);
}

int PositiveInt(const Json& j, const std::string& key, const std::string& source) {
  const Json& v = JsonRequire(j, key, source);
  if (!v.is_number_integer() &&
      !(v.is_number() && std::floor(v.get<double>()) == v.get<double>())) {
    Bad(source, key, "must be an integer");
  }
  const double d = v.get<double>();
  if (!(d >= 1.0) || d > 1e7) Bad(source, key, "must be a positive integer");
  return static_cast<int>(d);
}

Eigen::RowVectorXd Vector(const Json& v, const std::string& key, int n, const std::string& source) {
  if (!v.is_array()) Bad(source, key, fmt::format("must be an array of {} numbers", n));
  if (static_cast<int>(v.size()) != n) {
    Bad(source, key, fmt::format("has {} entries, expected {}", v.size(), n));
  }
  Eigen::RowVectorXd out(n);
  for (int i = 0; i < n; ++i) {
    const Json& x = v[static_cast<size_t>(i)];
    if (!x.is_number()) Bad(source, fmt::format("{}[{}]", key, i), "must be a number");
    out(i) = x.get<double>();
    if (!std::isfinite(out(i))) Bad(source, fmt::format("{}[{}]", key, i), "is not finite");
  }
  return out;
}

Eigen::MatrixXd Matrix(const Json& v, const std::string& key, int rows, int cols,
                       const std::string& source) {
  if (!v.is_array()) Bad(source, key, fmt::format("must be an array of {} arrays", rows));
  if (static_cast<int>(v.size()) != rows) {
    Bad(source, key, fmt::format("has {} rows, expected {}", v.size(), rows));
  }
  Eigen::MatrixXd out(rows, cols);
  for (int i = 0; i < rows; ++i) {
    out.row(i) = Vector(v[static_cast<size_t>(i)], fmt::format("{}[{}]", key, i), cols, source);
  }
  return out;
}

void Stochastic(const Eigen::Ref<const Eigen::RowVectorXd>& row, const std::string& key,
                const std::string& source) {
  if ((row.array() < 0.0).any()) Bad(source, key, "holds a negative probability");
  const double s = row.sum();
  if (std::abs(s - 1.0) > 1e-6)
    Bad(source, key, fmt::format("sums to {:.9g}, not 1 (within 1e-6)", s));
}

Json RowJson(const Eigen::Ref<const Eigen::RowVectorXd>& row) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < row.size(); ++i) out.push_back(row(i));
  return out;
}

Json MatrixJson(const Eigen::MatrixXd& m) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(RowJson(m.row(i)));
  return out;
}

void ReadTransitions(const Json& json, int q, const std::string& source, Eigen::VectorXd* prior,
                     Eigen::MatrixXd* transmat) {
  *prior = Vector(JsonRequire(json, "prior", source), "prior", q, source).transpose();
  Stochastic(prior->transpose(), "prior", source);
  *transmat = Matrix(JsonRequire(json, "transmat", source), "transmat", q, q, source);
  for (int i = 0; i < q; ++i) Stochastic(transmat->row(i), fmt::format("transmat[{}]", i), source);
}

}  // namespace

Json GmmHmmToJson(const GaussianMixtureHmm& model) {
  if (std::string why = model.Validate(); !why.empty()) Fail("cannot write HMM: {}", why);
  Json means = Json::array(), variances = Json::array();
  for (int j = 0; j < model.num_states; ++j) {
    means.push_back(MatrixJson(model.means[static_cast<size_t>(j)]));
    variances.push_back(MatrixJson(model.variances[static_cast<size_t>(j)]));
  }
  Json out = Json::object();
  out["states"] = model.num_states;
  out["mixtures"] = model.num_mixtures;
  out["dim"] = model.dim;
  out["prior"] = RowJson(model.prior.transpose());
  out["transmat"] = MatrixJson(model.transmat);
  out["weights"] = MatrixJson(model.weights);
  out["means"] = std::move(means);
  out["variances"] = std::move(variances);
  return out;
}

GaussianMixtureHmm GmmHmmFromJson(const Json& json, const std::string& source) {
  if (!json.is_object()) Fail("{}: an HMM model must be a JSON object", source);
  GaussianMixtureHmm model;
  model.num_states = PositiveInt(json, "states", source);
  model.num_mixtures = PositiveInt(json, "mixtures", source);
  model.dim = PositiveInt(json, "dim", source);
  const int q = model.num_states, m = model.num_mixtures, d = model.dim;
  ReadTransitions(json, q, source, &model.prior, &model.transmat);
  model.weights = Matrix(JsonRequire(json, "weights", source), "weights", q, m, source);
  for (int j = 0; j < q; ++j)
    Stochastic(model.weights.row(j), fmt::format("weights[{}]", j), source);
  const Json& means = JsonRequire(json, "means", source);
  const Json& variances = JsonRequire(json, "variances", source);
  for (const auto& [v, key] : {std::pair{&means, "means"}, std::pair{&variances, "variances"}}) {
    if (!v->is_array() || static_cast<int>(v->size()) != q) {
      Bad(source, key, fmt::format("must hold {} states (an array [{}][{}][{}])", q, q, m, d));
    }
  }
  for (int j = 0; j < q; ++j) {
    model.means.push_back(
        Matrix(means[static_cast<size_t>(j)], fmt::format("means[{}]", j), m, d, source));
    Eigen::MatrixXd var =
        Matrix(variances[static_cast<size_t>(j)], fmt::format("variances[{}]", j), m, d, source);
    for (int c = 0; c < m; ++c) {
      for (int k = 0; k < d; ++k) {
        if (!(var(c, k) > 0.0)) {
          Bad(source, fmt::format("variances[{}][{}][{}]", j, c, k), "must be > 0");
        }
      }
    }
    model.variances.push_back(std::move(var));
  }
  if (std::string why = model.Validate(); !why.empty()) Fail("{}: {}", source, why);
  return model;
}

bool IsDiscreteHmmJson(const Json& json) {
  if (!json.is_object()) return false;
  if (json.contains("type") && json["type"].is_string()) return json["type"] == "discrete";
  return json.contains("emissions");
}

Json DiscreteHmmToJson(const DiscreteHmm& model) {
  if (std::string why = model.Validate(); !why.empty()) Fail("cannot write HMM: {}", why);
  Json out = Json::object();
  out["type"] = "discrete";
  out["states"] = model.num_states;
  out["streams"] = model.num_streams();
  out["symbols"] = model.num_symbols;
  out["prior"] = RowJson(model.prior.transpose());
  out["transmat"] = MatrixJson(model.transmat);
  Json e = Json::array();
  for (const auto& m : model.emissions) e.push_back(MatrixJson(m));
  out["emissions"] = std::move(e);
  return out;
}

DiscreteHmm DiscreteHmmFromJson(const Json& json, const std::string& source) {
  if (!json.is_object()) Fail("{}: an HMM model must be a JSON object", source);
  DiscreteHmm model;
  model.num_states = PositiveInt(json, "states", source);
  const int streams = PositiveInt(json, "streams", source);
  const int q = model.num_states;
  const Eigen::RowVectorXd symbols =
      Vector(JsonRequire(json, "symbols", source), "symbols", streams, source);
  for (int s = 0; s < streams; ++s) {
    if (symbols(s) < 1 || std::floor(symbols(s)) != symbols(s) || symbols(s) > 1e7) {
      Bad(source, fmt::format("symbols[{}]", s), "must be a positive integer");
    }
    model.num_symbols.push_back(static_cast<int>(symbols(s)));
  }
  ReadTransitions(json, q, source, &model.prior, &model.transmat);
  const Json& e = JsonRequire(json, "emissions", source);
  if (!e.is_array() || static_cast<int>(e.size()) != streams) {
    Bad(source, "emissions",
        fmt::format("must hold {} streams ([streams][states][symbols])", streams));
  }
  for (int s = 0; s < streams; ++s) {
    Eigen::MatrixXd m = Matrix(e[static_cast<size_t>(s)], fmt::format("emissions[{}]", s), q,
                               model.num_symbols[static_cast<size_t>(s)], source);
    for (int j = 0; j < q; ++j)
      Stochastic(m.row(j), fmt::format("emissions[{}][{}]", s, j), source);
    model.emissions.push_back(std::move(m));
  }
  if (std::string why = model.Validate(); !why.empty()) Fail("{}: {}", source, why);
  return model;
}

void WriteGmmHmm(const std::string& path, const GaussianMixtureHmm& model) {
  WriteJsonFile(path, GmmHmmToJson(model));
}

GaussianMixtureHmm ReadGmmHmm(const std::string& path) {
  const Json json = ReadJsonFile(path);
  if (IsDiscreteHmmJson(json)) Fail("{}: a discrete HMM, expected a Gaussian-mixture one", path);
  return GmmHmmFromJson(json, path);
}

void WriteDiscreteHmm(const std::string& path, const DiscreteHmm& model) {
  WriteJsonFile(path, DiscreteHmmToJson(model));
}

DiscreteHmm ReadDiscreteHmm(const std::string& path) {
  return DiscreteHmmFromJson(ReadJsonFile(path), path);
}

}  // namespace pbdvr::hmm
