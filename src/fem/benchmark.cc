#include <kolsky/fem/benchmark.h>

#include <deal.II/base/multithread_info.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <ostream>
#include <random>
#include <string>

namespace kolsky::fem
{
  namespace
  {
    BarSettings bench_bar(BarModel model, unsigned order, unsigned cells, StiffnessOperator op)
    {
      BarSettings s;
      s.name = "bench";
      s.model = model;
      s.degree = order;
      s.length = 1.5;
      s.diameter = 0.05;
      s.element_size = s.length / cells;
      s.lateral_cells = model == BarModel::fem1d ? 0 : 8;
      s.stiffness_operator = op;
      return s;
    }

    // Seconds for `count` applications of the bar's stiffness.
    double time_applications(const Bar &bar, const dealii::Vector<double> &x, dealii::Vector<double> &y,
                             unsigned count)
    {
      const auto start = std::chrono::steady_clock::now();
      for (unsigned k = 0; k < count; ++k)
        bar.apply_stiffness(x, y);
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  } // namespace

  void run_benchmark(const BenchmarkOptions &options, std::ostream &out)
  {
    dealii::MultithreadInfo::set_thread_limit(options.threads);
    out << "threads = " << dealii::MultithreadInfo::n_threads() << " 1\n";
    out << "steps = " << options.steps << " 1\n";
    const unsigned batches = 5, per_batch = std::max(1u, options.steps / batches);
    for (BarModel model : options.models)
      for (unsigned order : options.orders)
      {
        const Bar sparse(bench_bar(model, order, options.cells, StiffnessOperator::sparse_matrix));
        const Bar cells(bench_bar(model, order, options.cells, StiffnessOperator::matrix_free));
        const unsigned n = sparse.n_dofs();
        dealii::Vector<double> x(n), ys(n), ym(n);
        std::mt19937 rng(42);
        std::uniform_real_distribution<double> uni(-1.0, 1.0);
        for (unsigned i = 0; i < n; ++i)
          x[i] = uni(rng);
        sparse.apply_stiffness(x, ys); // warm the caches, and the products to compare
        cells.apply_stiffness(x, ym);
        double best_sparse = std::numeric_limits<double>::max(), best_cells = best_sparse;
        for (unsigned b = 0; b < batches; ++b)
        {
          best_sparse = std::min(best_sparse, time_applications(sparse, x, ys, per_batch) / per_batch);
          best_cells = std::min(best_cells, time_applications(cells, x, ym, per_batch) / per_batch);
        }
        dealii::Vector<double> diff(ym);
        diff -= ys;
        const std::string k = to_string(model) + ".p" + std::to_string(order) + ".";
        out << k << "dofs = " << n << " 1\n";
        out << k << "cells = " << sparse.n_cells() << " 1\n";
        out << k << "sparse_matrix.seconds_per_apply = " << best_sparse << " s\n";
        out << k << "sparse_matrix.dofs_per_second = " << n / best_sparse << " 1/s\n";
        out << k << "matrix_free.seconds_per_apply = " << best_cells << " s\n";
        out << k << "matrix_free.dofs_per_second = " << n / best_cells << " 1/s\n";
        out << k << "matrix_free_speedup = " << best_sparse / best_cells << " 1\n";
        out << k << "relative_difference = " << diff.l2_norm() / ys.l2_norm() << " 1\n";
        out << k << "auto = "
            << (preferred_stiffness_operator(model, order) == StiffnessOperator::matrix_free ? 1 : 0) << " 1\n";
      }
  }
} // namespace kolsky::fem
