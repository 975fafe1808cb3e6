#include "concord/problems/problem.h"

#include <cmath>
#include <stdexcept>

namespace concord::problems {

Eigen::VectorXd SinusoidSignal::Evaluate(double t, int derivative) const {
  Eigen::VectorXd out(size());
  for (int k = 0; k < size(); ++k) {
    const double w = frequency_rad_s(k);
    // d^d/dt^d sin(w t + φ) = w^d sin(w t + φ + d π/2)
    double v = amplitude(k) * std::pow(w, derivative) * std::sin(w * t + phase_rad(k) + derivative * M_PI / 2.0);
    if (derivative == 0) v += offset(k);
    out(k) = v;
  }
  return out;
}

Eigen::VectorXd JsonToVector(const nlohmann::json& value) {
  if (!value.is_array()) throw std::invalid_argument("JsonToVector: expected an array, got " + value.dump());
  Eigen::VectorXd v(static_cast<Eigen::Index>(value.size()));
  for (size_t i = 0; i < value.size(); ++i) {
    if (!value[i].is_number()) throw std::invalid_argument("JsonToVector: entry is not a number: " + value.dump());
    v(static_cast<Eigen::Index>(i)) = value[i].get<double>();
  }
  return v;
}

Eigen::MatrixXd JsonToMatrix(const nlohmann::json& value) {
  if (!value.is_array()) throw std::invalid_argument("JsonToMatrix: expected an array of rows, got " + value.dump());
  const Eigen::Index rows = static_cast<Eigen::Index>(value.size());
  const Eigen::Index cols = rows > 0 ? static_cast<Eigen::Index>(value[0].size()) : 0;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const nlohmann::json& row = value[static_cast<size_t>(i)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != cols)
      throw std::invalid_argument("JsonToMatrix: ragged or malformed rows: " + value.dump());
    for (Eigen::Index j = 0; j < cols; ++j) m(i, j) = row[static_cast<size_t>(j)].get<double>();
  }
  return m;
}

nlohmann::json VectorToJson(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

nlohmann::json FiniteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json MatrixToJson(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    out.push_back(row);
  }
  return out;
}

SinusoidSignal JsonToSignal(const nlohmann::json& value) {
  SinusoidSignal s;
  if (value.is_array()) {
    s.offset = JsonToVector(value);
  } else {
    s.offset = JsonToVector(value.at("offset"));
  }
  const Eigen::Index n = s.offset.size();
  auto get = [&](const char* key) -> Eigen::VectorXd {
    if (value.is_object() && value.contains(key) && !value[key].is_null()) return JsonToVector(value[key]);
    return Eigen::VectorXd::Zero(n);
  };
  s.amplitude = get("amplitude");
  s.frequency_rad_s = get("frequency_rad_s");
  s.phase_rad = get("phase_rad");
  if (s.amplitude.size() != n || s.frequency_rad_s.size() != n || s.phase_rad.size() != n)
    throw std::invalid_argument("JsonToSignal: offset, amplitude, frequency_rad_s, phase_rad differ in length");
  return s;
}

}  // namespace concord::problems
