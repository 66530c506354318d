#include <kolsky/analysis/fits.h>
#include <kolsky/analysis/rate_study.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kolsky::analysis
{
  namespace
  {
    bool has(const RunFigures &run, const std::string &key)
    {
      const auto it = run.find(key);
      return it != run.end() && std::isfinite(it->second);
    }

    /// rates log-spaced over the fitted points' positive range
    std::vector<double> curve_rates(const std::vector<double> &x)
    {
      double lo = INFINITY, hi = 0;
      for (const double r : x)
        if (r > 0)
          lo = std::min(lo, r), hi = std::max(hi, r);
      std::vector<double> out;
      if (!(hi > 0))
        return out;
      const unsigned n = 64;
      for (unsigned i = 0; i < n; ++i)
        out.push_back(lo == hi ? lo : lo * std::pow(hi / lo, double(i) / (n - 1)));
      return out;
    }

    template <typename Fit>
    void sample(RateFit &out, const Fit &fit)
    {
      out.curve_x = curve_rates(out.x);
      for (const double r : out.curve_x)
        out.curve_y.push_back(fit.evaluate(r));
    }

    /// Fits the points `out` holds with `fit_points`, or says why not.
    template <typename F>
    void fit_or_say_why(RateFit &out, F &&fit_points)
    {
      try
        {
          fit_points();
          out.fitted = true;
        }
      catch (const std::invalid_argument &e)
        {
          out.fitted = false;
          out.caveat = e.what();
        }
    }

    RateFit trend(const std::string &name, const std::string &key, const std::string &unit,
                  const std::vector<RunFigures> &dynamic, const std::string &rate_key, double scale = 1,
                  const std::string &scale_key = "")
    {
      RateFit out;
      out.name = name;
      out.law = "y = intercept + slope ln(rate / (1 /s))";
      out.y_key = scale_key.empty() ? key : key + " / " + scale_key;
      out.y_unit = unit;
      for (const auto &run : dynamic)
        if (has(run, rate_key) && has(run, key) && (scale_key.empty() || has(run, scale_key)))
          {
            out.x.push_back(run.at(rate_key));
            out.y.push_back(run.at(key) * scale / (scale_key.empty() ? 1.0 : run.at(scale_key)));
          }
      fit_or_say_why(out, [&] {
        const LogTrendFit fit = fit_log_trend(out.x, out.y);
        out.parameters = {{"intercept", fit.intercept}, {"slope", fit.slope}};
        out.standard_errors = {{"intercept", fit.intercept_error}, {"slope", fit.slope_error}};
        out.caveat = fit.quality.caveat;
        sample(out, fit);
      });
      return out;
    }
  } // namespace

  RateStudy fit_rate_study(const std::vector<RunFigures> &dynamic, const std::vector<RunFigures> &statics,
                           const RateStudyKeys &keys)
  {
    RateStudy study;
    auto static_figure = [&](const std::string &key) {
      StaticFigure f;
      f.key = key;
      std::vector<double> v;
      for (const auto &run : statics)
        if (has(run, key))
          v.push_back(run.at(key));
      f.runs = v.size();
      if (v.empty())
        return f;
      for (const double x : v)
        f.mean += x / double(v.size());
      for (const double x : v)
        f.standard_deviation += (x - f.mean) * (x - f.mean);
      f.standard_deviation = v.size() > 1 ? std::sqrt(f.standard_deviation / double(v.size() - 1)) : NAN;
      study.statics.push_back(f);
      return f;
    };
    const char *d50_key = "fragments.d50_m3";
    const StaticFigure strength = static_figure(keys.static_strength);
    for (const char *key : {"fragments.d50_m3", "cracks.ig_tension_share", "cracks.ig_shear_share",
                            "cracks.tg_tension_share", "cracks.tg_shear_share", "damage.weibull_a_s",
                            "damage.weibull_b"})
      static_figure(key);

    {
      RateFit dif;
      dif.name = "dif";
      dif.law = "DIF = 1 + (rate / rate0)^alpha";
      dif.y_key = keys.dynamic_strength + " / mean " + keys.static_strength;
      dif.y_unit = "1";
      if (strength.runs == 0 || !(strength.mean > 0))
        dif.caveat = "DIF law fit: no static strength (" + keys.static_strength +
                     ") among the static runs; name the static test's results";
      else
        {
          for (const auto &run : dynamic)
            if (has(run, keys.strain_rate) && has(run, keys.dynamic_strength))
              {
                dif.x.push_back(run.at(keys.strain_rate));
                dif.y.push_back(run.at(keys.dynamic_strength) / strength.mean);
              }
          fit_or_say_why(dif, [&] {
            const DifFit fit = fit_dif_law(dif.x, dif.y);
            dif.parameters = {{"rate0_per_s", fit.reference_rate}, {"alpha", fit.alpha}};
            dif.standard_errors = {{"rate0_per_s", fit.reference_rate_error}, {"alpha", fit.alpha_error}};
            dif.caveat = fit.quality.caveat;
            sample(dif, fit);
          });
        }
      study.fits.push_back(dif);
    }
    {
      RateFit d50;
      d50.name = "d50";
      d50.law = "d50 = 1 / (a + b rate^c)";
      d50.y_key = d50_key;
      d50.y_unit = "m^3";
      for (const auto &run : statics)
        if (has(run, d50_key))
          d50.x.push_back(0.0), d50.y.push_back(run.at(d50_key));
      for (const auto &run : dynamic)
        if (has(run, keys.strain_rate) && has(run, d50_key))
          d50.x.push_back(run.at(keys.strain_rate)), d50.y.push_back(run.at(d50_key));
      fit_or_say_why(d50, [&] {
        const FragmentSizeFit fit = fit_fragment_size_law(d50.x, d50.y);
        d50.parameters = {{"a_per_m3", fit.a}, {"b_per_m3", fit.b}, {"c", fit.c}};
        d50.standard_errors = {{"a_per_m3", fit.a_error}, {"b_per_m3", fit.b_error}, {"c", fit.c_error}};
        d50.caveat = fit.quality.caveat;
        sample(d50, fit);
      });
      study.fits.push_back(d50);
    }
    const std::string &rate = keys.strain_rate;
    study.fits.push_back(trend("weibull_a", "damage.weibull_a_s", "s", dynamic, rate));
    study.fits.push_back(trend("weibull_b", "damage.weibull_b", "1", dynamic, rate));
    study.fits.push_back(trend("share_ig_tension", "cracks.ig_tension_share", "1", dynamic, rate));
    study.fits.push_back(trend("share_ig_shear", "cracks.ig_shear_share", "1", dynamic, rate));
    study.fits.push_back(trend("share_tg_tension", "cracks.tg_tension_share", "1", dynamic, rate));
    study.fits.push_back(trend("share_tg_shear", "cracks.tg_shear_share", "1", dynamic, rate));
    // energies per unit thickness, comparable with a 2D model of unit thickness
    const bool per_metre = std::all_of(dynamic.begin(), dynamic.end(),
                                       [](const RunFigures &r) { return has(r, "specimen.thickness_m"); });
    const std::string thickness = per_metre ? "specimen.thickness_m" : "";
    const std::string energy_unit = per_metre ? "J/m" : "J";
    study.fits.push_back(trend("kinetic_energy", "energy.kinetic_J", energy_unit, dynamic, rate, 1, thickness));
    study.fits.push_back(trend("slip_energy", "energy.slip_work_J", energy_unit, dynamic, rate, 1, thickness));
    return study;
  }
} // namespace kolsky::analysis
