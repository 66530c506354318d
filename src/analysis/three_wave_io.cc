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
                "The incident front at gauge A is where |strain| first exceeds this fraction of the incident "
                "peak (or five standard deviations of the pre-trigger noise, if larger), stepped back to the "
                "last quiet sample.");
    prm.declare("Equilibrium tolerance", "0.05", Double(1e-6, 1),
                "Limit on |eta| = |2 (P1 - P2) / (P1 + P2)| and on |xi| = |eta| / 4 for the equilibrium "
                "windows (the paper uses 5 %).");
  }

  void ThreeWaveParameters::parse(const core::ParameterSet &prm, ThreeWaveSetup &setup)
  {
    auto section = prm.subsection("Three-wave analysis");
    setup.start_fraction = prm.get_double("Start fraction");
    setup.equilibrium_tolerance = prm.get_double("Equilibrium tolerance");
  }

  void write_three_wave(const ThreeWaveResult &r, io::ResultsFile &results, io::Summary &summary)
  {
    auto &series = results.create_series("three_wave", {{"time", "s"},
                                                        {"incident_strain", "1"},
                                                        {"reflected_strain", "1"},
                                                        {"transmitted_strain", "1"},
                                                        {"force_incident_face", "N"},
                                                        {"force_transmitted_face", "N"},
                                                        {"tensile_stress", "Pa"},
                                                        {"eta", "1"},
                                                        {"xi", "1"}});
    for (std::size_t i = 0; i < r.time.size(); ++i)
      series.append({r.time[i], r.incident[i], r.reflected[i], r.transmitted[i], r.force_incident_face[i],
                     r.force_transmitted_face[i], r.tensile_stress[i], r.eta[i], r.xi[i]});
    summary.set("dynamic_tensile_strength_Pa", r.dynamic_tensile_strength);
    summary.set("time_of_peak_s", r.time_of_peak);
    summary.set("stress_rate_Pa_per_s", r.stress_rate_fit);
    summary.set("three_wave.stress_rate_secant_Pa_per_s", r.stress_rate_secant);
    summary.set("strain_rate_per_s", r.strain_rate);
    summary.set("equilibrium_window_s", std::vector<double>{r.eta_window_start, r.eta_window_end});
    summary.set("equilibrium_window_xi_s", std::vector<double>{r.xi_window_start, r.xi_window_end});
    summary.set("three_wave.equilibrium_window_length_s", r.eta_window_end - r.eta_window_start);
    summary.set("three_wave.equilibrium_window_contains_peak",
                r.time_of_peak >= r.eta_window_start && r.time_of_peak <= r.eta_window_end);
    summary.set("three_wave.incident_front_at_gauge_A_s", r.gauge_a_front_time);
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
