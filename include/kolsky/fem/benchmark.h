#pragma once

#include <kolsky/fem/bar.h>

#include <iosfwd>
#include <vector>

namespace kolsky::fem
{
  struct BenchmarkOptions
  {
    std::vector<BarModel> models = {BarModel::fem1d, BarModel::fem2d, BarModel::axisymmetric};
    std::vector<unsigned> orders = {1, 2, 3, 4};
    unsigned cells = 400;  ///< cells along the bar; the 2D models have 8 across
    unsigned steps = 200;  ///< operator applications timed per operator and case
    unsigned threads = 1;  ///< deal.II thread limit (the sparse product may use threads)
  };

  /// Times K u with both stiffness operators on a 1.5 m steel bar of 50 mm
  /// for each model and order, and prints one figure a line, `name = value
  /// unit`, keyed `<model>.p<order>.`: dofs, cells, for sparse_matrix and
  /// matrix_free seconds_per_apply (the fastest of five batches of steps/5
  /// applications, the two operators' batches interleaved so that both see
  /// the same load of the shared machine) and dofs_per_second,
  /// matrix_free_speedup (sparse time / matrix-free time), relative_difference
  /// of the two products, and auto (1 when `auto` picks matrix-free, 0 when
  /// it picks the sparse matrix).
  void run_benchmark(const BenchmarkOptions &options, std::ostream &out);
} // namespace kolsky::fem
