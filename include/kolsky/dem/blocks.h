#pragma once

// Fixed blocking of every parallel loop of the DEM: the partial sums of a
// block are summed in order, then the blocks in order, so that no result
// depends on the number of threads.

#include <algorithm>
#include <cstddef>

namespace kolsky::dem
{
  constexpr std::size_t block = 2048;

  inline std::size_t blocks_of(std::size_t n) { return (n + block - 1) / block; }

  /// Runs f(b, lo, hi) over the blocks [lo, hi) of n items, on `threads`
  /// threads when there are at least `min_parallel_blocks` blocks (a parallel
  /// region costs more than a small loop).
  struct BlockLoop
  {
    unsigned threads             = 1;
    unsigned min_parallel_blocks = 6;

    template <class F>
    void operator()(std::size_t n, F &&f) const
    {
      const long nb = long(blocks_of(n));
      const int nt  = int(threads);
#pragma omp parallel for schedule(static) num_threads(nt) if (nt > 1 && nb >= long(std::max(2u, min_parallel_blocks)))
      for (long b = 0; b < nb; ++b)
        f(std::size_t(b), std::size_t(b) * block, std::min(n, std::size_t(b + 1) * block));
    }
  };
} // namespace kolsky::dem
