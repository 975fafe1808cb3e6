#pragma once
// A validated problem file (docs/problem_format.md): the typed common parts
// every chapter shares, plus the raw validated tree (nlohmann::json, with
// the documented defaults filled in) for the controller- and design-specific
// sections that chapter code reads.

#include <Eigen/Core>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "concord/models/graph.h"

namespace concord::problems {

// Time grid. `step_s` is the sample period of a discrete-time model and the
// control / output period of a continuous-time one; `steps` = number of
// steps, `horizon_s` = steps · step_s.
struct TimeSpec {
  double step_s = 0.0;
  int steps = 0;
  double horizon_s = 0.0;
};

// One agent: its initial state and its model parameters (the `model`
// section's shared values overlaid with this agent's own entries).
struct AgentSpec {
  Eigen::VectorXd x0;
  nlohmann::json parameters;  // validated, keys = model parameter names
};

// A vector signal s_k(t) = offset_k + amplitude_k · sin(frequency_k · t + phase_k)
// (a constant when every amplitude is 0). Used for leader trajectories and
// time-varying constraint bounds.
struct SinusoidSignal {
  Eigen::VectorXd offset, amplitude, frequency_rad_s, phase_rad;
  int size() const { return static_cast<int>(offset.size()); }
  // d-th time derivative at t (d = 0 is the value).
  Eigen::VectorXd Evaluate(double t, int derivative = 0) const;
};

// Leader: `setpoint` (constant value) or `sinusoid`.
struct LeaderSpec {
  std::string kind;
  SinusoidSignal signal;  // a setpoint has amplitude 0
  Eigen::VectorXd Evaluate(double t, int derivative = 0) const { return signal.Evaluate(t, derivative); }
};

struct Problem {
  std::string source;  // file path, or "<string>"
  std::string name;
  std::string description;
  int chapter = 0;
  TimeSpec time;

  std::string model_kind;
  int state_dim = 0;  // n: size of each agent's state
  int input_dim = 0;  // size of each agent's input
  std::vector<AgentSpec> agents;

  models::Graph graph;
  std::string graph_kind;  // "edges" or the generator name
  std::optional<LeaderSpec> leader;

  std::string controller_kind;
  nlohmann::json model;             // validated `model` section (shared parameters)
  nlohmann::json controller;        // validated `controller` section (per-kind schema)
  nlohmann::json design;            // validated `design` section (per-kind schema; {} when absent)
  nlohmann::json output;            // validated `output` section
  nlohmann::json tree;              // the whole validated tree
  std::map<std::string, int> dims;  // size symbols bound while validating (n, m, N, …)

  int num_agents() const { return static_cast<int>(agents.size()); }
};

// Conversions from validated tree values. They throw std::invalid_argument
// when the value has the wrong shape (never for a validated field).
Eigen::VectorXd JsonToVector(const nlohmann::json& value);
Eigen::MatrixXd JsonToMatrix(const nlohmann::json& value);
nlohmann::json VectorToJson(const Eigen::Ref<const Eigen::VectorXd>& v);
nlohmann::json MatrixToJson(const Eigen::Ref<const Eigen::MatrixXd>& m);
// A number for JSON output: the value when finite, null otherwise (JSON has
// no NaN or infinity).
nlohmann::json FiniteOrNull(double v);
// A SinusoidSignal from a validated map with `offset` and optional
// `amplitude`, `frequency_rad_s`, `phase_rad` (see problem_format.md), or
// from a plain vector (a constant).
SinusoidSignal JsonToSignal(const nlohmann::json& value);

}  // namespace concord::problems
