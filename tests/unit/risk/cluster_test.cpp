// Euclidean clustering: split and join cases, against a brute-force reference.
#include "host/cluster/euclidean_cluster.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <set>

#include "tests/unit/risk/synthetic_tunnel.hpp"

namespace tg::cluster {
namespace {

std::vector<Eigen::Vector3f> to_float(const std::vector<Eigen::Vector3d>& v) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& p : v) out.push_back(p.cast<float>());
  return out;
}

void expect_two_cables(double centre_distance_m, double noise_m) {
  // Two 20 mm cables along the track, seen from below (the half facing the tunnel axis).
  auto a = risk_test::sample_bar_surface({5, 0.0, 7.5}, {1, 0, 0}, 2.0, 0.010, 400, noise_m, 1, true, {0, 0, -1});
  auto b = risk_test::sample_bar_surface({5, centre_distance_m, 7.5}, {1, 0, 0}, 2.0, 0.010, 400, noise_m, 2, true, {0, 0, -1});
  a.insert(a.end(), b.begin(), b.end());
  const auto points = to_float(a);
  auto c = euclidean_clusters(points, ClusterConfig{});
  merge_fragments(c, points, ClusterConfig{});  // as the pipeline: long clusters are never joined
  ASSERT_EQ(c.members.size(), 2u);
  for (const auto& m : c.members) {  // each cluster is one cable, whole
    std::set<bool> which;
    for (uint32_t i : m) which.insert(i >= 400);
    EXPECT_EQ(which.size(), 1u);
    EXPECT_EQ(m.size(), 400u);
  }
}

TEST(EuclideanCluster, TwoCablesFiveCentimetresApartAreTwoClusters) {
  // 50 mm between the cables (70 mm centre to centre), with 5 mm noise across the track.
  expect_two_cables(0.07, 0.005);
  // 50 mm centre to centre (a 30 mm gap) with 1 mm noise.
  expect_two_cables(0.05, 0.001);
}

TEST(EuclideanCluster, SparseSmallObjectScatteredAlongTheBeamStaysOneCluster) {
  // A 5 mm x 60 mm bolt seen at grazing incidence: a few points scattered by range noise (mostly along
  // the track, 3 cm) but only millimetres across it.
  std::mt19937_64 rng(3);
  std::normal_distribution<float> along(0, 0.03f), across(0, 0.003f);
  std::uniform_real_distribution<float> height(0, 0.06f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 6; ++i) pts.emplace_back(8.0f + along(rng), across(rng), 7.5f - height(rng));
  ClusterConfig cfg;
  const auto c = euclidean_clusters(pts, cfg);
  ASSERT_EQ(c.members.size(), 1u);
  EXPECT_EQ(c.members[0].size(), 6u);
  // Isotropic clustering at the cross-track tolerance would break it up.
  cfg.along_tolerance_m = cfg.tolerance_m;
  EXPECT_NE(euclidean_clusters(pts, cfg).members.size(), 1u);
}

TEST(EuclideanCluster, FragmentsOfABracketJoinTwoBoltsFarApartDoNot) {
  // A 40 mm bracket seen as three sparse patches 25-30 mm apart across the track (further than the
  // 20 mm link), and a bolt 0.3 m away along the arch.
  std::vector<Eigen::Vector3f> pts;
  for (float y : {-0.03f, 0.0f, 0.028f})
    for (int i = 0; i < 4; ++i) pts.emplace_back(6.0f + 0.01f * static_cast<float>(i), y, 7.80f + 0.004f * static_cast<float>(i));
  for (int i = 0; i < 4; ++i) pts.emplace_back(6.0f + 0.01f * static_cast<float>(i), 0.30f, 7.78f);
  ClusterConfig cfg;
  Clusters c = euclidean_clusters(pts, cfg);
  ASSERT_EQ(c.members.size(), 4u);
  merge_fragments(c, pts, cfg);
  ASSERT_EQ(c.members.size(), 2u);
  EXPECT_EQ(c.members[0].size(), 12u);
  EXPECT_EQ(c.members[1].size(), 4u);
  for (uint32_t i : c.members[0]) EXPECT_EQ(c.label[i], 0);
  for (uint32_t i : c.members[1]) EXPECT_EQ(c.label[i], 1);
  // Nothing is joined into something larger than a bracket.
  cfg.fragment_max_m = 0.025;  // each patch alone is 30 mm long
  c = euclidean_clusters(pts, cfg);
  merge_fragments(c, pts, cfg);
  EXPECT_EQ(c.members.size(), 4u);
}

TEST(EuclideanCluster, SmallClustersAreDroppedAndLabelled) {
  std::vector<Eigen::Vector3f> pts{{0, 0, 0}, {0.01f, 0, 0}, {0.02f, 0, 0}, {5, 5, 5}, {5.01f, 5, 5}};
  ClusterConfig cfg;
  cfg.min_points = 3;
  const auto c = euclidean_clusters(pts, cfg);
  ASSERT_EQ(c.members.size(), 1u);
  EXPECT_EQ(c.label[3], -1);
  EXPECT_EQ(c.label[0], 0);
  cfg.max_points = 2;
  cfg.min_points = 2;
  EXPECT_EQ(euclidean_clusters(pts, cfg).members.size(), 1u);  // only the pair
}

// Without scales, and with scales growing along the track from 1 to 2.5 (range_scale far ahead: the
// pairs are looked at in bands of scale, each pair against the mean of its two scales). Sparse
// points, and dense patches among them (dozens of points to a cell, as the lining at a change of
// cross-section: cells already joined are skipped there).
struct BruteForceCase {
  bool scaled;
  bool dense;
};
class EuclideanClusterBruteForce : public ::testing::TestWithParam<BruteForceCase> {};

TEST_P(EuclideanClusterBruteForce, SameAsBruteForceOnRandomPoints) {
  const bool scaled = GetParam().scaled;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  std::vector<Eigen::Vector3f> pts;
  for (int i = 0; i < 600; ++i) pts.emplace_back(u(rng) * 4, u(rng), u(rng));
  if (GetParam().dense) {
    // Twelve patches of 1000 points, 24 cm along, 6 cm across, 1 cm deep (8 x 6 cm in the metric):
    // unscaled, more points than one worker links alone (the slabs along the track).
    for (int patch = 0; patch < 12; ++patch) {
      const Eigen::Vector3f centre(u(rng) * 4, u(rng), u(rng));
      for (int i = 0; i < 1000; ++i) pts.push_back(centre + Eigen::Vector3f(u(rng) * 0.4f, u(rng) * 0.1f, u(rng) / 60));
    }
  }
  std::vector<float> scales;
  if (scaled) {
    for (const auto& p : pts) scales.push_back(std::clamp(1.0f + (p.x() + 0.6f) * 1.5f, 1.0f, 2.5f));
  }
  ClusterConfig cfg;
  cfg.min_points = 1;
  const auto c = euclidean_clusters(pts, cfg, {}, scales);
  // Brute force: connected components of the anisotropic neighbour graph.
  const float sx = static_cast<float>(cfg.tolerance_m / cfg.along_tolerance_m), r2 = static_cast<float>(cfg.tolerance_m * cfg.tolerance_m);
  std::vector<int> comp(pts.size(), -1);
  int ncomp = 0;
  for (size_t s = 0; s < pts.size(); ++s) {
    if (comp[s] >= 0) continue;
    std::vector<size_t> stack{s};
    comp[s] = ncomp;
    while (!stack.empty()) {
      const size_t a = stack.back();
      stack.pop_back();
      for (size_t b = 0; b < pts.size(); ++b) {
        if (comp[b] >= 0) continue;
        Eigen::Vector3f d = pts[a] - pts[b];
        d.x() *= sx;
        const float k = scaled ? 0.5f * (scales[a] + scales[b]) : 1.0f;
        if (d.squaredNorm() <= r2 * k * k) {
          comp[b] = ncomp;
          stack.push_back(b);
        }
      }
    }
    ++ncomp;
  }
  ASSERT_EQ(static_cast<int>(c.members.size()), ncomp);
  // The same partition: each component is one cluster and each cluster one component.
  std::vector<int> label_of_comp(static_cast<size_t>(ncomp), -2), comp_of_label(c.members.size(), -2);
  for (size_t a = 0; a < pts.size(); ++a) {
    ASSERT_GE(c.label[a], 0) << a;
    int& l = label_of_comp[static_cast<size_t>(comp[a])];
    int& k = comp_of_label[static_cast<size_t>(c.label[a])];
    if (l == -2) l = c.label[a];
    if (k == -2) k = comp[a];
    ASSERT_EQ(l, c.label[a]) << "point " << a << ": its component is split";
    ASSERT_EQ(k, comp[a]) << "point " << a << ": its cluster joins two components";
  }
  // The bands of scale linked on three workers: the same clusters, in the same order.
  const auto c3 = euclidean_clusters(pts, cfg, {}, scales, 3);
  EXPECT_EQ(c3.label, c.label);
  EXPECT_EQ(c3.members, c.members);
  // The draw joins some points and leaves others apart.
  EXPECT_GT(ncomp, 20);
  EXPECT_LT(ncomp, 590);
}

INSTANTIATE_TEST_SUITE_P(Scales, EuclideanClusterBruteForce,
                         ::testing::Values(BruteForceCase{false, false}, BruteForceCase{true, false}, BruteForceCase{false, true},
                                           BruteForceCase{true, true}),
                         [](const ::testing::TestParamInfo<BruteForceCase>& p) {
                           return std::string(p.param.scaled ? "Scaled" : "Unscaled") + (p.param.dense ? "Dense" : "Sparse");
                         });

}  // namespace
}  // namespace tg::cluster
