#pragma once
// The per-agent interface every online controller implements (docs/style.md
// items 9–10): Setup() checks and allocates once; Step() is non-virtual,
// checks sizes and finiteness, never throws, never allocates, and returns a
// [[nodiscard]] status with a safe input when something is wrong.
//
// Neighbour information reaches agent i only through `AgentInputs`: the
// latest message each in-neighbour j transmitted (with its weight a_ij), and
// the leader's signal when agent i is pinned (b_i > 0). What a message holds
// is the controller's choice (`message_size()`, `WriteMessage()`): a state,
// an output, parameter estimates — whatever the method exchanges.

#include <Eigen/Core>
#include <span>

#include "concord/models/status.h"

namespace concord::online {

// The latest message from in-neighbour j of agent i.
struct NeighbourMessage {
  int index = -1;                // j
  double weight = 0.0;           // a_ij > 0
  const double* data = nullptr;  // message_size() numbers, as transmitted by j
};

// Everything agent i may use at one step.
struct AgentInputs {
  double time_s = 0.0;
  const double* state = nullptr;                 // own measured state, state_size() numbers
  std::span<const NeighbourMessage> neighbours;  // in-neighbours' latest messages
  double leader_weight = 0.0;                    // b_i ≥ 0
  const double* leader = nullptr;                // leader signal, leader_size() numbers (when b_i > 0)
};

class AgentController {
 public:
  virtual ~AgentController() = default;

  int state_size() const { return state_size_; }
  int input_size() const { return input_size_; }
  int message_size() const { return message_size_; }
  int leader_size() const { return leader_size_; }
  bool is_set_up() const { return set_up_; }

  // Computes the input u (input_size() numbers) for this step.
  // Returns kSolved on success; kInvalidInput when the controller is not set
  // up, a pointer is missing or a number is not finite (u is then the safe
  // input, `SafeInput()`); other statuses as the controller documents (e.g.
  // kSolvedInaccurate when a fallback was used). Never throws or allocates.
  [[nodiscard]] Status Step(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u);

  // Writes what this agent transmits (message_size() numbers).
  void WriteMessage(Eigen::Ref<Eigen::VectorXd> message) const { DoWriteMessage(message); }

 protected:
  // Called by the derived Setup() once sizes are known and checked.
  void SetSizes(int state_size, int input_size, int message_size, int leader_size);
  void MarkSetUp(bool set_up) { set_up_ = set_up; }

  virtual Status DoStep(const AgentInputs& in, Eigen::Ref<Eigen::VectorXd> u) = 0;
  virtual void DoWriteMessage(Eigen::Ref<Eigen::VectorXd> message) const = 0;
  // The input applied when the step cannot be computed (default zero).
  virtual void SafeInput(Eigen::Ref<Eigen::VectorXd> u) const { u.setZero(); }

 private:
  int state_size_ = 0;
  int input_size_ = 0;
  int message_size_ = 0;
  int leader_size_ = 0;
  bool set_up_ = false;
};

}  // namespace concord::online
