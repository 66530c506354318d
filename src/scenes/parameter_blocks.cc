#include <kolsky/scenes/parameter_blocks.h>

namespace kolsky::scenes
{
  using dealii::Patterns::Double;
  using dealii::Patterns::List;

  void declare_time_step(core::ParameterSet &prm, const std::string &documentation)
  {
    prm.declare("Time step", "0", Double(0),
                documentation.empty() ? "dt, s; 0 takes the stable step. A larger one than stable is refused."
                                      : documentation);
  }

  void Integration::declare(core::ParameterSet &prm, const Declaration &declaration)
  {
    declare_time_step(prm, declaration.time_step_documentation);
    prm.declare("Local damping", declaration.local_damping_default, Double(0, 1),
                declaration.local_damping_documentation);
    if (declaration.energy_guard)
      prm.declare("Energy growth limit", "0.05", Double(0),
                  "Stop with an error when the DEM energy balance residual exceeds this fraction of the input "
                  "work (a numerical blow-up).");
    prm.declare("Escape margin", "1", Double(0),
                "Stop with an error when the centre of a free particle faster than Escape speed leaves the specimen's "
                "extent (at the build) grown on every side by this multiple of its larger side: a particle flung out "
                "by a blow-up or a load no test reaches.");
    prm.declare("Escape speed", "1000", Double(0),
                "m/s. A free particle outside the escape domain stops the run only when it moves faster than this. "
                "Slower, it is a fragment flying off and goes on ballistically (guards.particles_outside_domain "
                "counts them at the end): a fragment leaves at about the particle velocity sigma / (rho c) of the "
                "waves that free it, tens of m/s, and 1000 m/s in granite would take some 10 GPa.");
    prm.declare("Escape travel", "0.5", Double(0),
                "Stop with an error when a free particle moves more than this share of its radius in one step: "
                "its contacts then overlap by a radius between two force updates, which no finite physical case "
                "reaches (a fragment at 100 m/s moves a few hundredths of its radius a step).");
    prm.declare("Guard interval", "10", dealii::Patterns::Integer(1),
                "Steps between two escape checks; the stable step is computed again at such a check when the "
                "contact list was rebuilt since the last (new contacts, wall contacts, crushing): a step in use "
                "above it stops the run, or becomes it when Time step = 0.");
  }

  void Integration::parse(const core::ParameterSet &prm, bool energy_guard)
  {
    time_step = prm.get_double("Time step");
    time_step_setting = prm.setting("Time step");
    local_damping = prm.get_double("Local damping");
    if (energy_guard)
      energy_growth_limit = prm.get_positive("Energy growth limit");
    escape_margin = prm.get_positive("Escape margin");
    escape_travel = prm.get_positive("Escape travel");
    escape_speed = prm.get_double("Escape speed");
    guard_interval = unsigned(prm.get_integer("Guard interval"));
  }

  void SpecimenGaugePlaces::declare(core::ParameterSet &prm)
  {
    prm.declare("Specimen gauge positions", "0, 0.0125, -0.0125", List(Double()),
                "x of the specimen gauges SG1, SG2, ... on the loading axis (specimen centre at 0), m; SG1 "
                "gives the specimen's E and nu.");
    prm.declare("Specimen gauge radius", "2e-3", Double(0), "Radius of each gauge's measurement circle, m.");
  }

  void SpecimenGaugePlaces::parse(const core::ParameterSet &prm)
  {
    positions = prm.get_double_list("Specimen gauge positions");
    radius = prm.get_positive("Specimen gauge radius");
  }

  void Platens::declare(core::ParameterSet &prm)
  {
    auto s = prm.subsection("Platens");
    prm.declare("Velocity", "0.05", Double(0),
                "Speed of each platen towards the specimen's centre, m/s (the specimen closes at twice this). "
                "Quasi-static when the time to the peak is many P-wave transits of the specimen (about 9 us "
                "across 50 mm of granite): the summary's equilibrium factor and kinetic share at the peak say "
                "whether it was.");
    prm.declare("Modulus", "210e9", Double(0),
                "E of the particle-platen contacts: k_n = 2 t E (PFC rule with L = R), Pa.");
    prm.declare("Stiffness ratio", "2.5", Double(0), "k_n / k_s of the particle-platen contacts.");
    prm.declare("Friction", "0.3", Double(0),
                "Friction coefficient between particles and platens. Dry steel on rock (the paper's platens "
                "had no bearing strips) is about 0.2-0.5; with 0 a plain disc sits in neutral equilibrium "
                "between the platens and, once a rim particle under one of them breaks, slides sideways "
                "instead of seating.");
  }

  void Platens::parse(const core::ParameterSet &prm)
  {
    auto s = prm.subsection("Platens");
    velocity = prm.get_positive("Velocity");
    velocity_setting = prm.setting("Velocity");
    modulus = prm.get_positive("Modulus");
    stiffness_ratio = prm.get_positive("Stiffness ratio");
    friction = prm.get_double("Friction");
  }
} // namespace kolsky::scenes
