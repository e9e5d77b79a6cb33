#include "pbdvr/traj/cluster.h"

#include <algorithm>
#include <limits>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "pbdvr/core/error.h"
#include "pbdvr/core/random.h"

namespace pbdvr::traj {
namespace {

Eigen::MatrixXd LineDistances(const std::vector<double>& x) {
  const int m = static_cast<int>(x.size());
  Eigen::MatrixXd d(m, m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) d(i, j) = std::abs(x[i] - x[j]);
  }
  return d;
}

Eigen::MatrixXd RandomDistances(Rng& rng, int m) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < m; ++i) p.push_back(rng.UniformVector3(0.0, 1.0));
  Eigen::MatrixXd d(m, m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) d(i, j) = (p[i] - p[j]).norm();
  }
  return d;
}

// Average link from scratch: every step recomputes every cluster-to-cluster distance as the
// mean over all member pairs of the original matrix (no eq. 4.2 update).
struct BruteForceMerge {
  std::set<int> merged;
  double distance;
};
std::vector<BruteForceMerge> BruteForceAverageLink(const Eigen::MatrixXd& d) {
  std::vector<std::set<int>> clusters;
  for (int i = 0; i < d.rows(); ++i) clusters.push_back({i});
  std::vector<BruteForceMerge> merges;
  while (clusters.size() > 1) {
    double best = std::numeric_limits<double>::infinity();
    size_t bi = 0, bj = 0;
    for (size_t a = 0; a < clusters.size(); ++a) {
      for (size_t b = a + 1; b < clusters.size(); ++b) {
        double sum = 0;
        for (int i : clusters[a]) {
          for (int j : clusters[b]) sum += d(i, j);
        }
        const double avg = sum / (clusters[a].size() * clusters[b].size());
        if (avg < best) best = avg, bi = a, bj = b;
      }
    }
    std::set<int> u = clusters[bi];
    u.insert(clusters[bj].begin(), clusters[bj].end());
    merges.push_back({u, best});
    clusters.erase(clusters.begin() + bj);
    clusters[bi] = u;
  }
  return merges;
}

// Original members of each linkage id.
std::vector<std::set<int>> LinkageSets(const std::vector<LinkageRow>& z, int m) {
  std::vector<std::set<int>> sets;
  for (int i = 0; i < m; ++i) sets.push_back({i});
  for (const auto& r : z) {
    std::set<int> u = sets[r.left];
    u.insert(sets[r.right].begin(), sets[r.right].end());
    sets.push_back(u);
  }
  return sets;
}

std::set<std::set<int>> Partition(const std::vector<int>& labels) {
  std::set<std::set<int>> out;
  for (const auto& members : ClusterMembers(labels)) out.insert({members.begin(), members.end()});
  return out;
}

// The linkage loop as it was before it was tuned for speed (row reads, eq. 4.2 on both
// halves), kept as the reference the tuned one must equal bit for bit, ties included.
std::vector<LinkageRow> ReferenceLinkage(const Eigen::MatrixXd& distances) {
  const int m = static_cast<int>(distances.rows());
  std::vector<LinkageRow> linkage;
  Eigen::MatrixXd d = distances;
  std::vector<int> size(m, 1), id(m);
  for (int i = 0; i < m; ++i) id[i] = i;
  std::vector<bool> active(m, true);
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<int> nn(m, -1);
  std::vector<double> nn_d(m, inf);
  auto refresh = [&](int i) {
    nn[i] = -1;
    nn_d[i] = inf;
    for (int j = i + 1; j < m; ++j) {
      if (active[j] && d(i, j) < nn_d[i]) {
        nn_d[i] = d(i, j);
        nn[i] = j;
      }
    }
  };
  for (int i = 0; i < m; ++i) refresh(i);
  for (int step = 0; step + 1 < m; ++step) {
    int i = -1;
    for (int s = 0; s < m; ++s) {
      if (active[s] && nn[s] >= 0 && (i < 0 || nn_d[s] < nn_d[i])) i = s;
    }
    const int j = nn[i];
    linkage.push_back({std::min(id[i], id[j]), std::max(id[i], id[j]), d(i, j), size[i] + size[j]});
    for (int s = 0; s < m; ++s) {
      if (!active[s] || s == i || s == j) continue;
      d(i, s) = d(s, i) = (size[i] * d(i, s) + size[j] * d(j, s)) / (size[i] + size[j]);
    }
    size[i] += size[j];
    id[i] = m + step;
    active[j] = false;
    refresh(i);
    for (int s = 0; s < i; ++s) {
      if (!active[s]) continue;
      if (nn[s] == i || nn[s] == j) {
        refresh(s);
      } else if (d(s, i) < nn_d[s] || (d(s, i) == nn_d[s] && i < nn[s])) {
        nn_d[s] = d(s, i);
        nn[s] = i;
      }
    }
    for (int s = i + 1; s < m; ++s) {
      if (active[s] && nn[s] == j) refresh(s);
    }
  }
  return linkage;
}

void ExpectSameLinkage(const std::vector<LinkageRow>& a, const std::vector<LinkageRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].left, b[k].left) << k;
    EXPECT_EQ(a[k].right, b[k].right) << k;
    EXPECT_EQ(a[k].distance, b[k].distance) << k;
    EXPECT_EQ(a[k].size, b[k].size) << k;
  }
}

TEST(AverageLink, TunedLoopEqualsTheReferenceLoopExactly) {
  Rng rng(21);
  ClusterOptions o;
  o.num_clusters = 1;
  for (int m : {2, 3, 17, 300}) {
    const Eigen::MatrixXd d = RandomDistances(rng, m);
    ExpectSameLinkage(AverageLinkCluster(o, d).linkage, ReferenceLinkage(d));
  }
  // Many exact ties: points on a few integer positions of a line.
  std::vector<double> x;
  for (int i = 0; i < 120; ++i) x.push_back(static_cast<double>(rng.UniformInt(0, 9)));
  const Eigen::MatrixXd ties = LineDistances(x);
  ExpectSameLinkage(AverageLinkCluster(o, ties).linkage, ReferenceLinkage(ties));
}

TEST(AverageLink, LinkageMatchesHandComputedScipyExample) {
  // scipy.cluster.hierarchy.linkage(pdist([[0],[1],[3],[7]]), 'average') =
  //   [[0, 1, 1, 2], [2, 4, 2.5, 3], [3, 5, 17/3, 4]]
  ClusterOptions o;
  o.num_clusters = 1;
  const ClusterResult r = AverageLinkCluster(o, LineDistances({0, 1, 3, 7}));
  ASSERT_EQ(r.linkage.size(), 3u);
  const double expected[3][4] = {{0, 1, 1, 2}, {2, 4, 2.5, 3}, {3, 5, 17.0 / 3.0, 4}};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(r.linkage[k].left, expected[k][0]);
    EXPECT_EQ(r.linkage[k].right, expected[k][1]);
    EXPECT_NEAR(r.linkage[k].distance, expected[k][2], 1e-12);
    EXPECT_EQ(r.linkage[k].size, expected[k][3]);
  }
  // Reversed input: [[2, 3, 1, 2], [1, 4, 2.5, 3], [0, 5, 17/3, 4]].
  const ClusterResult rev = AverageLinkCluster(o, LineDistances({7, 3, 1, 0}));
  EXPECT_EQ(rev.linkage[0].left, 2);
  EXPECT_EQ(rev.linkage[0].right, 3);
  EXPECT_EQ(rev.linkage[1].left, 1);
  EXPECT_EQ(rev.linkage[1].right, 4);
  EXPECT_EQ(rev.linkage[2].left, 0);
  EXPECT_EQ(rev.linkage[2].right, 5);
}

TEST(AverageLink, ThresholdAndCount) {
  const Eigen::MatrixXd d = LineDistances({0, 1, 3, 7});
  ClusterOptions o;
  o.threshold_m = 2.4;  // merges at 1 only (2.5 is above)
  EXPECT_EQ(AverageLinkCluster(o, d).labels, (std::vector<int>{1, 1, 2, 3}));
  o.threshold_m = 2.5;  // a merge exactly at the threshold happens
  EXPECT_EQ(AverageLinkCluster(o, d).labels, (std::vector<int>{1, 1, 1, 2}));
  o.num_clusters = 2;
  o.threshold_m = 0.0;  // ignored when a count is given
  EXPECT_EQ(AverageLinkCluster(o, d).labels, (std::vector<int>{1, 1, 1, 2}));
  o.num_clusters = 4;
  EXPECT_EQ(AverageLinkCluster(o, d).num_clusters, 4);
  o.num_clusters = 5;
  EXPECT_THROW(AverageLinkCluster(o, d), Error);
}

TEST(AverageLink, EqualsBruteForceOnRandomInputs) {
  Rng rng(2024);
  for (int trial = 0; trial < 40; ++trial) {
    const int m = static_cast<int>(rng.UniformInt(2, 12));
    const Eigen::MatrixXd d = RandomDistances(rng, m);
    ClusterOptions o;
    o.num_clusters = 1;
    const ClusterResult r = AverageLinkCluster(o, d);
    const auto expected = BruteForceAverageLink(d);
    ASSERT_EQ(r.linkage.size(), expected.size());
    const auto sets = LinkageSets(r.linkage, m);
    for (size_t k = 0; k < expected.size(); ++k) {
      EXPECT_NEAR(r.linkage[k].distance, expected[k].distance, 1e-12);
      EXPECT_EQ(sets[m + k], expected[k].merged);
      EXPECT_EQ(r.linkage[k].size, static_cast<int>(expected[k].merged.size()));
      EXPECT_LT(r.linkage[k].left, r.linkage[k].right);
    }
    // Every cut equals the brute-force partition after the same number of merges.
    for (int k = 1; k <= m; ++k) {
      o.num_clusters = k;
      const std::vector<int> labels = AverageLinkCluster(o, d).labels;
      std::set<std::set<int>> want;
      std::vector<std::set<int>> live;
      for (int i = 0; i < m; ++i) live.push_back({i});
      for (int s = 0; s < m - k; ++s) {
        live.erase(std::remove_if(live.begin(), live.end(),
                                  [&](const std::set<int>& c) {
                                    return std::includes(expected[s].merged.begin(),
                                                         expected[s].merged.end(), c.begin(),
                                                         c.end());
                                  }),
                   live.end());
        live.push_back(expected[s].merged);
      }
      want.insert(live.begin(), live.end());
      EXPECT_EQ(Partition(labels), want) << "m=" << m << " k=" << k;
    }
  }
}

TEST(AverageLink, InvariantToInputOrder) {
  Rng rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const int m = static_cast<int>(rng.UniformInt(3, 15));
    const Eigen::MatrixXd d = RandomDistances(rng, m);
    std::vector<int> perm(m);
    for (int i = 0; i < m; ++i) perm[i] = i;
    rng.Shuffle(perm);
    Eigen::MatrixXd dp(m, m);
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) dp(i, j) = d(perm[i], perm[j]);
    }
    ClusterOptions o;
    o.threshold_m = 0.45;
    const auto a = AverageLinkCluster(o, d);
    const auto b = AverageLinkCluster(o, dp);
    // Map the permuted labels back to original indices and compare partitions.
    std::vector<int> back(m);
    for (int i = 0; i < m; ++i) back[perm[i]] = b.labels[i];
    EXPECT_EQ(Partition(back), Partition(a.labels));
    for (int k = 0; k + 1 < m; ++k) {
      EXPECT_NEAR(a.linkage[k].distance, b.linkage[k].distance, 1e-12);
    }
  }
}

TEST(AverageLink, DegenerateInputs) {
  ClusterOptions o;
  // One trajectory: one cluster, no merges.
  const auto one = AverageLinkCluster(o, Eigen::MatrixXd::Zero(1, 1));
  EXPECT_EQ(one.labels, std::vector<int>{1});
  EXPECT_TRUE(one.linkage.empty());
  // Identical trajectories: every distance 0, all in one cluster at distance 0.
  const auto same = AverageLinkCluster(o, Eigen::MatrixXd::Zero(4, 4));
  EXPECT_EQ(same.num_clusters, 1);
  for (const auto& r : same.linkage) EXPECT_EQ(r.distance, 0.0);
  EXPECT_THROW(AverageLinkCluster(o, Eigen::MatrixXd::Zero(0, 0)), Error);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(2, 2);
  nan(0, 1) = nan(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(AverageLinkCluster(o, nan), Error);
  Eigen::MatrixXd asym = Eigen::MatrixXd::Zero(2, 2);
  asym(0, 1) = 1.0;
  EXPECT_THROW(AverageLinkCluster(o, asym), Error);
  EXPECT_THROW(AverageLinkCluster(o, Eigen::MatrixXd::Zero(2, 3)), Error);
  // The message names the first bad entry in row-major order, past the 64 x 64 check tiles.
  auto message = [&](const Eigen::MatrixXd& d) {
    try {
      AverageLinkCluster(o, d);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  Eigen::MatrixXd big = Eigen::MatrixXd::Ones(90, 90);
  big.diagonal().setZero();
  big(80, 3) = 2.0;
  EXPECT_NE(message(big).find("not symmetric at (3, 80)"), std::string::npos) << message(big);
  big(80, 3) = 1.0;
  big(70, 75) = big(75, 70) = -1.0;
  EXPECT_NE(message(big).find("entry (70, 75)"), std::string::npos) << message(big);
  o.threshold_m = -1.0;
  EXPECT_FALSE(o.Check().empty());
}

}  // namespace
}  // namespace pbdvr::traj
