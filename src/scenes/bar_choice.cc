#include <kolsky/scenes/bar_choice.h>

#include <sstream>

namespace kolsky::scenes
{
  namespace
  {
    using dealii::Patterns::Double;

#if KOLSKY_HAVE_PARTICLE_BARS
    // A default as the parameter file writes it.
    std::string number(double v)
    {
      std::ostringstream out;
      out << v;
      return out.str();
    }
#endif
  } // namespace

  double BarChoice::length() const
  {
#if KOLSKY_HAVE_PARTICLE_BARS
    if (particles)
      return particle.length;
#endif
    return fe.length;
  }

  double BarChoice::diameter() const
  {
#if KOLSKY_HAVE_PARTICLE_BARS
    if (particles)
      return particle.width;
#endif
    return fe.diameter;
  }

  void BarChoice::declare(core::ParameterSet &prm, const std::string &subsection, const fem::BarSettings &defaults,
                          const fem::BarInput::Options &options)
  {
#if !KOLSKY_HAVE_PARTICLE_BARS
    fem::BarInput::declare(prm, subsection, defaults, options);
#else
    fem::BarInput::Options with_particles = options;
    with_particles.other_models = "particles";
    with_particles.other_models_help = "particles: the paper's bar of equal bonded disks in square packing "
                                       "(Particle radius, Particle density, Contact modulus, Bond modulus, "
                                       "Bond stiffness ratio, Gauge radius)";
    fem::BarInput::declare(prm, subsection, defaults, with_particles);
    auto s = prm.subsection(subsection);
    const dem::ParticleBarSettings d;
    prm.declare("Particle radius", number(d.radius), Double(0),
                "particles: disk radius, m (the paper's 0.1 mm); one that does not fill the diameter a whole "
                "number of times is rounded to the nearest that does, and the summary says so.");
    prm.declare("Particle density", number(d.density), Double(0),
                "particles: disk density, kg/m^3 (square packing fills pi/4 of the strip: 9931 gives 7800).");
    prm.declare("Contact modulus", number(d.contact_modulus), Double(0),
                "particles: E_c of the contacts (compression only, frictionless), Pa.");
    prm.declare("Bond modulus", number(d.bond_modulus), Double(0), "particles: Ebar_c of the unbreakable bonds, Pa.");
    prm.declare("Bond stiffness ratio", number(d.bond_stiffness_ratio), Double(0), "particles: kbar_n / kbar_s of the bonds.");
    prm.declare("Gauge radius", number(BarChoice().gauge_radius), Double(0),
                "particles: radius of the measurement circles that are the bar's gauges, m.");
#endif
  }

  BarChoice BarChoice::parse(const core::ParameterSet &prm, const std::string &subsection, const std::string &name,
                             const fem::BarInput::Options &options)
  {
    BarChoice choice;
    {
      auto s = prm.subsection(subsection);
      choice.particles = prm.get("Model") == "particles";
    }
    if (!choice.particles)
      {
        choice.fe = fem::BarInput::parse(prm, subsection, name, options);
        return choice;
      }
#if KOLSKY_HAVE_PARTICLE_BARS
    auto s = prm.subsection(subsection);
    dem::ParticleBarSettings &p = choice.particle;
    p.name = name;
    p.length = prm.get_positive("Length");
    p.width = prm.get_positive("Diameter");
    if (options.thickness)
      p.thickness = prm.get_positive("Thickness");
    p.radius = prm.get_positive("Particle radius");
    prm.require(p.radius <= 0.5 * p.width, "Particle radius", "a radius of at most half the diameter");
    p.density = prm.get_positive("Particle density");
    p.contact_modulus = prm.get_double("Contact modulus");
    prm.require(p.contact_modulus >= 0.0, "Contact modulus", "a modulus of 0 or more");
    p.bond_modulus = prm.get_positive("Bond modulus");
    p.bond_stiffness_ratio = prm.get_positive("Bond stiffness ratio");
    choice.gauge_radius = prm.get_positive("Gauge radius");
    if (options.end_conditions)
      {
        const std::string far = prm.get("Far end");
        prm.require(far != "fixed", "Far end", "dashpot or free for a particle bar");
        p.far_end_dashpot = far == "dashpot";
        p.loaded_end_absorbs_after_pulse = prm.get_bool("Loaded end absorbs after pulse");
      }
    p.safety_factor = prm.get_positive("Safety factor");
#endif
    return choice;
  }
} // namespace kolsky::scenes
