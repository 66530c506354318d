#pragma once

// The five points that divide a dynamic Brazilian test's fracture into the
// paper's stages (its Fig. 13: A crack initiation, B propagation, C
// coalescence, D branching, E crushing), located by a documented rule on
// the crack-rate curve and on the specimen's stress curve (doc/model.md 4).

#include <cmath>
#include <string>
#include <vector>

namespace kolsky::analysis
{
  struct FailureStageRule
  {
    /// A: when the cumulative crack count reaches this share of its final
    /// value (a single early crack at a contact does not mark it).
    double initiation_share = 0.01;
    /// B: when the crack rate first reaches this share of its peak.
    double eruption_share = 0.2;
    /// D: when, after its peak, the crack rate first falls below this share
    /// of its peak.
    double calm_share = 0.5;
    /// E: when, after its peak, the stress first falls below this share of
    /// its peak.
    double release_share = 0.1;
    /// The crack rate is the count in a centred window of this width over
    /// the width [s].
    double rate_window = 2e-6;
  };

  struct FailureStages
  {
    /// The points A-E [s]; NaN where the curves hold no such point.
    double initiation = NAN, propagation = NAN, coalescence = NAN, branching = NAN, crushing = NAN;
    double peak_crack_rate = NAN; ///< [1/s]
    double peak_stress = NAN;     ///< [Pa]
    double peak_stress_time = NAN;
    /// The crack rate the points A-D were read from: its clock, a quarter
    /// window apart from one window before the first crack to one after the
    /// last [s], and the rate there [1/s] (empty without cracks).
    std::vector<double> rate_time, rate;
    /// Empty when every point was found; otherwise which were not, and why.
    std::string missing;
  };

  /// The stages of a run from its crack times [s] (in any order) and its
  /// stress history (ascending times [s], stress [Pa], tension positive).
  FailureStages find_failure_stages(const std::vector<double> &crack_times, const std::vector<double> &stress_time,
                                    const std::vector<double> &stress, const FailureStageRule &rule = {});

  /// The crack rate [1/s] at `times`: cracks in [t - w/2, t + w/2) over w.
  std::vector<double> crack_rate(const std::vector<double> &sorted_crack_times, const std::vector<double> &times,
                                 double window);
} // namespace kolsky::analysis
