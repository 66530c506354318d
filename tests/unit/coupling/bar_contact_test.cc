// The bar-to-bar contact of particle bars against the FE bars': a pulse in
// two particle bars end to end and in two fem2d strips of the same waves
// (the particle bars' compressive modulus, nu = 0: the square lattice has no
// Poisson coupling) joined by the same contact stiffness reaches the second
// bar's gauge alike. The tolerance is what the two models differ by in one
// bar without a contact, measured here too: the contact must add little to
// it.
#include <kolsky/dem/particle_bar_contact.h>
#include <kolsky/fem/bar.h>
#include <kolsky/fem/pulse.h>
#include <kolsky/fem/striker.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <memory>

using namespace kolsky;

namespace
{
  constexpr double width = 0.01, thickness = 0.01, radius = 2.5e-4, length = 0.2;
  constexpr double sample = 0.25e-6, end_time = 100e-6, gauge = 0.1; // gauge 0.1 m into the second bar

  std::shared_ptr<const fem::Pulse> pulse() { return fem::make_half_sine(50e6, 40e-6); }

  dem::ParticleBarSettings particle_bar(const std::string &name, double bar_length, bool loaded)
  {
    dem::ParticleBarSettings s;
    s.name = name;
    s.length = bar_length;
    s.width = width;
    s.thickness = thickness;
    s.radius = radius;
    s.far_end_dashpot = !loaded;
    return s;
  }

  fem::BarSettings fem2d_twin(const std::string &name, double bar_length, bool loaded, double modulus)
  {
    fem::BarSettings s;
    s.name = name;
    s.model = fem::BarModel::fem2d;
    s.cross_section = fem::CrossSection::strip;
    s.length = bar_length;
    s.diameter = width;
    s.thickness = thickness;
    s.youngs_modulus = modulus;
    s.poisson_ratio = 0.0;
    s.degree = 2;
    s.element_size = 1e-3;
    s.end_condition[0] = fem::EndCondition::free;
    s.end_condition[1] = loaded ? fem::EndCondition::free : fem::EndCondition::dashpot;
    return s;
  }

  /// The gauge's strain every `sample` to end_time.
  std::vector<double> record(const std::function<void()> &step, const std::function<double()> &time,
                             const std::function<double()> &strain)
  {
    std::vector<double> r;
    for (double t = sample; t <= end_time + 1e-12; t += sample)
      {
        while (time() < t - 1e-15)
          step();
        r.push_back(strain());
      }
    return r;
  }

  double relative_l2(const std::vector<double> &a, const std::vector<double> &b)
  {
    double d = 0, n = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      d += (a[i] - b[i]) * (a[i] - b[i]), n += b[i] * b[i];
    return std::sqrt(d / n);
  }

  auto with_pulse(dem::ParticleBar &bar)
  {
    auto p = pulse();
    bar.set_pulse([p](double t0, double t1) { return p->average(t0, t1); }, p->end_time());
  }
} // namespace

TEST(BarContact, ParticleBarsAndTheirFem2dTwinCarryOnePulseThroughAContact)
{
  // one bar, gauge as far from the loaded end as in the pair
  dem::ParticleBar single(particle_bar("single", 2 * length, false));
  with_pulse(single);
  const unsigned gs = single.add_gauge("g", length + gauge, 0.0, 1.5e-3);
  single.set_time_step(single.stable_time_step());
  single.initialize();
  const auto particle_single = record([&] { single.step(); }, [&] { return single.time(); },
                                      [&] { return single.gauge_strain(gs); });
  const double modulus = single.lattice().youngs_modulus(true, thickness); // 420 GPa

  fem::Bar fe_single(fem2d_twin("single", 2 * length, false, modulus));
  fe_single.set_pulse(0, pulse());
  const unsigned gf = fe_single.add_gauge("g", length + gauge);
  fe_single.set_time_step(fe_single.stable_time_step());
  fe_single.initialize();
  const auto fem_single = record([&] { fe_single.step(); }, [&] { return fe_single.time(); },
                                 [&] { return fe_single.gauge_strain(gf); });

  // two bars end to end, the same contact stiffness a row in both models
  dem::ParticleBar first(particle_bar("first", length, true)), second(particle_bar("second", length, false));
  with_pulse(first);
  dem::ParticleBarContact contact(first, second, 210e9);
  const unsigned gp = second.add_gauge("g", gauge, 0.0, 1.5e-3);
  contact.set_time_step(contact.stable_time_step());
  contact.initialize();
  const auto particle_pair = record([&] { contact.step(); }, [&] { return second.time(); },
                                    [&] { return second.gauge_strain(gp); });

  fem::Bar fe_first(fem2d_twin("first", length, true, modulus)), fe_second(fem2d_twin("second", length, false, modulus));
  fe_first.set_pulse(0, pulse());
  const double k = 210e9 * thickness * first.rows();
  fem::StrikerImpact fe_contact(fe_first, fe_second, 0.0, k);
  const unsigned gq = fe_second.add_gauge("g", gauge);
  fe_contact.set_time_step(0.9 * fe_contact.critical_time_step());
  fe_contact.initialize();
  const auto fem_pair = record([&] { fe_contact.step(); }, [&] { return fe_second.time(); },
                               [&] { return fe_second.gauge_strain(gq); });

  const double without = relative_l2(particle_single, fem_single), with = relative_l2(particle_pair, fem_pair);
  std::cout << "particle bars against their fem2d twin at the gauge: " << without << " in one bar, " << with
            << " through the contact; the contact against no contact: particles "
            << relative_l2(particle_pair, particle_single) << ", fem2d " << relative_l2(fem_pair, fem_single)
            << std::endl;
  // measured: 2.3e-3 in one bar (the scheme's and the meshes' errors), 3.2e-3
  // through the contact, which itself changes the signal by 3.5e-3 (the
  // contact's compliance): the two contacts agree to a third of that
  EXPECT_LT(without, 5e-3);
  EXPECT_LT(with, 2 * without);
  EXPECT_GT(relative_l2(particle_pair, particle_single), 1e-3); // the contact is there
}
