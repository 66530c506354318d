// The particle bar against the theory of its square lattice: the long-wave
// speeds, the chain's dispersion relation, the largest frequency (the
// stable step), the energy balance, and bit-identity of its shortcuts.
#include <kolsky/core/input_error.h>
#include <kolsky/dem/particle_bar.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <random>

using namespace kolsky::dem;

namespace
{
  /// sigma0 sin(pi t / T) on [0, T], as its exact mean over a window.
  std::function<double(double, double)> half_sine(double amplitude, double duration)
  {
    auto integral = [=](double t) {
      const double s = std::min(std::max(t, 0.0), duration);
      return amplitude * duration / M_PI * (1.0 - std::cos(M_PI * s / duration));
    };
    return [=](double t0, double t1) {
      return t1 > t0 ? (integral(t1) - integral(t0)) / (t1 - t0) : 0.0;
    };
  }

  ParticleBarSettings small_bar()
  {
    ParticleBarSettings s;
    s.name = "test";
    s.length = 0.4;
    s.width = 0.01;
    s.thickness = 0.01;
    s.radius = 2.5e-4; // 20 rows, 800 columns
    return s;
  }

  // First time |signal| reaches half its peak, linear between samples.
  double half_peak_time(const std::vector<double> &t, const std::vector<double> &s)
  {
    double peak = 0;
    for (double v : s)
      peak = std::max(peak, std::abs(v));
    for (std::size_t i = 1; i < s.size(); ++i)
      if (std::abs(s[i]) >= 0.5 * peak)
        {
          const double a = std::abs(s[i - 1]), b = std::abs(s[i]);
          return t[i - 1] + (t[i] - t[i - 1]) * (0.5 * peak - a) / (b - a);
        }
    return NAN;
  }

  double measured_speed(double amplitude)
  {
    ParticleBar bar(small_bar());
    bar.set_time_step(bar.stable_time_step());
    bar.set_pulse(half_sine(amplitude, 20e-6), 20e-6);
    const unsigned a = bar.add_gauge("a", 0.1, 0.0, 1.5e-3), b = bar.add_gauge("b", 0.3, 0.0, 1.5e-3);
    bar.initialize(0.0);
    std::vector<double> t, sa, sb;
    while (bar.time() < 75e-6)
      {
        bar.step();
        t.push_back(bar.time());
        sa.push_back(bar.gauge_stress(a));
        sb.push_back(bar.gauge_stress(b));
      }
    return 0.2 / (half_peak_time(t, sb) - half_peak_time(t, sa));
  }
} // namespace

TEST(ParticleBar, LayoutRoundsTheRadiusToTheWidthAndSaysSo)
{
  ParticleBarSettings s;
  s.width = 0.05, s.length = 1.5, s.radius = 1e-4;
  ParticleBarLayout l = particle_bar_layout(s);
  EXPECT_EQ(l.rows, 250u);
  EXPECT_EQ(l.columns, 7500u);
  EXPECT_TRUE(l.note.empty()) << l.note;
  s.radius = 4e-4; // 62.5 rows
  l = particle_bar_layout(s);
  EXPECT_EQ(l.rows, 63u);
  EXPECT_NEAR(l.radius, 0.05 / 126, 1e-15);
  EXPECT_NE(l.note.find("does not fill the width"), std::string::npos) << l.note;
  EXPECT_NE(l.note.find("63 rows"), std::string::npos) << l.note;
  s.length = 1e-3;
  EXPECT_THROW(particle_bar_layout(s), kolsky::core::InputError);
}

TEST(ParticleBar, LatticeFrequenciesAtTheZoneCentreAndEdges)
{
  ParticleBar bar(small_bar());
  const SquareLattice &l = bar.lattice();
  const double m = l.mass, kn = l.pair.kn_bond + l.pair.kn_contact, ks = l.pair.ks_bond;
  const double a = 2 * l.radius;
  // Gamma: two zero translations and the rotation against the shear springs, 8 ks r^2 / I = 16 ks / m
  auto w = l.squared_frequencies(0, 0);
  EXPECT_NEAR(w[0], 0.0, 1e-9 * w[2]);
  EXPECT_NEAR(w[1], 0.0, 1e-9 * w[2]);
  EXPECT_NEAR(w[2], 16 * ks / m, 1e-12 * w[2]);
  // X = (pi/a, 0): u_x alone against the normal springs, 4 kn / m
  w = l.squared_frequencies(M_PI / a, 0);
  bool found = false;
  for (double v : w)
    found = found || std::abs(v - 4 * kn / m) < 1e-12 * v;
  EXPECT_TRUE(found);
  // M = (pi/a, pi/a): u_x against 4 normal and 4 shear springs
  w = l.squared_frequencies(M_PI / a, M_PI / a);
  EXPECT_NEAR(w[2], 4 * (kn + ks) / m, 1e-12 * w[2]);
  EXPECT_GE(l.largest_frequency(), std::sqrt(4 * (kn + ks) / m) * (1 - 1e-14));
  // the axial branch along x is the chain's
  for (double frac : {0.05, 0.3, 0.7})
    {
      const double kx = frac * M_PI / a;
      const double expected = std::pow(l.axial_frequency(kx, true), 2);
      w = l.squared_frequencies(kx, 0);
      double best = 1e300;
      for (double v : w)
        best = std::min(best, std::abs(v - expected));
      EXPECT_LT(best, 1e-10 * expected);
    }
}

TEST(ParticleBar, LongWaveSpeedsInCompressionAndTensionAgainstTheLattice)
{
  ParticleBar bar(small_bar());
  const double c_comp = bar.lattice().axial_wave_speed(true), c_tens = bar.lattice().axial_wave_speed(false);
  // the paper's disks: E_c = Ebar_c = 210 GPa, 9931 kg/m^3: sqrt(8 E / (pi rho)) and sqrt(4 E / (pi rho))
  EXPECT_NEAR(c_comp, std::sqrt(8 * 210e9 / (M_PI * 9931)), 1e-9 * c_comp);
  EXPECT_NEAR(c_tens, std::sqrt(4 * 210e9 / (M_PI * 9931)), 1e-9 * c_tens);
  EXPECT_NEAR(bar.bulk_density(), 9931 * M_PI / 4, 1e-9);
  EXPECT_NEAR(measured_speed(100e6) / c_comp, 1.0, 0.01);
  EXPECT_NEAR(measured_speed(-100e6) / c_tens, 1.0, 0.01);
}

TEST(ParticleBar, FreeChainModesOscillateAtTheDispersionRelation)
{
  // Bonds only (no contact part), so that the lattice is linear: the mode
  // u_c = cos(n pi (c + 1/2) / N) of a free-free chain of N columns,
  // uniform across the rows, has omega_n = 2 sqrt(k/m) sin(n pi / 2N);
  // leapfrog's own frequency follows from sin(w dt / 2) = omega dt / 2.
  ParticleBarSettings s = small_bar();
  s.length = 0.02; // 40 columns
  s.contact_modulus = 0.0;
  s.far_end_dashpot = false;
  for (unsigned n : {1u, 10u, 20u, 30u})
    {
      ParticleBar bar(s);
      const unsigned N = bar.columns();
      const double kappa = n * M_PI / (N * 2 * bar.radius());
      const double omega = bar.lattice().axial_frequency(kappa, false);
      EXPECT_NEAR(omega, 2 * std::sqrt(bar.lattice().pair.kn_bond / bar.particle_mass()) * std::sin(n * M_PI / (2.0 * N)),
                  1e-9 * omega);
      const double dt = 0.5 * bar.stable_time_step();
      bar.set_time_step(dt);
      std::vector<double> &ux = const_cast<std::vector<double> &>(bar.ux());
      for (unsigned c = 0; c < N; ++c)
        for (unsigned j = 0; j < bar.rows(); ++j)
          ux[bar.index(c, j)] = 1e-9 * std::cos(n * M_PI * (c + 0.5) / N);
      bar.initialize(0.0);
      const double w_leapfrog = 2.0 / dt * std::asin(0.5 * omega * dt);
      // time of the 4th upward... downward zero crossing of column 0
      double last = bar.ux()[0], t_cross = 0;
      int crossings = 0;
      while (crossings < 8)
        {
          const double t0 = bar.time();
          bar.step();
          const double now = bar.ux()[0];
          if ((last > 0) != (now > 0))
            {
              ++crossings;
              t_cross = t0 + dt * last / (last - now);
            }
          last = now;
        }
      // crossings at (k + 1/2) pi / w
      const double expected = 7.5 * M_PI / w_leapfrog;
      EXPECT_NEAR(t_cross / expected, 1.0, 2e-4) << "mode " << n;
    }
}

TEST(ParticleBar, TheStableStepIsSharp)
{
  // Just below 2 / omega_max a random state stays bounded; just above, the
  // highest mode grows.
  auto growth = [](double factor) {
    ParticleBarSettings s = small_bar();
    s.length = 0.01;
    s.width = 0.005;
    s.far_end_dashpot = false;
    s.contact_modulus = 0.0; // linear, so that omega_max holds everywhere
    s.safety_factor = 1.0;
    ParticleBar bar(s);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1e-9, 1e-9);
    auto &ux = const_cast<std::vector<double> &>(bar.ux());
    auto &uy = const_cast<std::vector<double> &>(bar.uy());
    for (std::size_t i = 0; i < bar.particle_count(); ++i)
      {
        ux[i] = u(rng);
        uy[i] = u(rng);
      }
    bar.set_time_step_unchecked(factor * bar.critical_time_step());
    bar.initialize(0.0);
    const double e0 = bar.energy().strain;
    for (int k = 0; k < 500; ++k)
      bar.step();
    return std::abs(bar.energy().strain / e0);
  };
  EXPECT_LT(growth(0.98), 1.01);
  EXPECT_GT(growth(1.03), 1e3);
}

TEST(ParticleBar, RefusesAStepAboveItsStableStep)
{
  ParticleBar bar(small_bar());
  try
    {
      bar.set_time_step(1.01 * bar.stable_time_step());
      FAIL();
    }
  catch (const kolsky::core::InputError &e)
    {
      EXPECT_NE(std::string(e.what()).find("particle bar 'test'"), std::string::npos) << e.what();
    }
}

TEST(ParticleBar, EnergyBalanceOverAPulse)
{
  // kinetic + strain + dashpot loss = work in, with the wave inside the bar,
  // then after the far-end dashpot has taken it
  ParticleBarSettings s = small_bar();
  s.length = 0.5;
  ParticleBar bar(s);
  bar.set_time_step(bar.stable_time_step());
  bar.set_pulse(half_sine(100e6, 20e-6), 20e-6);
  bar.initialize(0.0);
  double worst = 0, input = 0;
  while (bar.time() < 130e-6)
    {
      bar.step();
      if (bar.step_count() % 50 == 0)
        {
          const ParticleBarEnergy e = bar.energy();
          input = std::max(input, e.external_work);
          worst = std::max(worst, std::abs(e.total() + e.dashpot_absorbed - e.external_work));
        }
    }
  const ParticleBarEnergy e = bar.energy();
  EXPECT_GT(e.dashpot_absorbed, 0.95 * e.external_work); // the pulse has left through the dashpot
  // the input: sigma^2 / (rho c) A integrated over the pulse
  const double c = bar.lattice().axial_wave_speed(true), rho = bar.bulk_density();
  const double analytic = 100e6 * 100e6 / (rho * c) * bar.area() * 0.5 * 20e-6;
  EXPECT_NEAR(input / analytic, 1.0, 0.01);
  EXPECT_LT(worst / input, 1e-6);
}

TEST(ParticleBar, SkippingQuietColumnsAndThreadsChangeNoBit)
{
  ParticleBarSettings s = small_bar();
  auto run = [&](bool skip, unsigned threads) {
    s.threads = threads;
    ParticleBar bar(s);
    bar.set_skip_quiet_columns(skip);
    bar.set_time_step(bar.stable_time_step());
    bar.set_pulse(half_sine(100e6, 20e-6), 20e-6);
    bar.initialize(0.0);
    for (int k = 0; k < 1500; ++k)
      bar.step([&] {
        // a force on the far end, as a coupling gives, from step 200 on
        if (bar.step_count() >= 200)
          bar.add_end_force(bar.index(bar.columns() - 1, 3), -1e3, 10.0);
      });
    std::vector<double> state = bar.ux();
    state.insert(state.end(), bar.vx_half().begin(), bar.vx_half().end());
    state.push_back(bar.energy().total());
    return state;
  };
  const std::vector<double> reference = run(false, 1);
  EXPECT_EQ(run(true, 1), reference);
  EXPECT_EQ(run(true, 2), reference);
  EXPECT_EQ(run(false, 2), reference);
}

TEST(ParticleBar, AChangeOfStepKeepsTheBalanceAndTheOrder)
{
  // A run that drops to a third of its step while the pulse is on and the
  // wave in flight, and returns to it later, as the shpb scene does around
  // its coupled phase. Its gauge record lies closer to the record of the
  // small step held throughout than the large step's does (by 0.54 of the
  // large step's distance; a change that did not re-centre the half-step
  // velocities gives 0.97). The balance holds to what a change of step
  // moves leapfrog's kinetic energy, m v(n)^2/2 less m (dt a)^2/8: a fraction
  // up to (omega dt)^2/8 of the energy in each mode, so that the little
  // energy in modes near omega_max gives about 1e-5 here, against 4e-9 with
  // one step.
  ParticleBarSettings s = small_bar();
  s.length = 0.5;
  s.contact_modulus = 0.0; // linear, so that the scheme's error is of second order
  struct Record
  {
    std::vector<double> stress;
    double worst_balance = 0, input = 0;
  };
  const double dt = ParticleBar(s).stable_time_step();
  // ticks of dt/3; a sample every 75 ticks; `fine(tick)` says which step to take
  auto run = [&](const std::function<bool(long)> &fine) {
    ParticleBar bar(s);
    bar.set_pulse(half_sine(100e6, 20e-6), 20e-6);
    const unsigned g = bar.add_gauge("g", 0.2, 0.0, 1.5e-3);
    bar.set_time_step(fine(0) ? dt / 3 : dt);
    bar.initialize(0.0);
    Record r;
    for (long tick = 0; tick < 75 * 120;)
      {
        const bool f = fine(tick);
        bar.set_time_step(f ? dt / 3 : dt);
        bar.step();
        tick += f ? 1 : 3;
        if (tick % 75 == 0)
          {
            r.stress.push_back(bar.gauge_stress(g));
            const ParticleBarEnergy e = bar.energy();
            r.input = std::max(r.input, e.external_work);
            r.worst_balance =
              std::max(r.worst_balance, std::abs(e.total() + e.dashpot_absorbed - e.external_work));
          }
      }
    return r;
  };
  const Record coarse = run([](long) { return false; });
  const Record smooth = run([](long) { return true; });
  const Record switched = run([](long tick) { return tick >= 75 * 20 && tick < 75 * 70; });
  auto distance = [](const Record &a, const Record &b) {
    double d = 0, n = 0;
    for (std::size_t i = 0; i < a.stress.size(); ++i)
      d += std::pow(a.stress[i] - b.stress[i], 2), n += b.stress[i] * b.stress[i];
    return std::sqrt(d / n);
  };
  EXPECT_GT(distance(coarse, smooth), 0.0);
  EXPECT_LT(distance(switched, smooth), 0.75 * distance(coarse, smooth));
  std::cout << "relative L2 to the small step: large " << distance(coarse, smooth) << ", switched "
            << distance(switched, smooth) << "; balance " << coarse.worst_balance / coarse.input << " (one step), "
            << switched.worst_balance / switched.input << " (switched)" << std::endl;
  EXPECT_LT(coarse.worst_balance / coarse.input, 1e-6);
  EXPECT_LT(switched.worst_balance / switched.input, 5e-5);
}
