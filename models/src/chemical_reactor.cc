#include "concord/models/chemical_reactor.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace concord::models {
namespace {

// The first broken rule, or "".
std::string ParameterProblem(const ChemicalReactorParameters& p) {
  const std::vector<std::pair<const char*, double>> fields = {
      {"theta1", p.theta1}, {"theta2", p.theta2}, {"k1", p.k1}, {"k2", p.k2},         {"R1", p.R1},        {"R2", p.R2},
      {"V1", p.V1},         {"V2", p.V2},         {"F2", p.F2}, {"delta1", p.delta1}, {"delta2", p.delta2}};
  std::ostringstream msg;
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value)) {
      msg << "ChemicalReactorParameters." << name << " = " << value << " is not finite";
      return msg.str();
    }
  }
  for (const auto& [name, value] :
       {std::pair<const char*, double>{"theta1", p.theta1}, {"theta2", p.theta2}, {"V1", p.V1}, {"V2", p.V2}}) {
    if (value <= 0.0) {
      msg << "ChemicalReactorParameters." << name << " = " << value << " must be > 0";
      return msg.str();
    }
  }
  return "";
}

}  // namespace

Status ChemicalReactorParameters::Validate() const {
  return ParameterProblem(*this).empty() ? Status::kSolved : Status::kInvalidInput;
}

LinearDelayModel ChemicalReactorContinuous(const ChemicalReactorParameters& p) {
  const std::string problem = ParameterProblem(p);
  if (!problem.empty()) throw std::invalid_argument(problem);
  LinearDelayModel m;
  // (2.30)
  m.A.resize(2, 2);
  m.A << -1.0 / p.theta1 - p.k1, (1.0 - p.R2) / p.V1,  //
      0.0, -1.0 / p.theta2 - p.k2;
  m.A_d.resize(2, 2);
  m.A_d << 0.0, 0.0,  //
      p.R1 / p.V2, p.R2 / p.V2;
  m.B.resize(2, 1);
  m.B << 0.0, p.F2 / p.V2;
  m.D.resize(2, 1);
  m.D << p.delta1, p.delta2;
  return m;
}

LinearDelayModel DiscretiseFirstOrder(const LinearDelayModel& c, double T) {
  if (!std::isfinite(T) || T <= 0.0) {
    std::ostringstream msg;
    msg << "DiscretiseFirstOrder expects a sampling period T > 0, got " << T;
    throw std::invalid_argument(msg.str());
  }
  c.Check();
  LinearDelayModel d;
  // (2.31): first-order Taylor expansion of e^{AT}, the input and delayed
  // terms held over one period.
  d.A = Eigen::MatrixXd::Identity(c.state_size(), c.state_size()) + T * c.A;
  d.A_d = T * c.A_d;
  d.B = T * c.B;
  d.D = T * c.D;
  return d;
}

LinearDelayModel PrintedReactorModel231() {
  LinearDelayModel m;
  m.A.resize(2, 2);
  m.A << -0.91, 0.65,  //
      0.0, -0.73;
  m.A_d.resize(2, 2);
  m.A_d << 0.0, 0.0,  //
      0.1, 0.06;
  m.B.resize(2, 1);
  m.B << 0.0, 0.12;
  m.D.resize(2, 1);
  m.D << 0.05, 0.09;
  return m;
}

}  // namespace concord::models
