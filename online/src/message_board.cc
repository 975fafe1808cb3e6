#include "concord/online/message_board.h"

#include <stdexcept>
#include <string>

namespace concord::online {

MessageBoard::MessageBoard(const models::Graph& graph, int message_size) {
  if (message_size < 1) {
    throw std::invalid_argument("MessageBoard: expects message_size >= 1, got " + std::to_string(message_size));
  }
  const int n = graph.num_agents();
  messages_ = Eigen::MatrixXd::Zero(message_size, n);
  neighbours_.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double a = graph.adjacency()(i, j);
      if (a > 0.0) neighbours_[i].push_back({j, a, messages_.col(j).data()});
    }
  }
}

}  // namespace concord::online
