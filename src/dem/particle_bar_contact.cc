#include <kolsky/core/input_error.h>
#include <kolsky/dem/particle_bar_contact.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kolsky::dem
{
  ParticleBarContact::ParticleBarContact(ParticleBar &first, ParticleBar &second, double modulus, double gap)
    : first_(first)
    , second_(second)
    , k_(modulus * first.settings().thickness)
    , gap_(gap)
    , row_force_(first.rows(), 0.0)
  {
    if (first.rows() != second.rows() || first.radius() != second.radius() ||
        first.settings().thickness != second.settings().thickness)
      throw std::invalid_argument("ParticleBarContact: bars '" + first.name() + "' and '" + second.name() +
                                  "' need the same rows, radius and thickness");
  }

  double ParticleBarContact::stable_time_step() const
  {
    double dt = INFINITY;
    for (const ParticleBar *b : {&first_, &second_})
      {
        const double w = b->lattice().largest_frequency();
        dt = std::min(dt, b->settings().safety_factor * 2.0 / std::sqrt(w * w + k_ / b->particle_mass()));
      }
    return dt;
  }

  void ParticleBarContact::set_time_step(double dt)
  {
    if (!(dt > 0.0) || dt > stable_time_step())
      throw core::InputError("particle bars '" + first_.name() + "' and '" + second_.name() + "' in contact: time step " +
                             core::message_number(dt) + " s is above their stable step " +
                             core::message_number(stable_time_step()) + " s");
    first_.set_time_step_unchecked(dt);
    second_.set_time_step_unchecked(dt);
  }

  void ParticleBarContact::initialize(double t)
  {
    first_.initialize(t);
    second_.initialize(t);
  }

  double ParticleBarContact::energy() const
  {
    double e = 0.0;
    for (const double f : row_force_)
      e += 0.5 * f * f / k_;
    return e;
  }

  void ParticleBarContact::step()
  {
    const unsigned last = first_.columns() - 1, rows = first_.rows();
    const double dt = first_.time_step();
    // The first bar's end column has moved when its hook runs; the second
    // bar's moves in its own step by the same arithmetic (u + dt v_half),
    // so that both sides see one overlap.
    first_.step([&] {
      force_ = 0.0;
      for (unsigned j = 0; j < rows; ++j)
        {
          const std::size_t a = first_.index(last, j), b = second_.index(0, j);
          const double closing = first_.ux()[a] - (second_.ux()[b] + dt * second_.vx_half()[b]);
          row_force_[j] = closing > gap_ ? k_ * (closing - gap_) : 0.0;
          first_.add_end_force(a, -row_force_[j], 0.0);
          force_ += row_force_[j];
        }
    });
    second_.step([&] {
      for (unsigned j = 0; j < rows; ++j)
        second_.add_end_force(second_.index(0, j), row_force_[j], 0.0);
    });
  }
} // namespace kolsky::dem
