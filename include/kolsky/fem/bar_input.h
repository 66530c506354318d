#pragma once

#include <kolsky/core/parameters.h>
#include <kolsky/fem/bar.h>
#include <kolsky/fem/pulse.h>

#include <memory>
#include <string>

namespace kolsky::fem
{
  /// A bar's subsection of a parameter file ("Bar", "Incident bar",
  /// "Transmitted bar"): model, section, material, mesh, dashpots. A scene
  /// that couples the bar to a specimen sets the strip thickness and the end
  /// conditions itself and declares without them.
  struct BarInput
  {
    struct Options
    {
      bool thickness = true;      ///< declare "Thickness" (else the scene sets it)
      bool end_conditions = true; ///< declare "Far end" and "Loaded end absorbs after pulse"
      /// Further choices of "Model" that the caller builds itself ("a|b"), and
      /// their help; parse() is then for the FE models only.
      std::string other_models;
      std::string other_models_help;
    };
    static void declare(core::ParameterSet &prm, const std::string &subsection, const BarSettings &defaults,
                        const Options &options);
    static BarSettings parse(const core::ParameterSet &prm, const std::string &subsection, const std::string &name,
                             const Options &options);
  };

  /// The subsection "Pulse": the stress history at the free end of a bar
  /// (compression positive), or a striker bar.
  struct PulseInput
  {
    std::string shape;
    std::shared_ptr<const Pulse> pulse; ///< null for a striker
    double striker_length = 0.3;        ///< m
    double striker_velocity = 10.0;     ///< m/s
    double contact_stiffness = 0.0;     ///< N/m, 0: E A / h
    bool striker() const { return shape == "striker"; }

    static void declare(core::ParameterSet &prm);
    static PulseInput parse(const core::ParameterSet &prm);
  };
} // namespace kolsky::fem
