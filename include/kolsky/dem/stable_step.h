#pragma once

// The stable time step of the explicit DEM (doc/model.md 2.4): the least
// over particles of sqrt(m / sum(k_n + k_s)) and sqrt(I / sum k_rot), and
// the particle and contact class that set it.

#include <kolsky/dem/contacts.h>
#include <kolsky/dem/particles.h>
#include <kolsky/dem/walls.h>

#include <cstddef>
#include <limits>
#include <string>

namespace kolsky::dem
{
  struct StepLimit
  {
    double dt = std::numeric_limits<double>::infinity(); ///< without the safety factor [s]
    std::size_t particle = 0;
    bool rotational      = false;
    int limiting_class   = -1; ///< -1: a wall (wall_id), else the contact class
    std::size_t wall_id  = 0;
  };

  /// Everything the limit is computed over.
  struct StepLimitInput
  {
    const Particles &particles;
    const Contacts &contacts;
    const ClassCoefficients *coefficients;
    std::size_t classes;
    const Walls &walls;
    double thickness;
    double beta;
  };

  /// The limit over all listed contacts (the linear part of each, for it may
  /// touch within the skin), intact bonds and wall candidates.
  StepLimit stable_step_limit(const StepLimitInput &in);

  /// A sentence naming the particle and the contact class (IG, TG mineral,
  /// wall) that limit the step; `class_names[k]` names class k.
  std::string describe_step_limit(const StepLimit &limit, const StepLimitInput &in,
                                  const std::vector<std::string> &class_names);
} // namespace kolsky::dem
