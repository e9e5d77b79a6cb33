#pragma once
// The inner loops of eq. 4.1 over many trajectories (internal to distance.cc; a header so the
// tests can run every instruction-set variant against the plain formula).
//
// Trajectories are packed eight to a block, sample-major, so that one vector register holds
// the same sample of eight trajectories. Each lane accumulates its own pair's sum in sample
// order with separate multiplies and adds (fused multiply-add is switched off for the kernels,
// since AVX-512 offers it and GCC would contract), so every variant gives the bits of the
// scalar MeanPointDistance.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "pbdvr/traj/distance.h"

namespace pbdvr::traj {

inline constexpr std::size_t kLanes = 8;    // trajectories per block
inline constexpr std::size_t kRowTile = 4;  // rows computed together (each block loaded once)

struct PackedPaths {
  std::size_t count = 0;    // m trajectories
  std::size_t samples = 0;  // N samples each
  // blocks[((b * N + n) * 3 + c) * kLanes + lane] = coordinate c of sample n of trajectory
  // b * kLanes + lane (lanes past the end repeat the last trajectory).
  // Not a std::vector: its zero fill was a serial first write of every page before the
  // parallel one.
  std::unique_ptr<double[]> blocks;
  // coords[i][n * 3 + c]: the same values of trajectory i, in the Path3's own storage (an
  // Eigen::Vector3d is three packed doubles), so the paths must outlive the packing.
  std::vector<const double*> coords;
};

// Paths must be non-empty and of equal length (checked by the caller).
PackedPaths PackPaths(const std::vector<Path3>& paths);

// Fills out[r][j] = eq. 4.1 of (first_row + r, j) for every j > first_row + r, r < kRowTile
// (rows past the last are skipped). out[r] may be null for skipped rows.
using MeanRowKernel = void (*)(const PackedPaths& packed, std::size_t first_row,
                               double* const* out);

// The fastest variant this CPU runs (AVX-512, AVX2 or SSE2).
MeanRowKernel BestMeanRowKernel();
// Every variant this CPU runs, with its name (for the tests and benchmarks).
std::vector<std::pair<std::string, MeanRowKernel>> AvailableMeanRowKernels();

}  // namespace pbdvr::traj
