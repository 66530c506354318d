#pragma once

// Parameter blocks that several scenes declare alike, each declared and
// parsed here once. A block declares its entries into the subsection the
// caller has open, so that a scene adds its own entries beside them.

#include <kolsky/core/parameters.h>

#include <string>
#include <vector>

namespace kolsky::scenes
{
  /// "Time step": 0 takes the stable step; a larger one than stable is refused.
  void declare_time_step(core::ParameterSet &prm, const std::string &documentation = "");

  /// Subsection "Integration" of a DEM run: the step, PFC local damping and
  /// the guards on the run (scenes::RunGuard, check_dem_state).
  struct Integration
  {
    double time_step = 0;              ///< [s]; 0 = the stable step
    double local_damping = 0;          ///< PFC alpha
    double energy_growth_limit = 0.05; ///< share of the input work
    double escape_margin = 1.0;        ///< domain = specimen grown by this times its size on each side
    double escape_travel = 0.5;        ///< largest share of its radius a particle moves in one step
    double escape_speed = 1000.0;      ///< m/s; slower, a particle outside the domain is a fragment flying off
    unsigned guard_interval = 10;      ///< steps between the escape and stable-step checks
    /// core::ParameterSet::setting of "Time step", to lead a message about
    /// the step the run then finds unstable.
    std::string time_step_setting;

    /// What differs between the scenes: the damping a scene's loading wants,
    /// with the reason, and whether the run guards its energy balance.
    struct Declaration
    {
      std::string time_step_documentation;
      std::string local_damping_default;
      std::string local_damping_documentation;
      bool energy_guard = true;
    };

    static void declare(core::ParameterSet &prm, const Declaration &declaration);
    void parse(const core::ParameterSet &prm, bool energy_guard = true);
  };

  /// Subsection "Gauges": the specimen gauges SG1, SG2, ... on the loading
  /// axis, circles of one radius centred at x from the specimen's centre.
  struct SpecimenGaugePlaces
  {
    std::vector<double> positions{0.0, 12.5e-3, -12.5e-3}; ///< [m]
    double radius = 2e-3;                                  ///< [m]

    static void declare(core::ParameterSet &prm);
    void parse(const core::ParameterSet &prm);
  };

  /// Subsection "Platens": two rigid platens closing on the specimen at a
  /// constant speed, and their contacts with the particles.
  struct Platens
  {
    double velocity = 0.05; ///< of each platen towards the centre [m/s]
    double modulus = 210e9; ///< E of the particle-platen contacts [Pa]
    double stiffness_ratio = 2.5;
    double friction = 0.3;
    std::string velocity_setting; ///< core::ParameterSet::setting of "Velocity", for messages

    static void declare(core::ParameterSet &prm);
    void parse(const core::ParameterSet &prm);
  };
} // namespace kolsky::scenes
