#pragma once

#include <kolsky/analysis/specimen_gauges.h>
#include <kolsky/analysis/three_wave.h>
#include <kolsky/core/parameters.h>
#include <kolsky/io/results_file.h>
#include <kolsky/io/summary.h>

namespace kolsky::analysis
{
  /// The subsection "Three-wave analysis": pulse-front detection and the
  /// equilibrium tolerance, shared by the SHPB scene and analyze-shpb.
  struct ThreeWaveParameters
  {
    static void declare(core::ParameterSet &prm);
    /// Reads into the detection and tolerance fields of setup.
    static void parse(const core::ParameterSet &prm, ThreeWaveSetup &setup);
  };

  /// Writes the series /series/three_wave and the summary keys
  /// (dynamic_tensile_strength_Pa, time_of_peak_s, stress_rate_Pa_per_s and
  /// strain_rate_per_s from the 10-90 % fit, stress_rate_secant_Pa_per_s and
  /// strain_rate_secant_per_s as the paper's eqs. 4-5 define them,
  /// equilibrium_window_s and equilibrium_window_xi_s around the peak, null
  /// when the faces disagree there, the longest windows under three_wave,
  /// ...). Times in the series and the summary are counted from the incident
  /// front's arrival at the specimen face.
  void write_three_wave(const ThreeWaveResult &result, io::ResultsFile &results, io::Summary &summary);

  /// The subsection "Specimen gauge rupture", shared by the SHPB scene and
  /// analyze-shpb: how a gauge on the disc is judged ruptured.
  struct GaugeRuptureParameters
  {
    static void declare(core::ParameterSet &prm);
    static GaugeRuptureSettings parse(const core::ParameterSet &prm);
  };

  /// The specimen gauges SG1, SG2, ... at x = positions on the loading axis,
  /// their strains across the axis sampled at `time` (counted from the
  /// incident front's arrival) and the disc's tensile stress at those times.
  /// Writes each gauge's rupture (specimen_gauges.SGk.rupture_time_s, its
  /// compliance and fit), crack_initiation_time_s (SG1's rupture) and the
  /// crack velocities crack_velocity_m_per_s (SG1 -> SG2) and
  /// crack_velocity_sg1_sg3_m_per_s; returns the rupture times (NaN when
  /// not found).
  std::vector<double> write_specimen_gauge_ruptures(io::Summary &summary, const std::vector<double> &positions,
                                                    const std::vector<double> &time,
                                                    const std::vector<std::vector<double>> &strain,
                                                    const std::vector<double> &stress,
                                                    const GaugeRuptureSettings &settings);
} // namespace kolsky::analysis
