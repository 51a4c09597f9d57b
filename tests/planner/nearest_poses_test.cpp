// The tree's nearest-neighbour query gives the full scan's answer, ties and unusable poses
// included.
#include "nearest_poses.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace graspless::planner {
namespace {

// The scan the query stands for: every usable pose's full distance, in index order.
std::vector<int> full_scan(const Eigen::Vector3d& weights, const std::vector<Pose>& poses,
                           const std::vector<bool>& usable, const Pose& target) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> ties;
  for (int i = 0; i < static_cast<int>(poses.size()); ++i) {
    if (!usable[static_cast<std::size_t>(i)]) continue;
    const double d = pose_distance(weights, poses[static_cast<std::size_t>(i)], target);
    if (d < best - 1e-12) {
      best = d;
      ties.assign(1, i);
    } else if (d <= best + 1e-12) {
      ties.push_back(i);
    }
  }
  return ties;
}

// The index's answer and the full scan's (the first pose usable, as the tree's root always is).
struct Answers {
  std::vector<int> index;
  std::vector<int> scan;
};
Answers both_answers(const NearestPoses& index, const Eigen::Vector3d& weights,
                     const std::vector<Pose>& poses, std::vector<bool>& usable,
                     const Pose& target) {
  usable[0] = true;
  Answers answers;
  index.nearest(
      target, [&](int i) { return usable[static_cast<std::size_t>(i)]; }, answers.index);
  answers.scan = full_scan(weights, poses, usable, target);
  return answers;
}

TEST(NearestPoses, GivesTheFullScansNearestAndTies) {
  const Eigen::Vector3d weights(1.0, 1.0, (50.0 / kPi) * (50.0 / kPi));
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> field(0.0, 100.0);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int queries_with_ties = 0;
  for (int trial = 0; trial < 200; ++trial) {
    NearestPoses index(weights);
    std::vector<Pose> poses;
    std::vector<bool> usable;
    const Pose target{field(random), field(random), angle(random)};
    const int count = 1 + trial * 3;
    for (int i = 0; i < count; ++i) {
      Pose pose{field(random), field(random), angle(random)};
      const double kind = unit(random);
      if (kind < 0.15 && !poses.empty()) {
        pose = poses[static_cast<std::size_t>(i) % poses.size()];  // a regrasp: the same pose
      } else if (kind < 0.3) {
        // Around the target at its heading, a fraction of 1e-12 apart in distance: near-ties
        // decided by the planar part alone.
        pose = {target.x + 1.0 + 4e-13 * std::floor(4 * unit(random)), target.y, target.theta};
      } else if (kind < 0.4) {
        pose.theta = unit(random) < 0.5 ? kPi : -kPi;  // the wrap at +-pi
      }
      poses.push_back(pose);
      usable.push_back(unit(random) > 0.2);
      index.add(pose);
    }
    const Answers answers = both_answers(index, weights, poses, usable, target);
    EXPECT_EQ(answers.index, answers.scan) << "trial " << trial;
    if (answers.scan.size() > 1) ++queries_with_ties;
  }
  EXPECT_GT(queries_with_ties, 20);  // the near-ties are exercised
}

// Past the threshold the k-d tree answers: poses added between queries as the planner adds
// nodes, duplicates (regrasps), headings and targets at the wrap, a heading a turn past it,
// near-ties and unusable poses. Once with the tree from the first pose on, once from the
// planner's threshold.
class NearestPosesTree : public ::testing::TestWithParam<std::size_t> {};

TEST_P(NearestPosesTree, GivesTheFullScansAnswer) {
  const std::size_t index_from = GetParam();
  for (const double heading_weight : {(50.0 / kPi) * (50.0 / kPi), 1.0, 0.0}) {
    const Eigen::Vector3d weights(1.0, 2.0, heading_weight);
    std::mt19937_64 random(23);
    std::uniform_real_distribution<double> field(0.0, 100.0);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    NearestPoses index(weights, index_from);
    std::vector<Pose> poses;
    std::vector<bool> usable;
    int queries = 0;
    int queries_with_ties = 0;
    int tree_answers_with_ties = 0;
    for (int round = 0; round < 400; ++round) {
      Pose target{field(random), field(random), angle(random)};
      if (round % 25 == 0) target.theta = round % 50 == 0 ? kPi : -kPi;
      for (int added = 0; added < 12; ++added) {
        Pose pose{field(random), field(random), angle(random)};
        const double kind = unit(random);
        if (kind < 0.1 && !poses.empty()) {
          pose = poses[static_cast<std::size_t>(random() % poses.size())];
        } else if (kind < 0.15) {
          pose.theta = unit(random) < 0.5 ? kPi : -kPi;
        } else if (kind < 0.2) {
          // Near the target, a fraction of 1e-12 apart or exactly as far: near and exact ties.
          pose = {target.x + 0.5 + 4e-13 * std::floor(3 * unit(random)), target.y, target.theta};
        } else if (kind < 0.25) {
          pose = {target.x, target.y, wrap_angle(target.theta + kPi - 1e-3 * unit(random))};
        } else if (kind < 0.27) {
          pose.theta += 2 * kPi;  // a heading not wrapped, a turn past
        }
        poses.push_back(pose);
        usable.push_back(unit(random) > 0.1);
        index.add(pose);
      }
      const std::int64_t tree_answers = index.indexed_queries();
      const Answers answers = both_answers(index, weights, poses, usable, target);
      ASSERT_EQ(answers.index, answers.scan) << "weight " << heading_weight << ", round " << round;
      if (poses.size() >= index_from) ++queries;
      if (answers.scan.size() > 1) ++queries_with_ties;
      if (answers.scan.size() > 1 && index.indexed_queries() > tree_answers) {
        ++tree_answers_with_ties;
      }
    }
    // Most queries past the threshold were the tree's, not the scan's.
    EXPECT_GT(index.indexed_queries(), queries * 3 / 4) << "weight " << heading_weight;
    EXPECT_GT(queries_with_ties, 10) << "weight " << heading_weight;
    // Exact ties (duplicates) that the tree itself answered, not only those left to the scan.
    EXPECT_GT(tree_answers_with_ties, 3) << "weight " << heading_weight;
  }
}

INSTANTIATE_TEST_SUITE_P(Thresholds, NearestPosesTree,
                         ::testing::Values(std::size_t{1}, NearestPoses::kIndexFrom));

TEST(NearestPoses, NoneWhenNoPoseIsUsable) {
  for (const std::size_t count : {std::size_t{1}, NearestPoses::kIndexFrom + 5}) {
    NearestPoses index({1.0, 1.0, 1.0});
    for (std::size_t i = 0; i < count; ++i) index.add({1.0 + static_cast<double>(i), 2.0, 0.5});
    std::vector<int> ties{7};
    index.nearest(
        {0.0, 0.0, 0.0}, [](int) { return false; }, ties);
    EXPECT_TRUE(ties.empty()) << count << " poses";
  }
}

}  // namespace
}  // namespace graspless::planner
