#pragma once
// The k-means engine behind vq.h (thesis algorithm 3): k-means++ starts and Lloyd's
// re-estimation, exact but accelerated with Hamerly's bounds (G. Hamerly, "Making k-means even
// faster", SDM 2010): a point whose distance bounds prove that its centre cannot change is not
// compared with the centres again, and one that must be is compared only with the centres
// whose norm is within reach of its own (Drake and Hamerly's annulus: on the STFT frames of
// 1,000 demos a run of 2.2 of the 64 centres). The result is the plain algorithm's, bit for
// bit: every distance is one formula (SquaredDistance: coordinates summed in index order), ties
// go to the lower centre index, and a bound only skips a point when it wins by a margin far
// above rounding, so near-ties are always decided by full comparison.
//
// Lloyd's loop: assign every point to its nearest centre; then repeat { centres = means of
// their points (a centre left without points stays where it was); stop if no centre moved;
// reassign; stop if no assignment changed (the thesis's criterion) or after max_iterations
// re-estimations, or when the largest centre move was <= epsilon }.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace pbdvr::signal {

// sum over c of (a[c] - b[c])^2, c = 0 .. dim-1 in order.
double SquaredDistance(const double* a, const double* b, int dim);

// out[j] = SquaredDistance(x, centre j) for k centres stored column by column, ct[c * k + j]
// (the data of a column-major k x dim Eigen::MatrixXd); vectorised across the centres, with
// the same bits as SquaredDistance.
void DistancesToCenters(const double* x, const double* ct, int k, int dim, double* out);
// Index of the smallest of out[0..k) (the first on ties); *second gets the second smallest
// value (infinity when k == 1).
int ArgMin(const double* values, int k, double* second = nullptr);

// k-means++ seeding (Arthur & Vassilvitskii 2007) from pbdvr::Rng(seed): the first centre
// uniform, each next one drawn with probability proportional to the squared distance to the
// nearest centre chosen so far. Needs more than k distinct rows (k >= 1).
Eigen::MatrixXd KMeansPlusPlus(const Eigen::Ref<const Eigen::MatrixXd>& points, int k,
                               uint64_t seed);

struct LloydResult {
  Eigen::MatrixXd centers;  // k x dim, the centres the final labels were assigned to
  std::vector<int> labels;  // nearest centre of each point (ties to the lower index)
  int iterations = 0;       // re-estimations done
  bool converged = false;   // stopped because nothing changed any more
};

// Lloyd's loop above from `initial` (k x dim, k >= 1).
LloydResult Lloyd(const Eigen::Ref<const Eigen::MatrixXd>& points, const Eigen::MatrixXd& initial,
                  int max_iterations, double epsilon);

}  // namespace pbdvr::signal
