#pragma once
// The exchange of a networked control loop on one graph: the latest message
// of every agent (one column each), and for every agent i the list of its
// in-neighbours j (a_ij > 0, in increasing j, with weight a_ij) pointing at
// their columns — exactly what AgentInputs::neighbours expects
// (agent_controller.h). A loop posts every agent's message
// (AgentController::WriteMessage, or a controller's ComputeMessage into
// message(i)), then steps every agent with neighbours(i).
//
// The constructor allocates; message(), Post() and neighbours() never
// allocate or throw. Not copyable or movable (the lists point into the
// columns).

#include <Eigen/Core>
#include <span>
#include <vector>

#include "concord/models/graph.h"
#include "concord/online/agent_controller.h"

namespace concord::online {

class MessageBoard {
 public:
  // Every message zero until written. Throws std::invalid_argument when
  // message_size < 1.
  MessageBoard(const models::Graph& graph, int message_size);
  MessageBoard(const MessageBoard&) = delete;
  MessageBoard& operator=(const MessageBoard&) = delete;

  int num_agents() const { return static_cast<int>(messages_.cols()); }
  int message_size() const { return static_cast<int>(messages_.rows()); }

  // Agent i's latest message (message_size() numbers), 0 ≤ i < num_agents().
  Eigen::Ref<Eigen::VectorXd> message(int i) { return messages_.col(i); }
  Eigen::Ref<const Eigen::VectorXd> message(int i) const { return messages_.col(i); }
  // message(i) ← what `controller` transmits (its message_size() must be message_size()).
  void Post(int i, const AgentController& controller) { controller.WriteMessage(messages_.col(i)); }
  // Agent i's in-neighbours and their latest messages.
  std::span<const NeighbourMessage> neighbours(int i) const { return neighbours_[i]; }

 private:
  Eigen::MatrixXd messages_;
  std::vector<std::vector<NeighbourMessage>> neighbours_;
};

}  // namespace concord::online
