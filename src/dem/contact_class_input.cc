#include <kolsky/dem/contact_class_input.h>

namespace kolsky::dem
{
  using dealii::Patterns::Bool;
  using dealii::Patterns::Double;

  void ContactClassInput::declare(core::ParameterSet &prm, const Defaults &d)
  {
    prm.declare("Linear modulus", d.linear_modulus, Double(0),
                "E_c of the linear part, k_n = 2 min(R) t E_c / (R1+R2), Pa.");
    prm.declare("Linear stiffness ratio", d.linear_stiffness_ratio, Double(0), "k_n / k_s of the linear part.");
    prm.declare("Friction", d.friction, Double(0), "Coulomb coefficient mu of the linear part.");
    prm.declare("Bond modulus", d.bond_modulus, Double(0), "E of the parallel bond, Pa.");
    prm.declare("Bond stiffness ratio", d.bond_stiffness_ratio, Double(0), "kbar_n / kbar_s of the bond.");
    prm.declare("Friction angle", d.friction_angle, Double(0, 89), "phi of the bond's shear envelope, degrees.");
    prm.declare("Cohesion", d.cohesion, Double(0), "Mean bond cohesion c, Pa.");
    prm.declare("Cohesion std", d.cohesion_std, Double(0), "Standard deviation of c, Pa.");
    prm.declare("Tensile strength", d.tensile_strength, Double(0), "Mean bond tensile strength sigma_t, Pa.");
    prm.declare("Tensile strength std", d.tensile_strength_std, Double(0), "Standard deviation of sigma_t, Pa.");
  }

  ContactClassParameters ContactClassInput::parse(const core::ParameterSet &prm, const std::string &name)
  {
    ContactClassParameters c;
    c.name                   = name;
    c.linear_modulus         = prm.get_double("Linear modulus");
    c.linear_stiffness_ratio = prm.get_double("Linear stiffness ratio");
    c.friction               = prm.get_double("Friction");
    c.bond_modulus           = prm.get_double("Bond modulus");
    c.bond_stiffness_ratio   = prm.get_double("Bond stiffness ratio");
    c.friction_angle         = prm.get_double("Friction angle");
    c.cohesion_mean          = prm.get_double("Cohesion");
    c.cohesion_std           = prm.get_double("Cohesion std");
    c.tensile_mean           = prm.get_double("Tensile strength");
    c.tensile_std            = prm.get_double("Tensile strength std");
    prm.require(c.linear_stiffness_ratio > 0, "Linear stiffness ratio", "a positive ratio k_n/k_s");
    prm.require(c.bond_stiffness_ratio > 0, "Bond stiffness ratio", "a positive ratio kbar_n/kbar_s");
    return c;
  }

  void ContactClassInput::declare_bond_law(core::ParameterSet &prm, const std::string &beta_documentation,
                                           const std::string &slide_documentation)
  {
    prm.declare("Beta", "1.0", Double(0), beta_documentation);
    prm.declare("Bonded contacts slide", "false", Bool(), slide_documentation);
  }

  void ContactClassInput::parse_bond_law(const core::ParameterSet &prm, ContactParameters &parameters)
  {
    parameters.beta                  = prm.get_double("Beta");
    parameters.bonded_contacts_slide = prm.get_bool("Bonded contacts slide");
  }
} // namespace kolsky::dem
