// online::MessageBoard: the in-neighbour lists follow a_ij > 0 (the edge
// j → i) with their weights, and point at the messages agents post.

#include "concord/online/message_board.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

namespace concord::online {
namespace {

// Transmits its state_size() = 2 numbers [7, i].
class Constant final : public AgentController {
 public:
  explicit Constant(double id) : id_(id) {
    SetSizes(2, 1, 2, 0);
    MarkSetUp(true);
  }

 private:
  Status DoStep(const AgentInputs&, Eigen::Ref<Eigen::VectorXd> u) override {
    u.setZero();
    return Status::kSolved;
  }
  void DoWriteMessage(Eigen::Ref<Eigen::VectorXd> m) const override { m << 7.0, id_; }
  double id_;
};

TEST(MessageBoard, InNeighboursOfADirectedGraphWithWeights) {
  // Edges 0 → 1 (weight 2), 0 → 2, 1 → 2 (weight 0.5), 2 → 0.
  const models::Graph g = models::Graph::FromEdges(3, {{0, 1, 2.0}, {0, 2, 1.0}, {1, 2, 0.5}, {2, 0, 1.0}}, true);
  MessageBoard board(g, 2);
  EXPECT_EQ(board.num_agents(), 3);
  EXPECT_EQ(board.message_size(), 2);
  ASSERT_EQ(board.neighbours(0).size(), 1u);
  EXPECT_EQ(board.neighbours(0)[0].index, 2);
  ASSERT_EQ(board.neighbours(1).size(), 1u);
  EXPECT_EQ(board.neighbours(1)[0].index, 0);
  EXPECT_EQ(board.neighbours(1)[0].weight, 2.0);
  ASSERT_EQ(board.neighbours(2).size(), 2u);
  EXPECT_EQ(board.neighbours(2)[0].index, 0);
  EXPECT_EQ(board.neighbours(2)[1].index, 1);
  EXPECT_EQ(board.neighbours(2)[1].weight, 0.5);

  EXPECT_EQ(board.neighbours(2)[0].data[0], 0.0);  // zero until posted
  for (int i = 0; i < 3; ++i) board.Post(i, Constant(i));
  board.message(1)[1] = -4.0;  // a message written directly (e.g. ComputeMessage)
  EXPECT_EQ(board.neighbours(0)[0].data[0], 7.0);
  EXPECT_EQ(board.neighbours(0)[0].data[1], 2.0);
  EXPECT_EQ(board.neighbours(2)[1].data[1], -4.0);
  EXPECT_EQ(board.neighbours(1)[0].data, board.message(0).data());
}

TEST(MessageBoard, UndirectedRingHasTwoNeighboursEach) {
  const MessageBoard board(models::MakeRing(6), 1);
  for (int i = 0; i < 6; ++i) {
    const int lo = std::min((i + 5) % 6, (i + 1) % 6), hi = std::max((i + 5) % 6, (i + 1) % 6);  // i ∓ 1
    ASSERT_EQ(board.neighbours(i).size(), 2u);
    EXPECT_EQ(board.neighbours(i)[0].index, lo);
    EXPECT_EQ(board.neighbours(i)[1].index, hi);
    EXPECT_EQ(board.neighbours(i)[0].weight, 1.0);
  }
}

TEST(MessageBoard, RefusesAnEmptyMessage) { EXPECT_THROW(MessageBoard(models::MakeRing(3), 0), std::invalid_argument); }

}  // namespace
}  // namespace concord::online
