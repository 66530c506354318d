#pragma once

#include <kolsky/analysis/rate_study.h>
#include <kolsky/scenes/sweep.h>

#include <ostream>
#include <string>
#include <vector>

namespace kolsky::io
{
  class ResultsFile;
}

namespace kolsky::scenes
{
  /// The figures of the static runs a sweep's `Rate fits` names: a run
  /// folder's summary.json, or every finished case of a sweep folder. A
  /// folder that holds neither is reported on `warnings` and skipped, so
  /// that a sweep run before its static test still writes its table.
  std::vector<analysis::RunFigures> read_static_results(const SweepRateFits &fits, std::ostream &warnings);

  /// fits.json: the keys read, the static figures and every fit with its
  /// points, parameters, standard errors, caveat and sampled curve.
  std::string rate_study_json(const analysis::RateStudy &study, const SweepRateFits &fits);

  /// The same under /fits of sweep.h5: /fits/<name>/{x, y, curve_x, curve_y,
  /// parameters/<p>, standard_errors/<p>, law, caveat}, /fits/static/<key>.
  void write_rate_study(io::ResultsFile &file, const analysis::RateStudy &study);
} // namespace kolsky::scenes
