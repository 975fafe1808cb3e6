#pragma once
// Actuator faults, thesis (4.3) (Li and Wang 2020):
//
//   u^F_i = ρ_i(t) ω_i + h_i(t),
//
// ω_i the designed control input, u^F_i what the faulty actuator delivers,
// ρ_i the remaining effectiveness and h_i a bias. Faults are scheduled in
// time: before its onset a fault is inactive (u^F = ω). Table 4.1 names
// three kinds:
//
//   | kind                          | ρ_i(t)          | h_i(t)        |
//   | loss of effectiveness         | 0 < ρ_i(t) < 1  | 0             |
//   | actuator bias fault           | 1               | h_i(t) ≠ 0    |
//   | loss of effectiveness w/ bias | 0 < ρ_i(t) < 1  | h_i(t) ≠ 0    |
//
// Section 4.4 uses, after 5 s: reactor 1, ρ₁ = 0.4 sin t + 0.3 with
// h₁ = 0.5 t; reactor 3, ρ₃ = 0.3 sin t + 0.3. ρ₁ becomes negative and h₁ is
// unbounded, against the table (docs/thesis_notes.md): CheckTable41() reports it;
// simulate as given.

#include <string>
#include <string_view>
#include <vector>

#include "concord/models/status.h"
#include "concord/models/time_function.h"

namespace concord::models {

enum class ActuatorFaultKind {
  kHealthy,                      // ρ ≡ 1, h ≡ 0
  kLossOfEffectiveness,          // ρ ≢ 1, h ≡ 0
  kBias,                         // ρ ≡ 1, h ≢ 0
  kLossOfEffectivenessWithBias,  // ρ ≢ 1, h ≢ 0
};

std::string_view ActuatorFaultKindName(ActuatorFaultKind kind);

// Whether a fault keeps to the ranges of Table 4.1 over a time window.
struct Table41Check {
  bool satisfied = false;
  double rho_min = 0.0, rho_max = 0.0;    // range of ρ over the active part of the window
  double bias_min = 0.0, bias_max = 0.0;  // range of h
  std::string message;                    // what is broken, or empty
};

struct ActuatorFault {
  // The fault is active for t ≥ onset_s (s, finite).
  double onset_s = 0.0;
  TimeFunction rho = TimeFunction::Constant(1.0);   // ρ(t), effectiveness
  TimeFunction bias = TimeFunction::Constant(0.0);  // h(t), bias
  // false: ρ and h are functions of the absolute time t (the reading of
  // Section 4.4, where ρ₁ = 0.4 sin t + 0.3 "occurs after 5 seconds");
  // true: of the time since onset, t − onset_s.
  bool relative_to_onset = false;

  // (4.3) at time t for the designed input ω; ω itself before the onset.
  // Allocation-free.
  double Apply(double t, double omega) const;
  bool active(double t) const { return t >= onset_s; }

  // The Table 4.1 kind from the form of ρ and h (identically 1 / 0 or not).
  ActuatorFaultKind Kind() const;
  // Checks the ranges of Table 4.1 for Kind() over [t0, t1] ∩ [onset, ∞):
  // 0 < ρ < 1 strictly when ρ ≢ 1. (h ≠ 0 holds by the kind; an unbounded
  // h cannot be seen on a finite window and is not flagged.)
  Table41Check CheckTable41(double t0, double t1) const;

  // kInvalidInput when onset_s is not finite or ρ, h fail Validate().
  [[nodiscard]] Status Validate() const;
};

// The faults of a network of agents, at most a few per agent. When several
// faults of one agent are active the one with the latest onset applies.
class ActuatorFaultSchedule {
 public:
  explicit ActuatorFaultSchedule(int num_agents = 0);

  // Throws std::invalid_argument for an agent outside [0, N) or a fault that
  // fails Validate().
  void Add(int agent, const ActuatorFault& fault);

  int num_agents() const { return static_cast<int>(faults_.size()); }
  const std::vector<ActuatorFault>& faults(int agent) const;
  // The fault in force for `agent` at t, or nullptr.
  const ActuatorFault* Active(int agent, double t) const;
  // u^F of `agent` at t for input ω (ω when no fault is active). No allocation;
  // an agent index outside [0, N) gets ω unchanged.
  double Apply(int agent, double t, double omega) const;

  // Section 4.4: four reactors; from t = 5 s reactor 0 (the thesis' 1st) has
  // ρ = 0.4 sin t + 0.3, h = 0.5 t and reactor 2 (the 3rd) ρ = 0.3 sin t + 0.3.
  static ActuatorFaultSchedule ThesisSection44();

 private:
  std::vector<std::vector<ActuatorFault>> faults_;
};

}  // namespace concord::models
