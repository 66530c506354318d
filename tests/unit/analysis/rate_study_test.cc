#include <kolsky/analysis/fits.h>
#include <kolsky/analysis/rate_study.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace kolsky::analysis;

namespace
{
  const RateFit &fit_named(const RateStudy &study, const std::string &name)
  {
    for (const auto &f : study.fits)
      if (f.name == name)
        return f;
    throw std::runtime_error("no fit " + name);
  }

  double parameter(const RateFit &f, const std::string &name)
  {
    for (const auto &[k, v] : f.parameters)
      if (k == name)
        return v;
    return NAN;
  }
} // namespace

TEST(RateStudy, RecoversThePaperLawsFromRunsMadeByThem)
{
  // runs whose figures follow the paper's laws exactly: the study returns
  // the laws' parameters, and the static runs' mean is the DIF's divisor
  const double static_strength = 13.3e6;
  const DifFit dif{5.0, 0.78};
  const FragmentSizeFit d50{1 / 104.4e-9, 2.0e6, 1.4};
  std::vector<RunFigures> dynamic, statics;
  for (const double s : {0.99, 1.01}) // two seeds about the mean
    statics.push_back({{"static_tensile_strength_Pa", static_strength * s}, {"fragments.d50_m3", d50.evaluate(0)}});
  for (const double rate : {5.7, 9.0, 12.5, 24.3, 41.0})
    dynamic.push_back({{"strain_rate_secant_per_s", rate},
                       {"dynamic_tensile_strength_Pa", static_strength * dif.evaluate(rate)},
                       {"fragments.d50_m3", d50.evaluate(rate)},
                       {"cracks.tg_tension_share", 0.1 + 0.1 * std::log(rate)},
                       {"energy.kinetic_J", 3.0 * rate},
                       {"specimen.thickness_m", 0.015}});
  const RateStudy study = fit_rate_study(dynamic, statics);
  const RateFit &d = fit_named(study, "dif");
  ASSERT_TRUE(d.fitted) << d.caveat;
  EXPECT_NEAR(parameter(d, "rate0_per_s"), 5.0, 1e-5);
  EXPECT_NEAR(parameter(d, "alpha"), 0.78, 1e-6);
  ASSERT_EQ(d.curve_x.size(), d.curve_y.size());
  EXPECT_NEAR(d.curve_x.front(), 5.7, 1e-12);
  EXPECT_NEAR(d.curve_y.back(), dif.evaluate(41.0), 1e-6);
  const RateFit &f = fit_named(study, "d50");
  ASSERT_TRUE(f.fitted) << f.caveat;
  EXPECT_EQ(f.x.size(), 7u); // the two static runs enter at rate 0
  EXPECT_NEAR(parameter(f, "a_per_m3"), d50.a, 1e-4 * d50.a);
  EXPECT_NEAR(parameter(f, "c"), d50.c, 1e-3 * d50.c);
  const RateFit &tg = fit_named(study, "share_tg_tension");
  ASSERT_TRUE(tg.fitted);
  EXPECT_NEAR(parameter(tg, "slope"), 0.1, 1e-12);
  // energies per unit thickness
  const RateFit &k = fit_named(study, "kinetic_energy");
  EXPECT_EQ(k.y_unit, "J/m");
  EXPECT_NEAR(k.y.front(), 3.0 * 5.7 / 0.015, 1e-9);
  // the static figures: mean and spread over the seeds
  bool found = false;
  for (const auto &s : study.statics)
    if (s.key == "static_tensile_strength_Pa")
      {
        found = true;
        EXPECT_EQ(s.runs, 2u);
        EXPECT_NEAR(s.mean, static_strength, 1e-6);
        EXPECT_NEAR(s.standard_deviation, 0.02 * static_strength / std::sqrt(2.0), 1e-3);
      }
  EXPECT_TRUE(found);
}

TEST(RateStudy, SaysWhatItCannotFit)
{
  // no static runs: no DIF; one dynamic rate: no trend; a key no run has:
  // no points
  std::vector<RunFigures> dynamic(3, RunFigures{{"strain_rate_secant_per_s", 9.0},
                                                {"dynamic_tensile_strength_Pa", 20e6},
                                                {"cracks.ig_tension_share", 0.5}});
  dynamic[1]["cracks.ig_tension_share"] = NAN; // a run without the figure is left out of that fit
  const RateStudy study = fit_rate_study(dynamic, {});
  const RateFit &d = fit_named(study, "dif");
  EXPECT_FALSE(d.fitted);
  EXPECT_NE(d.caveat.find("no static strength"), std::string::npos) << d.caveat;
  const RateFit &ig = fit_named(study, "share_ig_tension");
  EXPECT_EQ(ig.x.size(), 2u);
  EXPECT_FALSE(ig.caveat.empty());
  const RateFit &b = fit_named(study, "weibull_b");
  EXPECT_FALSE(b.fitted);
  EXPECT_TRUE(b.x.empty());
  EXPECT_NE(b.caveat.find("at least"), std::string::npos) << b.caveat;
}
