#pragma once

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
  /// (dynamic_tensile_strength_Pa, time_of_peak_s, stress_rate_Pa_per_s,
  /// stress_rate_secant_Pa_per_s, strain_rate_per_s, equilibrium_window_s,
  /// equilibrium_window_xi_s, ...). Times in the series and the summary are
  /// counted from the incident front's arrival at the specimen face.
  void write_three_wave(const ThreeWaveResult &result, io::ResultsFile &results, io::Summary &summary);
} // namespace kolsky::analysis
