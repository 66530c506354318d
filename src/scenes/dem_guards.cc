#include <kolsky/core/input_error.h>
#include <kolsky/scenes/dem_guards.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace kolsky::scenes
{
  using core::message_number;

  void check_dem_state(const dem::Energies &e, bool finite, double energy_limit, double t, double energy_scale)
  {
    const double residual = e.residual();
    if (!finite || !std::isfinite(residual))
      throw core::RunAborted("the DEM state is not finite (NaN or infinity) at t = " + message_number(t) +
                             " s: the time step is too large for the contact stiffness; lower Integration/Time step");
    const double reference = std::max(std::abs(e.input_work()), energy_scale);
    if (reference > 1e-9 && std::abs(residual) > energy_limit * reference)
      throw core::RunAborted("the DEM energy balance residual " + message_number(residual) + " J exceeds " +
                             message_number(energy_limit) + " (Integration/Energy growth limit) of the input work " +
                             message_number(e.input_work()) + " J" +
                             (energy_scale > std::abs(e.input_work())
                                ? " (of " + message_number(energy_scale) + " J while the input is smaller)"
                                : std::string()) +
                             " at t = " + message_number(t) +
                             " s (energy growth: a numerical instability)");
  }

  void check_wall_travel(const std::string &setting, const std::string &what, double speed, double dt,
                         double smallest_radius)
  {
    const double travel = std::abs(speed) * dt, limit = max_wall_travel_per_radius * smallest_radius;
    if (travel <= limit)
      return;
    throw core::InputError(setting + ": " + what + " moves " + message_number(travel) + " m in one step of " +
                           message_number(dt) + " s, more than the limit of " + message_number(limit) + " m (" +
                           message_number(max_wall_travel_per_radius) + " of the smallest particle radius, " +
                           message_number(smallest_radius) + " m): expected a speed of at most " +
                           message_number(limit / dt) + " m/s with this step, or a smaller Integration/Time step");
  }

  void check_dem_time_step(dem::Model &model, double dt, const std::string &setting)
  {
    try
      {
        model.check_time_step(dt);
      }
    catch (const core::InputError &e)
      {
        throw core::InputError(setting + ": " + e.what());
      }
  }

  double smallest_radius(const dem::Model &model)
  {
    const auto &radius = model.particles().radius;
    return radius.empty() ? std::numeric_limits<double>::infinity() : *std::min_element(radius.begin(), radius.end());
  }
} // namespace kolsky::scenes
