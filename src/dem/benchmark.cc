#include <kolsky/dem/benchmark.h>
#include <kolsky/dem/lattice.h>

#include <chrono>
#include <cmath>
#include <ostream>
#include <random>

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
} // namespace kolsky::dem
