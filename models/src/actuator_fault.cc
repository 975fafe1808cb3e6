#include "concord/models/actuator_fault.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

namespace concord::models {
namespace {

bool IsIdentically(const TimeFunction& f, double value) {
  double v = 0.0;
  return f.IsConstant(&v) && v == value;
}

}  // namespace

std::string_view ActuatorFaultKindName(ActuatorFaultKind kind) {
  switch (kind) {
    case ActuatorFaultKind::kHealthy:
      return "healthy";
    case ActuatorFaultKind::kLossOfEffectiveness:
      return "loss_of_effectiveness";
    case ActuatorFaultKind::kBias:
      return "bias";
    case ActuatorFaultKind::kLossOfEffectivenessWithBias:
      return "loss_of_effectiveness_with_bias";
  }
  return "unknown";
}

double ActuatorFault::Apply(double t, double omega) const {
  if (t < onset_s) return omega;
  const double tau = relative_to_onset ? t - onset_s : t;
  return rho(tau) * omega + bias(tau);  // (4.3)
}

ActuatorFaultKind ActuatorFault::Kind() const {
  const bool loss = !IsIdentically(rho, 1.0);
  const bool biased = !IsIdentically(bias, 0.0);
  if (loss && biased) return ActuatorFaultKind::kLossOfEffectivenessWithBias;
  if (loss) return ActuatorFaultKind::kLossOfEffectiveness;
  if (biased) return ActuatorFaultKind::kBias;
  return ActuatorFaultKind::kHealthy;
}

Table41Check ActuatorFault::CheckTable41(double t0, double t1) const {
  if (!std::isfinite(t0) || !std::isfinite(t1) || t0 > t1) {
    std::ostringstream msg;
    msg << "ActuatorFault::CheckTable41 expects finite t0 ≤ t1, got [" << t0 << ", " << t1 << "]";
    throw std::invalid_argument(msg.str());
  }
  Table41Check out;
  const double start = std::max(t0, onset_s);
  if (start > t1) {  // not active in the window
    out.satisfied = true;
    out.rho_min = out.rho_max = 1.0;
    return out;
  }
  const double shift = relative_to_onset ? onset_s : 0.0;
  std::tie(out.rho_min, out.rho_max) = rho.Range(start - shift, t1 - shift);
  std::tie(out.bias_min, out.bias_max) = bias.Range(start - shift, t1 - shift);
  out.satisfied = true;
  const ActuatorFaultKind kind = Kind();
  if ((kind == ActuatorFaultKind::kLossOfEffectiveness || kind == ActuatorFaultKind::kLossOfEffectivenessWithBias) &&
      !(out.rho_min > 0.0 && out.rho_max < 1.0)) {
    std::ostringstream msg;
    msg << "Table 4.1 needs 0 < ρ(t) < 1; ρ = " << rho.ToString() << " ranges over [" << out.rho_min << ", "
        << out.rho_max << "] on [" << start << ", " << t1 << "] s";
    out.satisfied = false;
    out.message = msg.str();
  }
  return out;
}

Status ActuatorFault::Validate() const {
  if (!std::isfinite(onset_s)) return Status::kInvalidInput;
  if (rho.Validate() != Status::kSolved || bias.Validate() != Status::kSolved) return Status::kInvalidInput;
  return Status::kSolved;
}

ActuatorFaultSchedule::ActuatorFaultSchedule(int num_agents) {
  if (num_agents < 0) {
    throw std::invalid_argument("ActuatorFaultSchedule expects num_agents ≥ 0, got " + std::to_string(num_agents));
  }
  faults_.resize(static_cast<std::size_t>(num_agents));
}

void ActuatorFaultSchedule::Add(int agent, const ActuatorFault& fault) {
  if (agent < 0 || agent >= num_agents()) {
    throw std::invalid_argument("ActuatorFaultSchedule::Add expects agent in [0, " + std::to_string(num_agents()) +
                                "), got " + std::to_string(agent));
  }
  if (fault.Validate() != Status::kSolved) {
    throw std::invalid_argument("ActuatorFaultSchedule::Add: fault of agent " + std::to_string(agent) +
                                " has a non-finite onset or coefficient");
  }
  faults_[static_cast<std::size_t>(agent)].push_back(fault);
}

const std::vector<ActuatorFault>& ActuatorFaultSchedule::faults(int agent) const {
  return faults_.at(static_cast<std::size_t>(agent));
}

const ActuatorFault* ActuatorFaultSchedule::Active(int agent, double t) const {
  if (agent < 0 || agent >= num_agents()) return nullptr;
  const ActuatorFault* best = nullptr;
  for (const ActuatorFault& f : faults_[static_cast<std::size_t>(agent)]) {
    if (f.active(t) && (best == nullptr || f.onset_s >= best->onset_s)) best = &f;
  }
  return best;
}

double ActuatorFaultSchedule::Apply(int agent, double t, double omega) const {
  const ActuatorFault* f = Active(agent, t);
  return f == nullptr ? omega : f->Apply(t, omega);
}

ActuatorFaultSchedule ActuatorFaultSchedule::ThesisSection44() {
  ActuatorFaultSchedule schedule(4);
  ActuatorFault first;
  first.onset_s = 5.0;
  first.rho = TimeFunction::Sine(0.4, 1.0, 0.3);
  first.bias = TimeFunction::Linear(0.5, 0.0);
  schedule.Add(0, first);
  ActuatorFault third;
  third.onset_s = 5.0;
  third.rho = TimeFunction::Sine(0.3, 1.0, 0.3);
  schedule.Add(2, third);
  return schedule;
}

}  // namespace concord::models
