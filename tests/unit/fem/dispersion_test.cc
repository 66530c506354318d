#include <kolsky/fem/bar.h>
#include <kolsky/fem/dispersion.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace kolsky::fem;

namespace
{
  const double E = 210e9, rho = 7800.0, nu = 0.3, d = 0.05;

  // Bancroft (1941) ν = 0.3 column: (d/L, cp/c0)
  std::vector<std::pair<double, double>> bancroft_nu03()
  {
    std::ifstream in(std::string(KOLSKY_TEST_DATA_DIR) +
                     "/pc-dispersion/bancroft1941_cp_over_c0_vs_d_over_L.csv");
    EXPECT_TRUE(in.good());
    std::vector<std::pair<double, double>> rows;
    std::string line;
    int col = -1;
    while (std::getline(in, line))
    {
      if (line.empty() || line[0] == '#')
        continue;
      std::vector<std::string> f;
      std::stringstream ss(line);
      std::string x;
      while (std::getline(ss, x, ','))
        f.push_back(x);
      if (col < 0)
      {
        for (unsigned i = 0; i < f.size(); ++i)
          if (f[i] == "nu_0.3")
            col = int(i);
        continue;
      }
      rows.push_back({std::stod(f[0]), std::stod(f[col])});
    }
    EXPECT_GT(col, 0);
    return rows;
  }

  // The longitudinal standing wave of a slice of length λ/2 with u_x = 0 on
  // both faces (symmetry planes of the travelling mode): the lowest mode of
  // M⁻¹K whose axial displacement follows cos(πx/Ls) gives c_p = ω / k.
  std::pair<double, double> fe_phase_velocity(BarModel model, double wavelength, unsigned p,
                                              unsigned axial_cells, unsigned lateral_cells)
  {
    BarSettings s;
    s.model = model;
    s.cross_section = model == BarModel::axisymmetric ? CrossSection::round : CrossSection::strip;
    s.length = 0.5 * wavelength;
    s.diameter = d;
    s.degree = p;
    s.element_size = 0.5 * wavelength / axial_cells;
    s.lateral_cells = lateral_cells;
    s.end_condition[0] = s.end_condition[1] = EndCondition::fixed;
    Bar bar(s);
    std::vector<unsigned> free;
    for (unsigned i = 0; i < bar.n_dofs(); ++i)
      if (!bar.dof_constrained(i))
        free.push_back(i);
    const unsigned n = free.size();
    Eigen::MatrixXd A(n, n);
    dealii::Vector<double> e(bar.n_dofs()), ke(bar.n_dofs());
    for (unsigned j = 0; j < n; ++j)
    {
      e = 0.0;
      e[free[j]] = 1.0;
      bar.apply_stiffness(e, ke);
      for (unsigned i = 0; i < n; ++i)
        A(i, j) = ke[free[i]] / std::sqrt(bar.lumped_mass()[free[i]] * bar.lumped_mass()[free[j]]);
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (A + A.transpose()));
    const double k = M_PI / s.length;
    for (unsigned m = 0; m < n; ++m)
    {
      // mass-weighted projection of the axial displacement on sin(πx/Ls)
      double proj = 0.0, norm = 0.0;
      for (unsigned i = 0; i < n; ++i)
      {
        const unsigned dof = free[i];
        const double phi = eig.eigenvectors()(i, m) / std::sqrt(bar.lumped_mass()[dof]);
        const double mass = bar.lumped_mass()[dof];
        norm += mass * phi * phi;
        if (bar.dof_component(dof) == 0)
          proj += mass * phi * std::sin(k * bar.dof_point(dof)[0]);
      }
      if (proj * proj / norm > 0.2 * bar.total_mass())
      {
        const double omega = std::sqrt(eig.eigenvalues()(m));
        return {omega / (2 * M_PI), omega / k};
      }
    }
    ADD_FAILURE() << "no longitudinal mode found";
    return {0.0, 0.0};
  }
} // namespace

TEST(Dispersion, LowFrequencyLimitIsTheRodSpeed)
{
  const double c0 = std::sqrt(E / rho);
  const DispersionCurve pc(DispersionRelation::pochhammer_chree, E, rho, nu, 0.5 * d);
  const DispersionCurve rl(DispersionRelation::rayleigh_lamb_plane_stress, E, rho, nu, 0.5 * d);
  EXPECT_NEAR(pc.phase_velocity(10.0) / c0, 1.0, 1e-7);
  EXPECT_NEAR(rl.phase_velocity(10.0) / c0, 1.0, 1e-7);
  // high-frequency limit of the first mode: the Rayleigh wave speed (Bancroft Vinf = 0.57516 for ν = 0.3)
  EXPECT_NEAR(pc.phase_velocity(3.0 * c0 / (0.5 * d)) / c0, 0.57516, 0.01);
}

TEST(Dispersion, PochhammerRootsMatchBancroftsTable)
{
  const double c0 = std::sqrt(E / rho), a = 0.5 * d;
  const DispersionCurve pc(DispersionRelation::pochhammer_chree, E, rho, nu, a);
  double worst = 0.0;
  for (const auto &[d_over_L, ratio] : bancroft_nu03())
  {
    if (d_over_L == 0.0)
      continue;
    const double F = ratio * d_over_L / 2.0; // f a / c0
    const double f = F * c0 / a;
    const double mine = pc.phase_velocity(f) / c0;
    const double rel = std::abs(mine - ratio) / ratio;
    worst = std::max(worst, rel);
    if (F <= 0.3)
    {
      EXPECT_LT(rel, 5e-3) << "d/L = " << d_over_L;
    }
    EXPECT_LT(rel, 2e-3) << "d/L = " << d_over_L << " (whole table)";
  }
  std::cout << "Pochhammer-Chree vs Bancroft (nu = 0.3): max relative difference " << worst << "\n";
}

TEST(Dispersion, AxisymmetricFeModelFollowsPochhammerChree)
{
  const double c0 = std::sqrt(E / rho), a = 0.5 * d;
  const DispersionCurve pc(DispersionRelation::pochhammer_chree, E, rho, nu, a);
  const auto table = bancroft_nu03();
  double worst_theory = 0.0, worst_table = 0.0;
  for (double wavelength : {0.5, 0.2, 0.12, 0.09})
  {
    const auto [f, c_fe] = fe_phase_velocity(BarModel::axisymmetric, wavelength, 3, 4, 4);
    const double F = f * a / c0;
    ASSERT_LE(F, 0.3);
    const double c_theory = pc.phase_velocity(f);
    // Bancroft at the same d/L (table rows are spaced in d/L): interpolate
    const double dl = d / wavelength;
    double c_table = 0.0;
    for (unsigned i = 1; i < table.size(); ++i)
      if (table[i].first >= dl)
      {
        const double x = (dl - table[i - 1].first) / (table[i].first - table[i - 1].first);
        c_table = c0 * (table[i - 1].second * (1 - x) + table[i].second * x);
        break;
      }
    worst_theory = std::max(worst_theory, std::abs(c_fe - c_theory) / c_theory);
    worst_table = std::max(worst_table, std::abs(c_fe - c_table) / c_table);
    EXPECT_NEAR(c_fe / c_theory, 1.0, 5e-3) << "wavelength " << wavelength;
    EXPECT_NEAR(c_fe / c_table, 1.0, 5e-3) << "wavelength " << wavelength;
    std::cout << "lambda = " << wavelength << " m, f a/c0 = " << F << ": FE c_p/c0 = " << c_fe / c0
              << ", Pochhammer " << c_theory / c0 << ", Bancroft " << c_table / c0 << "\n";
  }
  std::cout << "axisymmetric FE vs Pochhammer max " << worst_theory << ", vs Bancroft max "
            << worst_table << "\n";
}

TEST(Dispersion, PlaneStressStripFollowsRayleighLamb)
{
  const double c0 = std::sqrt(E / rho);
  const DispersionCurve rl(DispersionRelation::rayleigh_lamb_plane_stress, E, rho, nu, 0.5 * d);
  for (double wavelength : {0.2, 0.1})
  {
    const auto [f, c_fe] = fe_phase_velocity(BarModel::fem2d, wavelength, 3, 4, 6);
    const double c_theory = rl.phase_velocity(f);
    EXPECT_NEAR(c_fe / c_theory, 1.0, 2e-3) << "wavelength " << wavelength;
    std::cout << "strip lambda = " << wavelength << " m: FE c_p/c0 = " << c_fe / c0
              << ", Rayleigh-Lamb " << c_theory / c0 << "\n";
  }
}

TEST(Dispersion, FftPropagationIsAShiftWithoutDispersion)
{
  const DispersionCurve none(DispersionRelation::none, E, rho, nu, 0.5 * d);
  const double dt = 1e-7, c0 = none.c0();
  std::vector<double> s(2000);
  for (unsigned i = 0; i < s.size(); ++i)
    s[i] = std::exp(-std::pow((i * dt - 20e-6) / 5e-6, 2));
  const double x = 100 * dt * c0; // a shift of exactly 100 samples
  const auto out = propagate(s, dt, x, none);
  for (unsigned i = 100; i < s.size(); ++i)
    EXPECT_NEAR(out[i], s[i - 100], 1e-9);
}

TEST(Dispersion, TheDispersiveShiftUndoesAPochhammerChreePropagation)
{
  // A 20 mm bar and a pulse with a 6 us rise: f a / c0 reaches 0.2, where
  // c_p is a few per cent below c0, so 1 m of bar delays its high
  // frequencies by microseconds and rings behind the front.
  const double a = 0.01, c0 = std::sqrt(E / rho), L = 1.0;
  const DispersionCurve pc(DispersionRelation::pochhammer_chree, E, rho, nu, a);
  const std::size_t shift = 2000;
  const double dt = L / c0 / double(shift); // L / c0 is a whole number of samples
  std::vector<double> face(6000, 0.0);
  for (std::size_t i = 0; i < face.size(); ++i)
    {
      const double t = double(i) * dt - 20e-6;
      face[i] = t > 0 && t < 60e-6 ? std::pow(std::sin(M_PI * std::min({t, 60e-6 - t, 6e-6}) / 12e-6), 2) : 0.0;
    }
  // At a gauge L downstream: propagated with the full phase velocity, then
  // put back on the face's clock by L / c0, as the three-wave analysis does.
  const auto far = propagate(face, dt, L, pc);
  std::vector<double> gauge(face.size(), 0.0);
  for (std::size_t i = 0; i + shift < far.size(); ++i)
    gauge[i] = far[i + shift];
  const auto corrected = dispersive_shift(gauge, dt, -L, pc);
  double raw = 0, fixed = 0;
  for (std::size_t i = 0; i + shift < face.size(); ++i)
    {
      raw = std::max(raw, std::abs(gauge[i] - face[i]));
      fixed = std::max(fixed, std::abs(corrected[i] - face[i]));
    }
  // Uncorrected, the front's rise and ringing differ from the face signal
  // by tens of per cent of the plateau; corrected, by what the truncation of
  // the record at the gauge leaves (the ringing that arrives after the
  // window): within 1 %.
  EXPECT_GT(raw, 0.1) << raw;
  EXPECT_LT(fixed, 0.01) << fixed;
  // Forward: the face signal carried to a gauge L away is the gauge's.
  const auto forward = dispersive_shift(face, dt, L, pc);
  double worst = 0;
  for (std::size_t i = 0; i + shift < face.size(); ++i)
    worst = std::max(worst, std::abs(forward[i] - gauge[i]));
  EXPECT_LT(worst, 1e-6) << worst;
}
