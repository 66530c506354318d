#pragma once

// The parameter-file entries of one contact class (doc/model.md 2.3: the
// linear part, the parallel bond and its strengths) and of the bond law that
// every class shares, declared and parsed once for every scene that reads
// them (the lattice's one class, the grain-based rock's intergranular class).

#include <kolsky/core/parameters.h>
#include <kolsky/dem/contact_law.h>

#include <string>

namespace kolsky::dem
{
  struct ContactClassInput
  {
    /// The defaults, as they read in `--print-params`.
    struct Defaults
    {
      std::string linear_modulus, linear_stiffness_ratio, friction, bond_modulus, bond_stiffness_ratio,
        friction_angle, cohesion, cohesion_std, tensile_strength, tensile_strength_std;
    };

    /// Declares the class's entries in the current subsection.
    static void declare(core::ParameterSet &prm, const Defaults &defaults);
    /// Reads them from the current subsection; the stiffness ratios must be
    /// positive.
    static ContactClassParameters parse(const core::ParameterSet &prm, const std::string &name);

    /// Declares `Beta` and `Bonded contacts slide` in the current subsection,
    /// with what they mean where they stand.
    static void declare_bond_law(core::ParameterSet &prm, const std::string &beta_documentation,
                                 const std::string &slide_documentation);
    /// Reads them into `parameters`.
    static void parse_bond_law(const core::ParameterSet &prm, ContactParameters &parameters);
  };
} // namespace kolsky::dem
