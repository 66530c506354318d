// The DEM model against theory: oscillation periods, lattice wave speeds,
// energy conservation and balance, time-step refusal, determinism, restart.
#include <kolsky/core/input_error.h>
#include <kolsky/dem/lattice.h>
#include <kolsky/dem/model.h>
#include <kolsky/io/results_file.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

using namespace kolsky::dem;

namespace
{
  // One contact class with a bond only (linear modulus 0), so that the pair
  // is a linear spring in tension and compression alike.
  ContactParameters bond_only(double E, double ratio)
  {
    ContactParameters p;
    p.transgranular[0]                        = ContactClassParameters{};
    p.transgranular[0].name                   = "test";
    p.transgranular[0].linear_modulus         = 0.0;
    p.transgranular[0].bond_modulus           = E;
    p.transgranular[0].bond_stiffness_ratio   = ratio;
    p.transgranular[0].tensile_mean           = 1e12;
    p.transgranular[0].cohesion_mean          = 1e12;
    p.intergranular                           = p.transgranular[0];
    return p;
  }

  // Period from the upward zero crossings of a sampled signal (linear interpolation).
  double period_from_crossings(const std::vector<double> &s, double dt)
  {
    std::vector<double> up;
    for (std::size_t k = 1; k < s.size(); ++k)
      if (s[k - 1] < 0 && s[k] >= 0)
        up.push_back((double(k - 1) + s[k - 1] / (s[k - 1] - s[k])) * dt);
    if (up.size() < 2)
      return 0;
    return (up.back() - up.front()) / double(up.size() - 1);
  }

  template <class T>
  bool same_bits(const std::vector<T> &a, const std::vector<T> &b)
  {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
  }

  bool same_state(const Model &a, const Model &b)
  {
    const Particles &p = a.particles(), &q = b.particles();
    return same_bits(p.x, q.x) && same_bits(p.y, q.y) && same_bits(p.vx, q.vx) && same_bits(p.vy, q.vy) &&
           same_bits(p.omega, q.omega) && same_bits(p.rotation, q.rotation) && same_bits(p.fx, q.fx) &&
           same_bits(p.moment, q.moment) && same_bits(a.contacts().fs_bond, b.contacts().fs_bond) &&
           same_bits(a.contacts().state, b.contacts().state) && a.cracks().size() == b.cracks().size();
  }
} // namespace

TEST(DemModel, TwoParticleNormalAndShearPeriods)
{
  const double R = 1e-4, rho = 2650, t = 1e-3, E = 50e9, ratio = 2.0;
  for (int mode = 0; mode < 2; ++mode)
    {
      ModelOptions o;
      o.thickness = t;
      Model m(o, bond_only(E, ratio));
      m.add_particle(0, 0, R, rho);
      m.add_particle(2 * R, 0, R, rho);
      ASSERT_EQ(m.bond_touching_pairs(1e-9, 1), 1u);
      const double mass = m.particles().mass[0];
      const double kn   = pfc_normal_stiffness(E, R, R, t);
      const double k    = mode == 0 ? kn : kn / ratio;
      // rotations held so that the shear mode is the translational one
      if (mode == 1)
        {
          m.fix_particle(0, fix_rotation);
          m.fix_particle(1, fix_rotation);
        }
      const double v0 = 1e-3;
      if (mode == 0)
        m.particles().vx[0] = -v0, m.particles().vx[1] = v0;
      else
        m.particles().vy[0] = -v0, m.particles().vy[1] = v0;
      const double T  = 2 * M_PI * std::sqrt(0.5 * mass / k);
      const double dt = T / 2000;
      m.check_time_step(dt);
      std::vector<double> rel;
      for (int s = 0; s < 20000; ++s)
        {
          m.step(dt);
          const Particles &p = m.particles();
          rel.push_back(mode == 0 ? p.vx[1] - p.vx[0] : p.vy[1] - p.vy[0]);
        }
      EXPECT_NEAR(period_from_crossings(rel, dt), T, 1e-3 * T) << (mode == 0 ? "normal" : "shear");
    }
}

TEST(DemModel, BondedContactIsElasticInShearUnlessBondedContactsSlide)
{
  // Two overlapping bonded disks, one held, the other moved sideways by five
  // times the linear part's slip distance mu F_n / k_s. The paper's eq. 9
  // (the default) keeps the linear part elastic under the intact bond: its
  // shear force is k_s u_s and nothing slips. PFC's linear parallel bond caps
  // it at mu F_n and counts the slip work.
  const double R = 1e-4, t = 1e-3, E = 50e9, ratio = 2.0, mu = 0.1, overlap = 1e-3 * R;
  const double kn = pfc_normal_stiffness(E, R, R, t), ks = kn / ratio;
  const double slip_distance = mu * kn * overlap / ks, us = 5 * slip_distance;
  for (const bool slide : {false, true})
    {
      ContactParameters cp                       = bond_only(E, ratio);
      cp.transgranular[0].linear_modulus         = E;
      cp.transgranular[0].linear_stiffness_ratio = ratio;
      cp.transgranular[0].friction               = mu;
      cp.intergranular                           = cp.transgranular[0];
      cp.bonded_contacts_slide                   = slide;
      ModelOptions o;
      o.thickness = t;
      Model m(o, cp);
      m.add_particle(0, 0, R, 2650);
      m.add_particle(2 * R - overlap, 0, R, 2650);
      ASSERT_EQ(m.bond_touching_pairs(1e-9, 1), 1u);
      const double v = 1e-3;
      m.fix_particle(0, fix_all, 0, 0, 0);
      m.fix_particle(1, fix_all, 0, v, 0);
      // both disks move as prescribed, so no free mass limits the step; the
      // free pair's limit keeps it in the range the kernel sees in use
      const double dt = 0.2 * std::sqrt(m.particles().mass[1] / kn);
      const int steps = int(std::ceil(us / (v * dt)));
      m.compute_forces();
      for (int s = 0; s < steps; ++s)
        m.step(dt);
      const double moved = v * dt * steps, fs = std::fabs(m.contacts().fs_linear[0]);
      if (slide)
        {
          EXPECT_NEAR(fs, mu * kn * overlap, 1e-2 * mu * kn * overlap);
          EXPECT_GT(m.energies().slip_work, 0.0);
        }
      else
        {
          EXPECT_NEAR(fs, ks * moved, 1e-2 * ks * moved);
          EXPECT_EQ(m.energies().slip_work, 0.0);
        }
    }
}

namespace
{
  // Speed of a smooth velocity pulse between two stations of a bonded chain
  // (rows = 1) or a square lattice, driven at the left column.
  double pulse_speed(std::size_t columns, std::size_t rows, double &theory)
  {
    const double R = 1e-4, rho = 2650, t = 2e-4, E = 50e9;
    ModelOptions o;
    o.thickness = t;
    Model m(o, bond_only(E, 2.5));
    const LatticeLayout l = add_square_lattice(m, columns, rows, R, rho);
    m.bond_touching_pairs(1e-9, 3);
    const double mass = m.particles().mass[0];
    const double kn   = pfc_normal_stiffness(E, R, R, t);
    theory            = 2 * R * std::sqrt(kn / mass); // long-wave limit of omega = 2 sqrt(k/m) sin(qa/2)
    const double a_over_c = 2 * R / theory;
    const double tau      = 40 * a_over_c; // pulse length: wavelength ~ 40 spacings, dispersion < 1e-3
    const double dt       = 0.05 * a_over_c;
    m.check_time_step(dt);
    const std::size_t s1 = columns / 4, s2 = 3 * columns / 4;
    double best1 = 0, best2 = 0;
    std::vector<double> v1, v2;
    for (std::size_t q : l.left_column)
      m.fix_particle(q, fix_all, 0, 0, 0);
    const std::size_t steps = std::size_t((s2 * a_over_c + 2 * tau) / dt);
    for (std::size_t s = 0; s < steps; ++s)
      {
        const double time = m.time() + dt; // velocity over the coming step
        const double v    = time < tau ? 1e-3 * std::pow(std::sin(M_PI * time / tau), 2) : 0.0;
        for (std::size_t q : l.left_column)
          m.fix_particle(q, fix_all, v, 0, 0);
        m.step(dt);
        v1.push_back(m.particles().vx[l.left_column[rows / 2] + s1]);
        v2.push_back(m.particles().vx[l.left_column[rows / 2] + s2]);
      }
    auto peak = [&](const std::vector<double> &v) {
      std::size_t k = std::size_t(std::max_element(v.begin() + 1, v.end() - 1) - v.begin());
      const double a = v[k - 1], b = v[k], c = v[k + 1];
      return (double(k) + 0.5 * (a - c) / (a - 2 * b + c)) * dt;
    };
    best1 = peak(v1);
    best2 = peak(v2);
    return double(s2 - s1) * 2 * R / (best2 - best1);
  }
} // namespace

TEST(DemModel, LongitudinalWaveSpeedInBondedChain)
{
  double theory = 0;
  const double c = pulse_speed(800, 1, theory);
  EXPECT_NEAR(c, theory, 0.01 * theory);
}

TEST(DemModel, LongitudinalWaveSpeedInBondedSquareLattice)
{
  // a P-wave along x: columns move as one, the y-bonds only shear-free
  // neighbours, so c = a sqrt(k_n/m) as in the chain
  double theory = 0;
  const double c = pulse_speed(400, 5, theory);
  EXPECT_NEAR(c, theory, 0.01 * theory);
}

namespace
{
  void build_granite_patch(Model &m, std::size_t columns, std::size_t rows, double R)
  {
    add_hexagonal_lattice(m, columns, rows, R, 2650.0);
    // two "grains": left half quartz, right half feldspar, so IG and TG both occur
    Particles &p = m.particles();
    for (std::size_t q = 0; q < p.size(); ++q)
      {
        const bool right = p.x[q] > R * double(columns);
        p.grain[q]       = right ? 1 : 0;
        p.mineral[q]     = right ? 1 : 0;
        const double r = R, rho = right ? 2600.0 : 2650.0;
        p.mass[q]    = rho * M_PI * r * r * m.thickness();
        p.inertia[q] = 0.5 * p.mass[q] * r * r;
      }
  }
} // namespace

TEST(DemModel, UndampedElasticRunConservesEnergy)
{
  const double R = 1e-4;
  ModelOptions o;
  o.thickness = 2 * R;
  Model m(o, ContactParameters::granite_table3());
  build_granite_patch(m, 8, 8, R);
  // Bonds made across a gap of 1e-3 R: the linear parts (compression only,
  // a kink at contact that velocity Verlet does not conserve across) stay
  // open at this amplitude, the run is the elastic bonded lattice.
  for (std::size_t q = 0; q < m.particles().size(); ++q)
    {
      m.particles().x[q] *= 1.0 + 1e-3;
      m.particles().y[q] *= 1.0 + 1e-3;
    }
  const std::size_t bonds = m.bond_touching_pairs(3e-3 * R, 5);
  ASSERT_EQ(bonds, 8u * 7 + 7u * 15); // every nearest-neighbour pair of the 8 x 8 patch
  std::mt19937_64 rng(11);
  for (std::size_t q = 0; q < m.particles().size(); ++q)
    {
      m.particles().vx[q]    = 0.02 * (uniform_open01(rng) - 0.5);
      m.particles().vy[q]    = 0.02 * (uniform_open01(rng) - 0.5);
      m.particles().omega[q] = 50 * (uniform_open01(rng) - 0.5);
    }
  const double dt = 0.5 * m.stable_time_step();
  m.compute_forces();
  const double input = m.energies().input_work();
  ASSERT_GT(input, 0);
  const int steps = 100000, window = 2000;
  double first = 0, last = 0, worst = 0;
  for (int s = 0; s < steps; ++s)
    {
      m.step(dt);
      if (s % 10 == 0)
        {
          const double r = m.energies().residual();
          worst          = std::max(worst, std::fabs(r));
          if (s < window)
            first += r;
          if (s >= steps - window)
            last += r;
        }
    }
  // drift of the window-averaged residual (velocity Verlet's energy error
  // oscillates with (omega dt)^2; it must not grow)
  const double drift = std::fabs(last - first) / (window / 10) / input;
  EXPECT_LT(drift, 1e-4);
  EXPECT_LT(worst / input, 1e-2);
  EXPECT_EQ(m.cracks().size(), 0u);
  EXPECT_EQ(m.energies().strain_linear, 0.0);
  EXPECT_EQ(m.energies().slip_work, 0.0);
}

namespace
{
  // A hex lattice pulled apart by its top and bottom rows (held in y,
  // free in x), so that bonds break and fragments slide.
  void build_tension(Model &m, std::size_t columns, std::size_t rows, double v)
  {
    const double R = 1e-4;
    build_granite_patch(m, columns, rows, R);
    ContactParameters cp = ContactParameters::granite_table3();
    for (auto &c : cp.transgranular)
      c.tensile_mean *= 0.3, c.cohesion_mean *= 0.3, c.tensile_std *= 0.3, c.cohesion_std *= 0.3;
    m.bond_touching_pairs(1e-9, cp, 99);
    const Particles &p = m.particles();
    double ymin = p.y[0], ymax = p.y[0];
    for (std::size_t q = 0; q < p.size(); ++q)
      ymin = std::min(ymin, p.y[q]), ymax = std::max(ymax, p.y[q]);
    for (std::size_t q = 0; q < p.size(); ++q)
      {
        if (p.y[q] < ymin + 0.1 * R)
          m.fix_particle(q, fix_y, 0, -v, 0);
        if (p.y[q] > ymax - 0.1 * R)
          m.fix_particle(q, fix_y, 0, v, 0);
      }
  }
} // namespace

TEST(DemModel, EnergyBalanceClosesWithBreakage)
{
  const double R = 1e-4;
  ModelOptions o;
  o.thickness = 2 * R;
  Model m(o, ContactParameters::granite_table3());
  build_tension(m, 20, 20, 0.5);
  const double dt = 0.5 * m.stable_time_step();
  m.compute_forces();
  for (int s = 0; s < 30000; ++s)
    m.step(dt);
  const Energies e = m.energies();
  ASSERT_GT(m.cracks().size(), 20u);
  EXPECT_GT(e.broken_bond_energy, 0);
  EXPECT_GT(e.input_work(), 0);
  EXPECT_LT(std::fabs(e.residual()) / e.input_work(), 0.01)
    << "input " << e.input_work() << " kinetic " << e.kinetic_translational << " strain "
    << e.strain_bond + e.strain_linear << " broken " << e.broken_bond_energy << " slip " << e.slip_work;
  // every crack has a sane record
  for (const CrackRecord &c : m.cracks())
    {
      EXPECT_GE(c.angle, 0.0);
      EXPECT_LT(c.angle, 180.0);
      EXPECT_DOUBLE_EQ(c.width, 2 * R);
    }
}

TEST(DemModel, PlatenWorkEqualsEnergyTakenUp)
{
  // a lattice squeezed by two prescribed walls, with local damping: wall work
  // = strain + kinetic + damping (+ slip) to 1 %
  const double R = 1e-4;
  ModelOptions o;
  o.thickness     = 2 * R;
  o.local_damping = 0.7;
  Model m(o, ContactParameters::granite_table3());
  const LatticeLayout l = add_hexagonal_lattice(m, 10, 10, R, 2650.0);
  m.bond_touching_pairs(1e-9, 7);
  WallSpec top, bottom;
  bottom.a = {l.x_min - R, l.y_min};
  bottom.b = {l.x_max + R, l.y_min};
  top.a    = {l.x_min - R, l.y_max};
  top.b    = {l.x_max + R, l.y_max};
  top.modulus = bottom.modulus = 95e9;
  top.name = "top", bottom.name = "bottom";
  const std::size_t wt = m.add_wall(top), wb = m.add_wall(bottom);
  m.set_wall_velocity(wt, {0, -0.05});
  m.set_wall_velocity(wb, {0, 0.05});
  const double dt = 0.5 * m.stable_time_step();
  for (int s = 0; s < 20000; ++s)
    m.step(dt);
  const Energies e = m.energies();
  EXPECT_GT(m.wall_force(wt).y, 0); // pushed up by the specimen
  EXPECT_LT(m.wall_force(wb).y, 0);
  EXPECT_GT(e.wall_work[0], 0);
  EXPECT_GT(e.local_damping_work, 0);
  EXPECT_LT(std::fabs(e.residual()) / e.input_work(), 0.01);
  // equal and opposite platen forces in the quasi-static state
  EXPECT_NEAR(m.wall_force(wt).y, -m.wall_force(wb).y, 0.05 * m.wall_force(wt).y);
}

TEST(DemModel, RefusesUnstableTimeStep)
{
  const double R = 1e-4;
  ModelOptions o;
  o.thickness = 2 * R;
  Model m(o, ContactParameters::granite_table3());
  build_granite_patch(m, 6, 6, R);
  m.bond_touching_pairs(1e-9, 5);
  const double stable = m.stable_time_step();
  EXPECT_NO_THROW(m.check_time_step(stable));
  try
    {
      m.check_time_step(1.5 * stable);
      FAIL() << "an unstable step was accepted";
    }
  catch (const kolsky::core::InputError &e)
    {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("exceeds the stable step"), std::string::npos) << msg;
      // quartz is the stiffest class
      EXPECT_NE(msg.find("TG (quartz)"), std::string::npos) << msg;
    }
  // a step at the stable limit runs without blowing up
  for (int s = 0; s < 2000; ++s)
    m.step(stable);
  EXPECT_TRUE(std::isfinite(m.energies().kinetic_translational));
}

TEST(DemModel, BitIdenticalForOneAndTwoThreads)
{
  ModelOptions o;
  o.thickness           = 2e-4;
  o.min_parallel_blocks = 1;
  Model a(o, ContactParameters::granite_table3());
  o.threads = 2;
  Model b(o, ContactParameters::granite_table3());
  build_tension(a, 46, 46, 5.0);
  build_tension(b, 46, 46, 5.0);
  ASSERT_GT(a.contacts().size(), 2 * 2048u); // several contact blocks
  ASSERT_GT(a.particles().size(), 2048u);     // several particle blocks
  const double dt = 0.5 * a.stable_time_step();
  for (int s = 0; s < 500; ++s)
    {
      a.step(dt);
      b.step(dt);
    }
  EXPECT_GT(a.cracks().size(), 0u);
  EXPECT_TRUE(same_state(a, b));
  const Energies ea = a.energies(), eb = b.energies();
  EXPECT_EQ(ea.residual(), eb.residual());
  EXPECT_EQ(ea.slip_work, eb.slip_work);
}

TEST(DemModel, RestartMatchesUninterruptedRun)
{
  const std::string path = (std::filesystem::temp_directory_path() / "kolsky_dem_restart_test.ckpt").string();
  ModelOptions o;
  o.thickness = 2e-4;
  auto make = [&](Model &m) {
    build_tension(m, 16, 16, 2.0);
    WallSpec w;
    w.a = {-2e-4, 0};
    w.b = {-2e-4, 3e-3};
    w.modulus = 50e9;
    w.friction = 0.3;
    const std::size_t id = m.add_wall(w);
    m.set_wall_velocity(id, {0.5, 0});
  };
  Model a(o, ContactParameters::granite_table3());
  make(a);
  const double dt = 0.5 * a.stable_time_step();
  for (int s = 0; s < 2000; ++s)
    a.step(dt);
  a.save_checkpoint(path);
  for (int s = 0; s < 2000; ++s)
    a.step(dt);

  Model b(ModelOptions{}, ContactParameters{});
  b.load_checkpoint(path);
  for (int s = 0; s < 2000; ++s)
    b.step(dt);
  EXPECT_GT(a.cracks().size(), 0u);
  EXPECT_TRUE(same_state(a, b));
  EXPECT_EQ(a.energies().residual(), b.energies().residual());
  EXPECT_EQ(a.wall_work(0), b.wall_work(0));
  EXPECT_EQ(a.time(), b.time());
  std::remove(path.c_str());

  // a bad file is refused with a sentence
  EXPECT_THROW(b.load_checkpoint(path), kolsky::core::InputError);
}

TEST(DemModel, CrackLogGoesIntoResultsFile)
{
  const std::string path = (std::filesystem::temp_directory_path() / "kolsky_dem_cracks_test.h5").string();
  ModelOptions o;
  o.thickness = 2e-4;
  Model m(o, ContactParameters::granite_table3());
  build_tension(m, 12, 12, 2.0);
  const double dt = 0.5 * m.stable_time_step();
  for (int s = 0; s < 3000; ++s)
    m.step(dt);
  ASSERT_GT(m.cracks().size(), 0u);
  {
    kolsky::io::ResultsFile f(path);
    m.write_cracks(f);
    Model empty(o, ContactParameters::granite_table3());
    empty.write_cracks(f, "/dem/no_cracks");
  }
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
  std::remove(path.c_str());
}

TEST(DemModel, CrackOrientationIsMeasuredFromLoadingAxis)
{
  // a horizontal bond broken in tension leaves a vertical crack: 90 deg from
  // the x axis, 0 deg from the y axis
  for (double axis : {0.0, 90.0})
    {
      ModelOptions o;
      o.thickness    = 1e-3;
      o.loading_axis = axis;
      ContactParameters cp = bond_only(50e9, 2.0);
      cp.transgranular[0].tensile_mean = 1e6;
      Model m(o, cp);
      m.add_particle(0, 0, 1e-4, 2650);
      m.add_particle(2e-4, 0, 1e-4, 2650);
      m.bond_touching_pairs(1e-9, 1);
      m.fix_particle(0, fix_all, -0.05, 0, 0);
      m.fix_particle(1, fix_all, 0.05, 0, 0);
      for (int s = 0; s < 2000 && m.cracks().empty(); ++s)
        m.step(1e-9);
      ASSERT_EQ(m.cracks().size(), 1u);
      EXPECT_NEAR(m.cracks()[0].angle, axis == 0.0 ? 90.0 : 0.0, 1e-6);
      EXPECT_FALSE(m.cracks()[0].shear);
      EXPECT_NEAR(m.cracks()[0].x, 1e-4, 1e-6);
    }
}
