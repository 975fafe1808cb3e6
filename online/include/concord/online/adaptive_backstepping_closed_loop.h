#pragma once
// The continuous-time closed loop of Chapter 3 as a system for the one
// closed-loop integrator (models/closed_loop_integration.h): N agents (3.1),
// each behind a backlash-like hysteresis (3.2) between its held command w_i
// and its actuator output u_i, one AdaptiveBacksteppingController per agent,
// the controllers exchanging their states x_i over a directed graph.
//
// State: [x_i, c_i]_i (plant and controller states, (3.1), (3.6), (3.39)).
// Between events every w_i, hence every u_i, is constant ((3.2) gives
// du_i/dt = 0). The event function is G(t) = max_i f_i(t) with
// f_i = |v_i(t) − w_i| − δ_i|w_i| − μ_i e^{−αt} (3.29) (−∞ inside agent i's
// dwell time); at an event every agent with f_i ≥ 0 updates w_i = v_i(t_k)
// and its actuator jumps by the exact monotone-step closed form (3.3) from
// (w_old, u_old) to w_new (docs/thesis_notes.md, Ch. 3: restarting (3.3)).
// Each Sample() records the traces (BacksteppingAgentTrace).
//
// online::SimulateAdaptiveBacksteppingNetwork (adaptive_backstepping_network.h)
// runs it; the Chapter 3 scenario runs it through the scenario runner.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "concord/models/closed_loop_integration.h"
#include "concord/models/graph.h"
#include "concord/online/adaptive_backstepping_network.h"
#include "concord/online/event_trigger.h"

namespace concord::online {

class AdaptiveBacksteppingClosedLoop final : public models::ClosedLoopSystem {
 public:
  // Throws std::invalid_argument when sizes disagree (graph, plants, x0) or a
  // controller's Setup() fails (its message). `agents` must outlive this.
  AdaptiveBacksteppingClosedLoop(const models::Graph& graph, const std::vector<BacksteppingAgentSetup>& agents);

  int size() const { return size_; }
  int N() const { return N_; }
  // The initial state, after every agent's first transmission at t_0 = 0
  // (w_i = v_i(0)); call once, before integrating.
  Eigen::VectorXd Start();

  void Rhs(double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> dx) override;
  bool HasEvents() const override { return true; }
  double EventFunction(double t, const Eigen::Ref<const Eigen::VectorXd>& x) override;
  long ApplyEvents(double t, Eigen::Ref<Eigen::VectorXd> x) override;
  std::optional<models::RunFailure> Sample(double t, const Eigen::Ref<const Eigen::VectorXd>& x) override;

  // What was recorded at the samples.
  const std::vector<double>& sample_times() const { return t_; }
  const BacksteppingAgentTrace& trace(int i) const { return traces_[i]; }
  const EventTrigger& trigger(int i) const { return triggers_[i]; }
  const std::vector<double>& event_times(int i) const { return event_times_[i]; }
  long controller_failures() const { return failures_; }
  // max_ij |y_i − y_j| for a state x.
  double OutputSpread(const Eigen::Ref<const Eigen::VectorXd>& x) const;

 private:
  AgentInputs Inputs(int i, double t, const double* x);
  Status EvaluateAgent(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> c_dot,
                       AdaptiveBacksteppingEvaluation* ev);
  double CandidateInput(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& x);
  double TriggerValue(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& x);
  void Fire(int i, double t, const Eigen::Ref<const Eigen::VectorXd>& x);

  const std::vector<BacksteppingAgentSetup>& agents_;
  int N_;
  int size_ = 0;
  std::vector<AdaptiveBacksteppingController> controllers_;
  std::vector<std::vector<NeighbourMessage>> messages_;
  std::vector<models::BacklashHysteresis> hysteresis_;
  std::vector<EventTrigger> triggers_;
  std::vector<int> off_x_, off_c_;
  std::vector<double> u_, w_;
  std::vector<Eigen::VectorXd> scratch_;
  std::vector<std::vector<double>> event_times_;
  std::vector<double> t_;
  std::vector<BacksteppingAgentTrace> traces_;
  long failures_ = 0;
};

}  // namespace concord::online
