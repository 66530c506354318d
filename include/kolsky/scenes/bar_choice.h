#pragma once

#include <kolsky/core/parameters.h>
#include <kolsky/fem/bar_input.h>
#if KOLSKY_HAVE_PARTICLE_BARS
#  include <kolsky/dem/particle_bar.h>
#endif

#include <string>

namespace kolsky::scenes
{
  /// A bar subsection whose `Model` is one of the FE bars (fem::BarInput) or
  /// `particles`, the paper's bar of bonded disks (dem::ParticleBar,
  /// doc/model.md 3.2). Both read the subsection's Length, Diameter (the
  /// strip's width for particles), Thickness, Far end, Loaded end absorbs
  /// after pulse and Safety factor; the particle entries sit beside the FE
  /// ones and are read only for `particles`. A build without the dem module
  /// offers the FE models only.
  struct BarChoice
  {
    bool particles = false;
    fem::BarSettings fe;               ///< the FE bar (when !particles)
#if KOLSKY_HAVE_PARTICLE_BARS
    dem::ParticleBarSettings particle; ///< the particle bar (when particles)
#endif
    double gauge_radius = 2.5e-3;      ///< m, the measurement circles of a particle bar

    double length() const;   ///< m, as the subsection sets it
    double diameter() const; ///< m (a particle bar's strip width)

    static void declare(core::ParameterSet &prm, const std::string &subsection, const fem::BarSettings &defaults,
                        const fem::BarInput::Options &options);
    static BarChoice parse(const core::ParameterSet &prm, const std::string &subsection, const std::string &name,
                           const fem::BarInput::Options &options);
  };
} // namespace kolsky::scenes
