#include "src/mpc/mpc_config.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "src/yaml/yaml_reader.h"

namespace tacsim::mpc {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Checks size (empty allowed when `optional`) and the range of every entry.
void CheckVector(const Eigen::VectorXd& v, int size, const std::string& name, double lo,
                 bool allow_inf) {
  if (v.size() == 0) return;
  if (v.size() != size) {
    throw InputError("mpc " + name + " must have " + std::to_string(size) + " entries, got " +
                     std::to_string(v.size()));
  }
  for (int i = 0; i < size; ++i) {
    const double x = v(i);
    if (std::isnan(x) || (!allow_inf && !std::isfinite(x)) || x < lo) {
      throw InputError("mpc " + name + "[" + std::to_string(i) + "] = " + Str(x) +
                       " is invalid (must be " + (allow_inf ? "a number" : "finite") +
                       (lo > -kInf ? " >= " + Str(lo) : std::string()) + ")");
    }
  }
}

void CheckOrdered(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const std::string& lo_name,
                  const std::string& hi_name) {
  if (lo.size() == 0 || hi.size() == 0) return;
  for (int i = 0; i < lo.size(); ++i) {
    if (!(lo(i) <= hi(i))) {
      throw InputError("mpc " + lo_name + "[" + std::to_string(i) + "] = " + Str(lo(i)) +
                       " exceeds " + hi_name + "[" + std::to_string(i) + "] = " + Str(hi(i)));
    }
  }
}

// Reads a list of `size` numbers or one number (broadcast). With `null_value` finite == false,
// null entries mean +-infinity (`null_value`), and .inf is accepted.
bool ReadVector(YamlMap& map, const std::string& key, int size, bool bound, double null_value,
                Eigen::VectorXd* out) {
  if (!map.Has(key)) return false;
  const YAML::Node node = map.node()[key];
  map.Skip(key);
  auto entry = [&](const YAML::Node& n) -> double {
    if (bound && (!n.IsDefined() || n.IsNull())) return null_value;
    if (!n.IsScalar()) map.Fail(key, "expected a number or a list of numbers");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      map.Fail(key, "expected a number, got '" + n.Scalar() + "'");
    }
    if (std::isnan(v) || (!bound && !std::isfinite(v))) {
      map.Fail(key, "must be " + std::string(bound ? "a number or +-.inf" : "finite") +
                        ", got '" + n.Scalar() + "'");
    }
    return v;
  };
  if (node.IsSequence()) {
    if (static_cast<int>(node.size()) != size) {
      map.Fail(key, "expected " + std::to_string(size) + " entries (or one number), got " +
                        std::to_string(node.size()));
    }
    out->resize(size);
    for (int i = 0; i < size; ++i) (*out)(i) = entry(node[i]);
  } else {
    *out = Eigen::VectorXd::Constant(size, entry(node));
  }
  return true;
}

}  // namespace

std::string ToString(DisturbanceModel model) {
  switch (model) {
    case DisturbanceModel::kNone:
      return "none";
    case DisturbanceModel::kOutput:
      return "output";
    case DisturbanceModel::kInput:
      return "input";
  }
  return "unknown";
}

void ValidateMpcConfig(MpcConfig& c, int nu, int ny) {
  if (nu < 1 || ny < 1) {
    throw InputError("mpc model needs nu >= 1 and ny >= 1, got nu = " + std::to_string(nu) +
                     ", ny = " + std::to_string(ny));
  }
  const int p = c.prediction_horizon;
  if (p < 1 || p > 1000) {
    throw InputError("mpc prediction_horizon must be in [1, 1000], got " + std::to_string(p));
  }
  if (c.blocking.empty()) {
    if (c.control_horizon < 1 || c.control_horizon > p) {
      throw InputError("mpc control_horizon must be in [1, prediction_horizon = " +
                       std::to_string(p) + "], got " + std::to_string(c.control_horizon));
    }
  } else {
    int sum = 0;
    for (size_t j = 0; j < c.blocking.size(); ++j) {
      if (c.blocking[j] < 1) {
        throw InputError("mpc blocking[" + std::to_string(j) + "] must be >= 1, got " +
                         std::to_string(c.blocking[j]));
      }
      sum += c.blocking[j];
    }
    if (sum > p) {
      throw InputError("mpc blocking sums to " + std::to_string(sum) +
                       " > prediction_horizon = " + std::to_string(p));
    }
  }
  // MATLAB MPC Toolbox defaults (Weights.OutputVariables 1, ManipulatedVariablesRate 0.1,
  // ManipulatedVariables 0; MATLAB squares them in its cost, "Optimization Problem" page).
  if (c.output_weights.size() == 0) c.output_weights = Eigen::VectorXd::Ones(ny);
  if (c.input_rate_weights.size() == 0) c.input_rate_weights = Eigen::VectorXd::Constant(nu, 0.01);
  if (c.input_weights.size() == 0) c.input_weights = Eigen::VectorXd::Zero(nu);
  if (c.u_initial.size() == 0) c.u_initial = Eigen::VectorXd::Zero(nu);
  CheckVector(c.output_weights, ny, "output_weights", 0.0, false);
  CheckVector(c.input_rate_weights, nu, "input_rate_weights", 0.0, false);
  CheckVector(c.input_weights, nu, "input_weights", 0.0, false);
  CheckVector(c.u_initial, nu, "u_initial", -kInf, false);
  CheckVector(c.u_min, nu, "u_min", -kInf, true);
  CheckVector(c.u_max, nu, "u_max", -kInf, true);
  CheckVector(c.du_min, nu, "du_min", -kInf, true);
  CheckVector(c.du_max, nu, "du_max", -kInf, true);
  CheckVector(c.y_min, ny, "y_min", -kInf, true);
  CheckVector(c.y_max, ny, "y_max", -kInf, true);
  CheckOrdered(c.u_min, c.u_max, "u_min", "u_max");
  CheckOrdered(c.y_min, c.y_max, "y_min", "y_max");
  for (int i = 0; i < c.du_min.size(); ++i) {
    if (c.du_min(i) > 0.0) {
      throw InputError("mpc du_min[" + std::to_string(i) + "] = " + Str(c.du_min(i)) +
                       " must be <= 0 (holding the input must stay feasible)");
    }
  }
  for (int i = 0; i < c.du_max.size(); ++i) {
    if (c.du_max(i) < 0.0) {
      throw InputError("mpc du_max[" + std::to_string(i) + "] = " + Str(c.du_max(i)) +
                       " must be >= 0 (holding the input must stay feasible)");
    }
  }
  for (int i = 0; i < nu; ++i) {
    const double lo = c.u_min.size() ? c.u_min(i) : -kInf;
    const double hi = c.u_max.size() ? c.u_max(i) : kInf;
    if (c.u_initial(i) < lo || c.u_initial(i) > hi) {
      throw InputError("mpc u_initial[" + std::to_string(i) + "] = " + Str(c.u_initial(i)) +
                       " is outside [u_min, u_max]");
    }
  }
  if (!(c.ecr_weight > 0.0) || !std::isfinite(c.ecr_weight)) {
    throw InputError("mpc ecr_weight must be > 0 and finite, got " + Str(c.ecr_weight));
  }
  if (!(c.disturbance_gain > 0.0 && c.disturbance_gain <= 1.0)) {
    throw InputError("mpc disturbance_gain must be in (0, 1], got " + Str(c.disturbance_gain));
  }
  if (c.max_qp_iterations < 0) {
    throw InputError("mpc max_qp_iterations must be >= 0 (0 = automatic), got " +
                     std::to_string(c.max_qp_iterations));
  }
}

MpcConfig ReadMpcConfig(YamlMap& map, int nu, int ny, const MpcConfig& defaults) {
  MpcConfig c = defaults;
  c.prediction_horizon =
      map.Integer("prediction_horizon", defaults.prediction_horizon, Range::Closed(1, 1000));
  c.control_horizon = map.Integer("control_horizon", defaults.control_horizon, Range::Closed(1, 1000));
  if (map.Has("blocking")) {
    c.blocking.clear();
    for (double v : map.Numbers("blocking", std::nullopt, Range::Closed(1, 1000), 1)) {
      if (v != std::floor(v)) map.Fail("blocking", "entries must be integers, got " + Str(v));
      c.blocking.push_back(static_cast<int>(v));
    }
  }
  ReadVector(map, "output_weights", ny, false, 0.0, &c.output_weights);
  ReadVector(map, "input_rate_weights", nu, false, 0.0, &c.input_rate_weights);
  ReadVector(map, "input_weights", nu, false, 0.0, &c.input_weights);
  ReadVector(map, "u_min", nu, true, -kInf, &c.u_min);
  ReadVector(map, "u_max", nu, true, kInf, &c.u_max);
  ReadVector(map, "du_min", nu, true, -kInf, &c.du_min);
  ReadVector(map, "du_max", nu, true, kInf, &c.du_max);
  ReadVector(map, "y_min", ny, true, -kInf, &c.y_min);
  ReadVector(map, "y_max", ny, true, kInf, &c.y_max);
  c.ecr_weight = map.Number("ecr_weight", defaults.ecr_weight, Range::Positive());
  const std::string est = map.String("disturbance_estimator", ToString(defaults.disturbance_model),
                                     {"true", "false", "none", "output", "input"});
  if (est == "none" || est == "false") {
    c.disturbance_model = DisturbanceModel::kNone;
  } else if (est == "input") {
    c.disturbance_model = DisturbanceModel::kInput;
  } else {
    c.disturbance_model = DisturbanceModel::kOutput;
  }
  c.disturbance_gain = map.Number("disturbance_gain", defaults.disturbance_gain,
                                  Range{0.0, 1.0, true, false});
  try {
    ValidateMpcConfig(c, nu, ny);
  } catch (const InputError& e) {
    throw InputError({map.file()}, (map.path().empty() ? "" : "'" + map.path() + "': ") + e.what());
  }
  return c;
}

}  // namespace tacsim::mpc
