#include <kolsky/analysis/three_wave_io.h>

#include <algorithm>
#include <cmath>

namespace kolsky::analysis
{
  using dealii::Patterns::Double;

  void ThreeWaveParameters::declare(core::ParameterSet &prm)
  {
    auto section = prm.subsection("Three-wave analysis");
    prm.declare("Start fraction", "0.005", Double(1e-9, 0.5),
                "The incident front at gauge A is where |strain - baseline| first exceeds this fraction of the "
                "incident peak (or Noise multiple deviations of the pre-trigger noise, if larger) for Front hold "
                "samples in a row, stepped back to the last sample within two deviations of the baseline.");
    prm.declare("Noise multiple", "5", Double(1, 100),
                "Deviations of the pre-trigger noise (of the whole record's, robustly, when the pre-trigger holds "
                "fewer than 16 samples) that a front must exceed.");
    prm.declare("Front hold", "5", dealii::Patterns::Integer(1, 1000),
                "Samples in a row that a front must stay above its threshold: a noise spike is shorter.");
    prm.declare("Equilibrium tolerance", "0.05", Double(1e-6, 1),
                "Limit on |eta| = |2 (P1 - P2) / (P1 + P2)| and on |xi| = |eta| / 4 for the equilibrium "
                "windows (the paper uses 5 %).");
  }

  void ThreeWaveParameters::parse(const core::ParameterSet &prm, ThreeWaveSetup &setup)
  {
    auto section = prm.subsection("Three-wave analysis");
    setup.start_fraction = prm.get_double("Start fraction");
    setup.noise_multiple = prm.get_double("Noise multiple");
    setup.front_hold = unsigned(prm.get_integer("Front hold"));
    setup.equilibrium_tolerance = prm.get_double("Equilibrium tolerance");
  }

  void GaugeRuptureParameters::declare(core::ParameterSet &prm)
  {
    auto section = prm.subsection("Specimen gauge rupture");
    prm.declare("Departure", "0.25", Double(1e-3, 10),
                "A specimen gauge has ruptured when its strain across the axis first exceeds (1 + this) times its "
                "own elastic strain C sigma(t): the rise a crack opening under the gauge adds (the paper reads "
                "its rupture times off that rise).");
    prm.declare("Fit range", "0.1, 0.5", dealii::Patterns::List(Double(0, 1), 2, 2),
                "The gauge's compliance C (eps = C sigma) is fitted over the loading before the peak between these "
                "two fractions of the peak stress.");
    prm.declare("Search from", "0.2", Double(0, 0.99),
                "Rupture is looked for while sigma is at least this fraction of the peak, from the rise until the "
                "disc unloads past the peak (below it the elastic strain is small and its noise a large part of it, "
                "and an unloaded disc rings).");
  }

  GaugeRuptureSettings GaugeRuptureParameters::parse(const core::ParameterSet &prm)
  {
    auto section = prm.subsection("Specimen gauge rupture");
    GaugeRuptureSettings s;
    s.departure = prm.get_double("Departure");
    const auto range = prm.get_double_list("Fit range");
    prm.require(range[0] < range[1], "Fit range", "expected two fractions of the peak in increasing order, e.g. 0.1, 0.5");
    s.fit_low = range[0];
    s.fit_high = range[1];
    s.search_from = prm.get_double("Search from");
    return s;
  }

  std::vector<double> write_specimen_gauge_ruptures(io::Summary &S, const std::vector<double> &positions,
                                                    const std::vector<double> &time,
                                                    const std::vector<std::vector<double>> &strain,
                                                    const std::vector<double> &stress,
                                                    const GaugeRuptureSettings &settings)
  {
    std::vector<double> rupture(positions.size(), std::nan(""));
    for (std::size_t g = 0; g < positions.size() && g < strain.size(); ++g)
      {
        const std::string key = "specimen_gauges.SG" + std::to_string(g + 1) + ".";
        const auto r = gauge_rupture(time, strain[g], stress, settings);
        S.set(key + "position_m", positions[g]);
        S.set(key + "rupture_fit_samples", r.fit_samples);
        if (r.compliance != 0)
          {
            S.set(key + "compliance_per_Pa", r.compliance);
            S.set(key + "compliance_fit_relative_rms", r.fit_relative_rms);
          }
        if (r.found)
          rupture[g] = r.time;
        else
          S.set(key + "rupture", "not found: " + r.why_not);
        S.set(key + "rupture_time_s", rupture[g]);
      }
    if (!rupture.empty())
      S.set("crack_initiation_time_s", rupture[0]);
    const std::pair<const char *, const char *> keys[] = {{"crack_velocity_m_per_s", "crack_velocity_note"},
                                                          {"crack_velocity_sg1_sg3_m_per_s", "crack_velocity_sg1_sg3_note"}};
    for (std::size_t g = 1; g < rupture.size() && g < 3; ++g)
      {
        const double v = crack_velocity(positions[g] - positions[0], rupture[0], rupture[g]);
        S.set(keys[g - 1].first, v);
        if (std::isnan(v) && std::isfinite(rupture[0]) && std::isfinite(rupture[g]))
          S.set(keys[g - 1].second, "SG" + std::to_string(g + 1) + " ruptured before SG1 (or with it): the crack did "
                                    "not run from SG1 to SG" + std::to_string(g + 1));
      }
    return rupture;
  }

  namespace
  {
    const char *form[3] = {"1wave", "2wave", "3wave"};

    /// A cylinder's stress, strain and rates by the three forms, and where
    /// each comes from.
    void write_compression(const ThreeWaveResult &r, io::Summary &S)
    {
      const auto &c = r.compression;
      S.set("peak_stress_Pa", c.peak_stress[2]);
      S.set("peak_stress_source", "3-wave: (P1 + P2) / (2 A_s), A_s = pi d^2 / 4, compression positive");
      S.set("time_of_peak_s", r.time_of_peak);
      S.set("strain_rate_per_s", c.mean_strain_rate[2]);
      S.set("strain_rate_source", "3-wave: (c_A (eps_r - eps_i) + c_B eps_t) / L, the mean over " + c.rate_window);
      S.set("strain_rate_window_s", std::vector<double>{c.rate_window_start, c.rate_window_end});
      S.set("plateau_stress_Pa", c.plateau_stress[2]);
      S.set("plateau_stress_source", "3-wave stress, the mean over the strain rate's window (strain_rate_window_s): "
                                     "a flowing specimen's flow stress, which the noise does not raise as it "
                                     "raises the peak");
      S.set("strain_at_peak_stress", c.strain_at_peak[2]);
      S.set("final_strain", c.final_strain[2]);
      S.set("strain_source", "the time integral of the strain rate from the front's arrival at the face "
                             "(engineering strain, compression positive)");
      S.set("elastic_modulus_fit_Pa", c.modulus_fit);
      S.set("elastic_modulus_source", "slope of the 3-wave stress over strain while it loads from 10 % to 50 % of "
                                      "its peak (in a Kolsky bar, a lower bound of the modulus)");
      for (int k = 0; k < 2; ++k)
        {
          const std::string key = std::string("three_wave.") + form[k] + ".";
          S.set(key + "peak_stress_Pa", c.peak_stress[k]);
          S.set(key + "strain_rate_per_s", c.mean_strain_rate[k]);
          S.set(key + "plateau_stress_Pa", c.plateau_stress[k]);
          S.set(key + "strain_at_peak_stress", c.strain_at_peak[k]);
          S.set(key + "final_strain", c.final_strain[k]);
        }
      S.set("three_wave.1wave.source", "stress P2 / A_s (transmitted wave); rate 2 c_A eps_r / L (reflected wave, "
                                       "identical bars in equilibrium)");
      S.set("three_wave.2wave.source", "stress P1 / A_s (incident and reflected waves); rate with eps_r from equal "
                                       "forces, E_B A_B eps_t / (E_A A_A) - eps_i (incident and transmitted waves)");
    }
  } // namespace

  void write_three_wave(const ThreeWaveResult &r, io::ResultsFile &results, io::Summary &summary)
  {
    const bool cylinder = r.specimen == SpecimenShape::cylinder;
    std::vector<io::TimeSeries::Column> columns{{"time", "s"},
                                                {"incident_strain", "1"},
                                                {"reflected_strain", "1"},
                                                {"transmitted_strain", "1"},
                                                {"force_incident_face", "N"},
                                                {"force_transmitted_face", "N"},
                                                {cylinder ? "stress" : "tensile_stress", "Pa"},
                                                {"eta", "1"},
                                                {"xi", "1"}};
    const std::pair<const char *, const char *> quantities[] = {{"strain_rate_", "1/s"}, {"strain_", "1"},
                                                                {"stress_", "Pa"}};
    if (cylinder)
      for (const auto &[quantity, unit] : quantities)
        for (const char *f : form)
          columns.push_back({quantity + std::string(f), unit});
    auto &series = results.create_series("three_wave", columns);
    for (std::size_t i = 0; i < r.time.size(); ++i)
      {
        std::vector<double> row{r.time[i], r.incident[i], r.reflected[i], r.transmitted[i], r.force_incident_face[i],
                                r.force_transmitted_face[i], r.tensile_stress[i], r.eta[i], r.xi[i]};
        if (cylinder)
          for (const auto *v : {r.compression.strain_rate, r.compression.strain, r.compression.stress})
            for (int k = 0; k < 3; ++k)
              row.push_back(v[k][i]);
        series.append(row);
      }
    if (cylinder)
      write_compression(r, summary);
    else
      {
        summary.set("dynamic_tensile_strength_Pa", r.dynamic_tensile_strength);
        summary.set("time_of_peak_s", r.time_of_peak);
        summary.set("stress_rate_Pa_per_s", r.stress_rate_fit);
        summary.set("strain_rate_per_s", r.strain_rate);
        summary.set("stress_rate_secant_Pa_per_s", r.stress_rate_secant);
        summary.set("strain_rate_secant_per_s", r.strain_rate_secant);
        summary.set("three_wave.one_wave_peak_stress_Pa", r.one_wave_strength);
        summary.set("three_wave.one_wave_time_of_peak_s", r.one_wave_time_of_peak);
      }
    summary.set("peak_force_incident_face_N", r.peak_force_incident_face);
    summary.set("peak_force_transmitted_face_N", r.peak_force_transmitted_face);
    summary.set("peak_force_mean_N", r.peak_force_mean);
    summary.set("eta_at_peak", r.eta_at_peak);
    summary.set("three_wave.forces_source", "P1 = E_A A_A (eps_i + eps_r), P2 = E_B A_B eps_t at the faces, "
                                            "Pm = (P1 + P2) / 2, compression positive");
    summary.set("equilibrium_window_s", std::vector<double>{r.eta_window_start, r.eta_window_end});
    summary.set("equilibrium_window_xi_s", std::vector<double>{r.xi_window_start, r.xi_window_end});
    summary.set("three_wave.equilibrium_window_length_s", r.eta_window_end - r.eta_window_start);
    summary.set("three_wave.peak_in_equilibrium", std::isfinite(r.eta_window_start));
    summary.set("three_wave.peak_in_equilibrium_xi", std::isfinite(r.xi_window_start));
    summary.set("three_wave.longest_equilibrium_window_s", std::vector<double>{r.eta_longest_start, r.eta_longest_end});
    summary.set("three_wave.longest_equilibrium_window_xi_s", std::vector<double>{r.xi_longest_start, r.xi_longest_end});
    summary.set("three_wave.incident_front_at_gauge_A_s", r.gauge_a_front_time);
    summary.set("three_wave.transmitted_front_at_gauge_B_s", r.gauge_b_front_time);
    summary.set("three_wave.front_method", r.front_method);
    summary.set("three_wave.pretrigger_samples", r.pretrigger_samples);
    summary.set("three_wave.incident_baseline", r.incident_baseline);
    summary.set("three_wave.transmitted_baseline", r.transmitted_baseline);
    summary.set("three_wave.incident_noise", r.incident_noise);
    summary.set("three_wave.transmitted_noise", r.transmitted_noise);
    summary.set("three_wave.front_threshold", r.front_threshold);
    summary.set("three_wave.incident_duration_s", r.incident_duration);
    summary.set("three_wave.analysed_until_s", r.time.empty() ? 0.0 : r.time.back());
    // How much of the incident pulse comes back and goes on: energy ratios
    // of the waves (sum of squared strain times impedance).
    double e_in = 0, e_re = 0, e_tr = 0, p_in = 0, p_re = 0, p_tr = 0;
    for (std::size_t i = 0; i < r.time.size(); ++i)
      {
        e_in += r.incident[i] * r.incident[i];
        e_re += r.reflected[i] * r.reflected[i];
        e_tr += r.transmitted[i] * r.transmitted[i];
        p_in = std::max(p_in, std::abs(r.incident[i]));
        p_re = std::max(p_re, std::abs(r.reflected[i]));
        p_tr = std::max(p_tr, std::abs(r.transmitted[i]));
      }
    if (e_in > 0)
      {
        summary.set("three_wave.reflected_peak_ratio", p_re / p_in);
        summary.set("three_wave.transmitted_peak_ratio", p_tr / p_in);
        summary.set("three_wave.reflected_energy_ratio", e_re / e_in);
        summary.set("three_wave.transmitted_energy_ratio",
                    e_tr * r.transmitted_impedance / (e_in * r.incident_impedance));
      }
    // Equilibrium seen as forces: the largest |P1 - P2| over the loaded part
    // of the record (P at least half its peak), relative to the peak P.
    double peak_p = 0, mismatch = 0;
    for (std::size_t i = 0; i < r.time.size(); ++i)
      peak_p = std::max(peak_p, 0.5 * (r.force_incident_face[i] + r.force_transmitted_face[i]));
    for (std::size_t i = 0; i < r.time.size(); ++i)
      if (0.5 * (r.force_incident_face[i] + r.force_transmitted_face[i]) >= 0.5 * peak_p)
        mismatch = std::max(mismatch, std::abs(r.force_incident_face[i] - r.force_transmitted_face[i]));
    if (peak_p > 0)
      summary.set("three_wave.loaded_force_mismatch_to_peak", mismatch / peak_p);
    summary.set("three_wave.time_origin", "incident front at the specimen face");
    summary.set("three_wave.force_convention", "compression positive");
    if (!r.warning.empty())
      summary.set("three_wave.warning", r.warning);
    summary.set("three_wave.waves_overlap", r.waves_overlap);
  }
} // namespace kolsky::analysis
