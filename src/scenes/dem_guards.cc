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

  Domain escape_domain(const dem::Model &model, double margin)
  {
    const dem::Particles &p = model.particles();
    constexpr double inf = std::numeric_limits<double>::infinity();
    Domain d{inf, -inf, inf, -inf};
    for (std::size_t q = 0; q < p.size(); ++q)
      {
        d.x_min = std::min(d.x_min, p.x[q] - p.radius[q]), d.x_max = std::max(d.x_max, p.x[q] + p.radius[q]);
        d.y_min = std::min(d.y_min, p.y[q] - p.radius[q]), d.y_max = std::max(d.y_max, p.y[q] + p.radius[q]);
      }
    if (p.size() == 0)
      return {-inf, inf, -inf, inf};
    const double grow = margin * std::max(d.x_max - d.x_min, d.y_max - d.y_min);
    return {d.x_min - grow, d.x_max + grow, d.y_min - grow, d.y_max + grow};
  }

  namespace
  {
    std::size_t wall_contacts(const dem::Model &model)
    {
      std::size_t n = 0;
      for (std::size_t w = 0; w < model.wall_count(); ++w)
        n += model.wall_contact_count(w);
      return n;
    }
  } // namespace

  RunGuard::RunGuard(const dem::Model &model, const Integration &settings, const Domain &domain, double &dt,
                     State &state, StepSource step)
    : model_(model)
    , settings_(settings)
    , domain_(domain)
    , dt_(dt)
    , state_(state)
    , step_(std::move(step))
  {
    if (state_.started)
      return;
    state_.started = 1;
    state_.rebuilds_seen = model.rebuild_count();
    state_.contacts_at_start = model.contacts().size();
    state_.wall_contacts_at_start = wall_contacts(model);
    state_.stable_at_start = step_.stable();
    state_.step_at_start = state_.smallest = dt;
  }

  void RunGuard::operator()(double t)
  {
    if (++state_.calls % settings_.guard_interval != 0)
      return;
    check_escape(t);
    if (model_.rebuild_count() != state_.rebuilds_seen)
      {
        state_.rebuilds_seen = model_.rebuild_count();
        ++state_.checks;
        check_step(t);
      }
  }

  void RunGuard::check_escape(double t) const
  {
    const dem::Particles &p = model_.particles();
    const double travel_limit = settings_.escape_travel;
    for (std::size_t q = 0; q < p.size(); ++q)
      {
        if ((p.fixity[q] & (dem::fix_x | dem::fix_y)) == (dem::fix_x | dem::fix_y))
          continue; // driven: its travel is the wall-travel check's
        const double x = p.x[q], y = p.y[q], speed = std::hypot(p.vx[q], p.vy[q]);
        // A slow particle outside is a fragment flying off, not a blow-up.
        const bool outside = !(x >= domain_.x_min && x <= domain_.x_max && y >= domain_.y_min && y <= domain_.y_max) &&
                             !(speed <= settings_.escape_speed);
        const bool too_fast = !(speed * dt_ <= travel_limit * p.radius[q]);
        if (!outside && !too_fast)
          continue;
        const std::string where = "particle " + std::to_string(q) + " (radius " + message_number(p.radius[q]) +
                                  " m) at (" + message_number(x) + ", " + message_number(y) + ") m, moving at " +
                                  message_number(speed) + " m/s, ";
        if (outside)
          throw core::RunAborted("escape: " + where + "left the domain [" + message_number(domain_.x_min) + ", " +
                                 message_number(domain_.x_max) + "] x [" + message_number(domain_.y_min) + ", " +
                                 message_number(domain_.y_max) + "] m (the specimen grown by Integration/Escape margin = " +
                                 message_number(settings_.escape_margin) + " of its size) faster than Integration/Escape "
                                 "speed = " + message_number(settings_.escape_speed) + " m/s at t = " +
                                 message_number(t) + " s: a blow-up or a load no test reaches");
        throw core::RunAborted("escape: " + where + "moves " + message_number(speed * dt_ / p.radius[q]) +
                               " of its radius in one step of " + message_number(dt_) +
                               " s, more than Integration/Escape travel = " + message_number(travel_limit) +
                               " at t = " + message_number(t) + " s: a blow-up or a load no test reaches");
      }
  }

  void RunGuard::check_step(double t)
  {
    const double stable = step_.stable();
    if (dt_ <= stable)
      return;
    if (step_.follows_stable && stable > 0)
      {
        dt_ = stable;
        state_.smallest = std::min(state_.smallest, stable);
        if (state_.changes++ == 0)
          state_.first_change = t;
        return;
      }
    throw core::RunAborted(
      "stable step: " + step_.what + " in use " + message_number(dt_) + " s exceeds the stable step " +
      message_number(stable) + " s computed again at t = " + message_number(t) + " s (" +
      message_number(state_.stable_at_start) + " s at the start; the contact list holds " +
      std::to_string(model_.contacts().size()) + " contacts and " + std::to_string(wall_contacts(model_)) +
      " particles touch a wall, against " + std::to_string(state_.contacts_at_start) + " and " +
      std::to_string(state_.wall_contacts_at_start) + " at the start; " + step_.limiter() + "): " + step_.advice);
  }

  std::size_t RunGuard::particles_outside_domain() const
  {
    const dem::Particles &p = model_.particles();
    std::size_t n = 0;
    for (std::size_t q = 0; q < p.size(); ++q)
      n += !(p.x[q] >= domain_.x_min && p.x[q] <= domain_.x_max && p.y[q] >= domain_.y_min && p.y[q] <= domain_.y_max);
    return n;
  }

  void RunGuard::report(io::Summary &summary) const
  {
    report(summary, state_, domain_);
    summary.set("guards.particles_outside_domain", particles_outside_domain());
  }

  void RunGuard::report(io::Summary &s, const State &state, const Domain &domain)
  {
    s.set("time_step.changes", std::size_t(state.changes));
    s.set("time_step.smallest_s", state.smallest);
    s.set("time_step.first_change_s", state.first_change);
    s.set("time_step.checks", std::size_t(state.checks));
    s.set("guards.escape_domain_m", std::vector<double>{domain.x_min, domain.x_max, domain.y_min, domain.y_max});
  }
} // namespace kolsky::scenes
