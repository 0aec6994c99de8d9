#include "stap_nn/dynamics_model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "stap_core/errors.hpp"
#include "stap_nn/random.hpp"
#include "stap_nn/skill_model.hpp"

namespace stap::nn {

using Eigen::Index;

DynamicsDataset successful_transitions(const ReplayBuffer& buffer) {
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < buffer.size(); ++i) {
    if (buffer.at(i).reward > 0.5f) keep.push_back(i);
  }
  DynamicsDataset d;
  d.inputs.resize(static_cast<Index>(keep.size()), kStateDimension + kActionDimension);
  d.targets.resize(static_cast<Index>(keep.size()), kStateDimension);
  d.num_object_rows.resize(keep.size());
  for (std::size_t k = 0; k < keep.size(); ++k) {
    const Transition t = buffer.at(keep[k]);
    const Index r = static_cast<Index>(k);
    d.inputs.row(r).head(kStateDimension) = t.state;
    d.inputs.row(r).tail(kActionDimension) = t.action;
    d.targets.row(r) = t.next_state;
    d.num_object_rows[k] = static_cast<std::uint8_t>(t.num_object_rows);
  }
  return d;
}

namespace {

void take_rows(const DynamicsDataset& all, const std::vector<Index>& rows, DynamicsDataset& out) {
  out.inputs.resize(static_cast<Index>(rows.size()), all.inputs.cols());
  out.targets.resize(static_cast<Index>(rows.size()), all.targets.cols());
  out.num_object_rows.resize(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    out.inputs.row(static_cast<Index>(k)) = all.inputs.row(rows[k]);
    out.targets.row(static_cast<Index>(k)) = all.targets.row(rows[k]);
    out.num_object_rows[k] = all.num_object_rows[static_cast<std::size_t>(rows[k])];
  }
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

void split_dataset(const DynamicsDataset& all, double holdout_fraction, std::uint64_t seed, DynamicsDataset& train,
                   DynamicsDataset& holdout) {
  if (!(holdout_fraction >= 0 && holdout_fraction < 1)) {
    throw InvalidArgumentError("holdout fraction must be in [0, 1), got " + std::to_string(holdout_fraction));
  }
  std::vector<Index> order(static_cast<std::size_t>(all.size()));
  std::iota(order.begin(), order.end(), Index(0));
  Rng rng(seed);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[uniform_index(rng, i)]);
  const auto held = static_cast<std::size_t>(std::ceil(holdout_fraction * double(order.size())));
  take_rows(all, {order.begin(), order.begin() + static_cast<std::ptrdiff_t>(held)}, holdout);
  take_rows(all, {order.begin() + static_cast<std::ptrdiff_t>(held), order.end()}, train);
}

MatrixF predict_next_states(const MlpF& model, const DynamicsDataset& data, ThreadPool* pool) {
  MlpWorkspaceF ws;
  model.forward(data.inputs, ws, pool);
  MatrixF next = data.inputs.leftCols(kStateDimension);
  for (Index i = 0; i < data.size(); ++i) {
    const int rows = data.num_object_rows[static_cast<std::size_t>(i)] + 1;
    for (int r = 0; r < rows; ++r) {
      for (int f = 0; f < feature::kFirstStatic; ++f) {
        const Index j = r * kObjectFeatures + f;
        next(i, j) = std::clamp(next(i, j) + ws.output()(i, j), -0.5f, 0.5f);
      }
    }
  }
  return next;
}

DynamicsMetrics evaluate_dynamics(const MlpF& model, const DynamicsDataset& data, const NormalizationTable& table,
                                  ThreadPool* pool) {
  if (data.size() == 0) throw InvalidArgumentError("evaluate_dynamics: empty dataset");
  const MatrixF predicted = predict_next_states(model, data, pool);
  DynamicsMetrics m;
  m.transitions = data.size();
  m.feature_mae.assign(kObjectFeatures, 0.0);
  std::vector<double> position_errors, moved_errors;
  double squared = 0;
  Index real_rows = 0;
  for (Index i = 0; i < data.size(); ++i) {
    const int rows = data.num_object_rows[static_cast<std::size_t>(i)] + 1;
    real_rows += rows;
    for (int r = 0; r < rows; ++r) {
      double position = 0, moved = 0;
      for (int f = 0; f < kObjectFeatures; ++f) {
        const Index j = r * kObjectFeatures + f;
        const double e = double(predicted(i, j)) - data.targets(i, j);
        squared += e * e;
        m.feature_mae[static_cast<std::size_t>(f)] += std::abs(e) * table.range(f);
        if (f < 3) {
          position += std::pow(e * table.range(f), 2);
          moved += std::pow((double(data.targets(i, j)) - data.inputs(i, j)) * table.range(f), 2);
        }
      }
      position_errors.push_back(std::sqrt(position));
      if (std::sqrt(moved) > 0.01) moved_errors.push_back(std::sqrt(position));
    }
  }
  for (double& e : m.feature_mae) e /= double(real_rows);
  m.mse = squared / double(real_rows * kObjectFeatures);
  m.position_error_median_m = quantile(position_errors, 0.5);
  m.position_error_p90_m = quantile(position_errors, 0.9);
  m.moved_position_error_median_m = quantile(moved_errors, 0.5);
  return m;
}

Json DynamicsMetrics::to_json() const {
  Json j = Json::object();
  j["transitions"] = static_cast<std::int64_t>(transitions);
  j["mse_normalized"] = mse;
  j["feature_mae_physical"] = feature_mae;
  j["feature_names"] = std::vector<std::string>{"x",     "y",     "z",     "wx",          "wy",            "wz",
                                                "box_x", "box_y", "box_z", "head_length", "handle_length", "handle_y"};
  j["position_error_median_m"] = position_error_median_m;
  j["position_error_p90_m"] = position_error_p90_m;
  j["moved_position_error_median_m"] = moved_position_error_median_m;
  return j;
}

MlpArchitecture dynamics_architecture(const std::vector<int>& hidden_sizes) {
  MlpArchitecture a;
  a.input_size = kStateDimension + kActionDimension;
  a.hidden_sizes = hidden_sizes;
  a.output_size = kStateDimension;
  return a;
}

ModelExpectations dynamics_model_expectations(const SkillEnvironmentInfo& environment,
                                              const std::vector<int>& hidden_sizes) {
  ModelExpectations e = skill_expectations(kDynamicsKind, environment);
  e.networks.push_back({kDynamicsNetwork, dynamics_architecture(hidden_sizes)});
  return e;
}

}  // namespace stap::nn
