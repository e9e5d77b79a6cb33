#include "pbdvr/traj/distance_kernels.h"

#include <immintrin.h>

#include <algorithm>

#include "pbdvr/core/memory.h"
#include "pbdvr/core/parallel.h"

namespace pbdvr::traj {

PackedPaths PackPaths(const std::vector<Path3>& paths) {
  PackedPaths p;
  p.count = paths.size();
  p.samples = paths.empty() ? 0 : paths[0].size();
  const std::size_t n_blocks = (p.count + kLanes - 1) / kLanes;
  // Advised before the first write (7 MB for 1,500 x 200); each block writes only its own
  // range, and every entry.
  const std::size_t size = n_blocks * p.samples * 3 * kLanes;
  p.blocks.reset(new double[size]);
  AdviseHugePages(p.blocks.get(), size * sizeof(double));
  ParallelFor(n_blocks, [&](std::size_t b) {
    for (std::size_t lane = 0; lane < kLanes; ++lane) {
      const Path3& path = paths[std::min(b * kLanes + lane, p.count - 1)];
      for (std::size_t n = 0; n < p.samples; ++n) {
        for (std::size_t c = 0; c < 3; ++c) {
          p.blocks[((b * p.samples + n) * 3 + c) * kLanes + lane] = path[n](c);
        }
      }
    }
  });
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d is not packed");
  p.coords.reserve(p.count);
  for (const Path3& path : paths) p.coords.push_back(path.data()->data());
  return p;
}

namespace {

// Copies the finished sums of one block into the rows' outputs (j > row only).
void StoreBlock(const PackedPaths& p, std::size_t first_row, std::size_t block,
                const double (&sums)[kRowTile][kLanes], double* const* out) {
  const double n = static_cast<double>(p.samples);
  for (std::size_t r = 0; r < kRowTile; ++r) {
    const std::size_t row = first_row + r;
    if (row >= p.count) break;
    for (std::size_t lane = 0; lane < kLanes; ++lane) {
      const std::size_t j = block * kLanes + lane;
      if (j > row && j < p.count) out[r][j] = sums[r][lane] / n;
    }
  }
}

// One variant per instruction set. V vectors of W lanes cover a block (V * W = kLanes); the
// body is the same for all, spelled with the set's intrinsics.
#define PBDVR_MEAN_ROW_KERNEL(NAME, TARGET, VEC, W, ZERO, SET1, LOAD, STORE, SUB, MUL, ADD, SQRT) \
  __attribute__((target(TARGET), optimize("fp-contract=off"))) void NAME(                         \
      const PackedPaths& p, std::size_t first_row, double* const* out) {                          \
    constexpr std::size_t kV = kLanes / (W);                                                      \
    const std::size_t last = p.count - 1, samples = p.samples;                                    \
    const double* own[kRowTile];                                                                  \
    for (std::size_t r = 0; r < kRowTile; ++r) {                                                  \
      own[r] = p.coords[std::min(first_row + r, last)];                                           \
    }                                                                                             \
    const std::size_t n_blocks = (p.count + kLanes - 1) / kLanes;                                 \
    for (std::size_t b = (first_row + 1) / kLanes; b < n_blocks; ++b) {                           \
      VEC acc[kRowTile][kV];                                                                      \
      for (std::size_t r = 0; r < kRowTile; ++r) {                                                \
        for (std::size_t v = 0; v < kV; ++v) acc[r][v] = ZERO();                                  \
      }                                                                                           \
      const double* block = p.blocks.get() + b * samples * 3 * kLanes;                            \
      for (std::size_t n = 0; n < samples; ++n) {                                                 \
        const double* s = block + n * 3 * kLanes;                                                 \
        for (std::size_t v = 0; v < kV; ++v) {                                                    \
          const VEC x = LOAD(s + v * (W)), y = LOAD(s + kLanes + v * (W)),                        \
                    z = LOAD(s + 2 * kLanes + v * (W));                                           \
          for (std::size_t r = 0; r < kRowTile; ++r) {                                            \
            const double* q = own[r] + n * 3;                                                     \
            const VEC dx = SUB(x, SET1(q[0])), dy = SUB(y, SET1(q[1])), dz = SUB(z, SET1(q[2]));  \
            const VEC sq = ADD(ADD(MUL(dx, dx), MUL(dy, dy)), MUL(dz, dz));                       \
            acc[r][v] = ADD(acc[r][v], SQRT(sq));                                                 \
          }                                                                                       \
        }                                                                                         \
      }                                                                                           \
      double sums[kRowTile][kLanes];                                                              \
      for (std::size_t r = 0; r < kRowTile; ++r) {                                                \
        for (std::size_t v = 0; v < kV; ++v) STORE(sums[r] + v * (W), acc[r][v]);                 \
      }                                                                                           \
      StoreBlock(p, first_row, b, sums, out);                                                     \
    }                                                                                             \
  }

PBDVR_MEAN_ROW_KERNEL(MeanRowsSse2, "sse2", __m128d, 2, _mm_setzero_pd, _mm_set1_pd, _mm_loadu_pd,
                      _mm_storeu_pd, _mm_sub_pd, _mm_mul_pd, _mm_add_pd, _mm_sqrt_pd)
PBDVR_MEAN_ROW_KERNEL(MeanRowsAvx2, "avx2", __m256d, 4, _mm256_setzero_pd, _mm256_set1_pd,
                      _mm256_loadu_pd, _mm256_storeu_pd, _mm256_sub_pd, _mm256_mul_pd,
                      _mm256_add_pd, _mm256_sqrt_pd)
// GCC 12 warns about the undefined pass-through operand inside _mm512_sqrt_pd (a false
// positive of its own header).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
PBDVR_MEAN_ROW_KERNEL(MeanRowsAvx512, "avx512f", __m512d, 8, _mm512_setzero_pd, _mm512_set1_pd,
                      _mm512_loadu_pd, _mm512_storeu_pd, _mm512_sub_pd, _mm512_mul_pd,
                      _mm512_add_pd, _mm512_sqrt_pd)
#pragma GCC diagnostic pop
#undef PBDVR_MEAN_ROW_KERNEL

}  // namespace

std::vector<std::pair<std::string, MeanRowKernel>> AvailableMeanRowKernels() {
  std::vector<std::pair<std::string, MeanRowKernel>> out = {{"sse2", &MeanRowsSse2}};
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) out.emplace_back("avx2", &MeanRowsAvx2);
  if (__builtin_cpu_supports("avx512f")) out.emplace_back("avx512f", &MeanRowsAvx512);
  return out;
}

MeanRowKernel BestMeanRowKernel() {
  static const MeanRowKernel best = AvailableMeanRowKernels().back().second;
  return best;
}

}  // namespace pbdvr::traj
