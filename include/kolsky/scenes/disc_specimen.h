#pragma once

// What the scenes that load a grain-based disc (grains::DiscSpecimen) share:
// the crack, damage and fragment report, the energy account and the gauges'
// elastic fit. The SHPB scene loads the disc with bars, the Brazilian scene
// with platens; both along x.

#include <kolsky/analysis/crack_pattern.h>
#include <kolsky/analysis/disc_elasticity.h>
#include <kolsky/dem/model.h>
#include <kolsky/grains/disc_specimen.h>
#include <kolsky/scenes/dem_guards.h>
#include <kolsky/scenes/scene.h>
#include <kolsky/scenes/specimen.h>

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace kolsky::scenes
{
  /// Subsection "Crack pattern": the zones that tell splitting from crushing.
  struct CrackPatternSettings
  {
    double contact_zone_depth = 0.1;    ///< fraction of D under each loaded face
    double axial_band_half_width = 0.1; ///< fraction of D
    unsigned macro_crack_band = 1;      ///< bond hops, see analysis::measure_macro_crack

    static void declare(core::ParameterSet &prm);
    void parse(const core::ParameterSet &prm);
  };

  struct CrackReport
  {
    std::vector<double> times;   ///< crack times on the scene's clock (DEM time + time_offset) [s]
    std::vector<double> tension_orientation_histogram; ///< tensile cracks per 10 deg from the loading axis
    double splitting_initiation_time = std::numeric_limits<double>::infinity(); ///< same clock [s]
    analysis::MacroCrack macro_crack; ///< times on the same clock; members index the model's crack log
  };

  /// The crack log (to run.h5), the shares by class and mode, the
  /// orientation histogram, the splitting measures, the damage curve from
  /// 0 to `damage_span` at `damage_interval` with its Weibull fit, and the
  /// fragments of the intact bonds, into the summary. Crack times are
  /// reported as DEM time + `time_offset`.
  CrackReport report_cracks_and_fragments(RunContext &ctx, const dem::Model &model, const grains::DiscSpecimen &disc,
                                          const CrackPatternSettings &settings, double time_offset,
                                          double damage_span, double damage_interval);

  /// The energy account at the end of a run into the summary ("energy.").
  void report_energies(io::Summary &summary, const dem::Energies &energies);

  /// How the gauges on the loading axis see the load: gauge g's mean stress
  /// is sigma_yy = p sigma, sigma_xx = -q sigma, where sigma = stress_per_force_sum
  /// (F_a + F_b) is the stress the scene reports, F_a and F_b the loaded faces'
  /// forces.
  struct GaugeStressState
  {
    std::string solution;            ///< the static solution, named in the summary
    double stress_per_force_sum = 0; ///< [1/m^2]
    std::vector<std::optional<std::array<double, 2>>> ratios; ///< {p, q} of each gauge; none where it does not hold
  };

  /// A disc's: sigma = 2 P / (pi D t) with P the faces' mean force, {p, q}
  /// from the point-load solution for a plain disc and Hondros' pressure over
  /// the loading angle for a flattened one (flattening_deg > 0); gauges
  /// within 0.45 D of a face are left out.
  GaugeStressState disc_gauge_stress(const std::vector<double> &gauge_x, double gauge_radius, double diameter,
                                     double thickness, double flattening_deg);

  /// E and nu from each gauge: the samples in `window` of the faces' forces
  /// (force_a, force_b) and the gauges' strains fitted to the stress state
  /// (analysis::fit_disc_elasticity). Writes specimen_gauges.SGk.* and, for
  /// SG1, specimen.elastic_modulus_Pa, specimen.poisson_ratio and
  /// specimen.elastic_fit_solution; returns SG1's fit.
  analysis::DiscElasticity report_gauge_elasticity(io::Summary &summary, const GaugeStressState &state,
                                                   const std::vector<std::size_t> &window,
                                                   const std::vector<double> &force_a,
                                                   const std::vector<double> &force_b,
                                                   const std::vector<std::vector<double>> &eps_xx,
                                                   const std::vector<std::vector<double>> &eps_yy);
} // namespace kolsky::scenes
