#include <kolsky/dem/benchmark.h>
#include <kolsky/dem/lattice.h>
#include <kolsky/dem/particle_bar.h>

#include <chrono>
#include <cmath>
#include <ostream>
#include <random>
#include <vector>

namespace kolsky::dem
{
  void run_benchmark(const BenchmarkOptions &options, std::ostream &out)
  {
    const double R = 1e-4;
    ContactParameters cp = ContactParameters::granite_table3();
    ModelOptions mo;
    mo.thickness = 2 * R;
    mo.threads   = options.threads;
    Model model(mo, cp);
    const std::size_t columns = std::max<std::size_t>(1, std::size_t(std::ceil(std::sqrt(double(options.particles)))));
    const std::size_t rows    = (options.particles + columns - 1) / columns;
    add_hexagonal_lattice(model, columns, rows, R, 2650.0);
    model.bond_touching_pairs(1e-3 * R, 42);
    std::mt19937_64 rng(7);
    Particles &p = model.particles();
    for (std::size_t q = 0; q < p.size(); ++q)
      {
        p.vx[q]    = 0.01 * (uniform_open01(rng) - 0.5);
        p.vy[q]    = 0.01 * (uniform_open01(rng) - 0.5);
        p.omega[q] = 10.0 * (uniform_open01(rng) - 0.5);
      }
    const double dt = model.stable_time_step();
    model.compute_forces();
    const auto start = std::chrono::steady_clock::now();
    for (unsigned s = 0; s < options.steps; ++s)
      model.step(dt);
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double n  = double(p.size());
    const double nc = double(model.contacts().size());
    out << "particle_steps_per_second = " << n * options.steps / seconds << " 1/s\n";
    out << "contact_updates_per_second = " << nc * options.steps / seconds << " 1/s\n";
    out << "bytes_per_particle = " << double(model.bytes()) / n << " B\n";
    out << "threads = " << model.threads() << " 1\n";
    out << "particles = " << p.size() << " 1\n";
    out << "contacts = " << model.contacts().size() << " 1\n";
    out << "bonds_broken = " << model.cracks().size() << " 1\n";
    out << "rebuilds = " << model.rebuild_count() << " 1\n";
    out << "steps = " << options.steps << " 1\n";
    out << "time_step = " << dt << " s\n";
    out << "wall_seconds = " << seconds << " s\n";
  }

  namespace
  {
    // Bytes per second of a[i] = b[i] + s c[i] over n doubles (24 B an item), best of five.
    double triad_bandwidth(std::size_t n, unsigned threads)
    {
      std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
      double best = 0.0;
      for (int rep = 0; rep < 5; ++rep)
        {
          const auto start = std::chrono::steady_clock::now();
          const long m = long(n);
#pragma omp parallel for schedule(static) num_threads(int(threads))
          for (long i = 0; i < m; ++i)
            a[std::size_t(i)] = b[std::size_t(i)] + 0.5 * c[std::size_t(i)];
          const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          best = std::max(best, 24.0 * double(n) / s);
        }
      volatile double sink = a[n / 2];
      (void)sink;
      return best;
    }
  } // namespace

  void run_particle_bar_benchmark(const BenchmarkOptions &options, std::ostream &out)
  {
    ParticleBarSettings s;
    s.name = "benchmark";
    s.width = 0.05;
    s.thickness = 0.015;
    s.radius = 1e-4;
    s.threads = options.threads;
    const std::size_t rows = 250;
    const std::size_t columns = std::max<std::size_t>(3, (options.particles + rows - 1) / rows);
    s.length = 2 * s.radius * double(columns);
    ParticleBar bar(s);
    std::mt19937_64 rng(7);
    auto &ux = const_cast<std::vector<double> &>(bar.ux());
    for (std::size_t q = 0; q < bar.particle_count(); ++q)
      ux[q] = 1e-9 * (uniform_open01(rng) - 0.5);
    bar.set_time_step(bar.stable_time_step());
    bar.initialize(0.0);
    const auto start = std::chrono::steady_clock::now();
    for (unsigned k = 0; k < options.steps; ++k)
      bar.step();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double n = double(bar.particle_count()), rate = n * options.steps / seconds;
    out << "particle_steps_per_second = " << rate << " 1/s\n";
    out << "bytes_per_particle = " << double(bar.bytes()) / n << " B\n";
    out << "sweep_bytes_per_second = " << 96.0 * rate << " B/s\n";
    out << "triad_bytes_per_second = " << triad_bandwidth(std::size_t(6 * n), options.threads) << " B/s\n";
    out << "threads = " << options.threads << " 1\n";
    out << "particles = " << bar.particle_count() << " 1\n";
    out << "columns = " << bar.columns() << " 1\n";
    out << "active_columns = " << bar.active_columns() << " 1\n";
    out << "steps = " << options.steps << " 1\n";
    out << "time_step = " << bar.time_step() << " s\n";
    out << "wall_seconds = " << seconds << " s\n";
  }
} // namespace kolsky::dem
