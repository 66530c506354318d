#include <kolsky/dem/energy_account.h>

#include <algorithm>

namespace kolsky::dem
{
  double Energies::input_work() const
  {
    double w = initial_energy + held_dof_work;
    for (double v : wall_work)
      w += v;
    return w + external_work;
  }

  double Energies::residual() const
  {
    return input_work() - (kinetic_translational + kinetic_rotational + strain_linear + strain_bond +
                           slip_work + local_damping_work + viscous_damping_work + broken_bond_energy);
  }

  void kinetic_energy(const Particles &p, const BlockLoop &loop, double &translational, double &rotational)
  {
    const std::size_t n = p.size();
    std::vector<double> pk(2 * blocks_of(n), 0.0);
    loop(n, [&](std::size_t b, std::size_t lo, std::size_t hi) {
      double kt = 0, kr = 0;
      for (std::size_t q = lo; q < hi; ++q)
        {
          kt += 0.5 * p.mass[q] * (p.vx[q] * p.vx[q] + p.vy[q] * p.vy[q]);
          kr += 0.5 * p.inertia[q] * p.omega[q] * p.omega[q];
        }
      pk[2 * b]     = kt;
      pk[2 * b + 1] = kr;
    });
    for (std::size_t b = 0; b < pk.size(); b += 2)
      {
        translational += pk[b];
        rotational += pk[b + 1];
      }
  }

  void EnergyAccount::update_held(const Particles &p, std::size_t q, bool was_held)
  {
    if (was_held == (p.fixity[q] != 0))
      return; // the held list is unchanged (the common case: a new velocity every step)
    const auto at = std::lower_bound(held_.begin(), held_.end(), std::uint32_t(q)) - held_.begin();
    if (p.fixity[q])
      {
        held_.insert(held_.begin() + at, std::uint32_t(q));
        held_fx_.insert(held_fx_.begin() + at, p.fx[q]);
        held_fy_.insert(held_fy_.begin() + at, p.fy[q]);
        held_m_.insert(held_m_.begin() + at, p.moment[q]);
      }
    else
      {
        held_.erase(held_.begin() + at);
        held_fx_.erase(held_fx_.begin() + at);
        held_fy_.erase(held_fy_.begin() + at);
        held_m_.erase(held_m_.begin() + at);
      }
  }

  void EnergyAccount::add_held_work(const Particles &p, double dt)
  {
    double w = 0;
    for (std::size_t h = 0; h < held_.size(); ++h)
      {
        const std::uint32_t q = held_[h];
        const std::uint8_t f  = p.fixity[q];
        if (f & fix_x)
          w -= 0.5 * (held_fx_[h] + p.fx[q]) * p.vx[q] * dt;
        if (f & fix_y)
          w -= 0.5 * (held_fy_[h] + p.fy[q]) * p.vy[q] * dt;
        if (f & fix_rotation)
          w -= 0.5 * (held_m_[h] + p.moment[q]) * p.omega[q] * dt;
        held_fx_[h] = p.fx[q];
        held_fy_[h] = p.fy[q];
        held_m_[h]  = p.moment[q];
      }
    held_work += w;
  }

  void EnergyAccount::restart(double energy_now)
  {
    slip = local_damping = viscous_damping = broken = held_work = external_work = 0;
    initial = energy_now;
    started = true;
  }

  void EnergyAccount::report(Energies &e) const
  {
    e.slip_work            = slip;
    e.local_damping_work   = local_damping;
    e.viscous_damping_work = viscous_damping;
    e.broken_bond_energy   = broken;
    e.initial_energy       = initial;
    e.held_dof_work        = held_work;
    e.external_work        = external_work;
  }

  std::size_t EnergyAccount::bytes() const
  {
    return held_.capacity() * 4 + (held_fx_.capacity() + held_fy_.capacity() + held_m_.capacity()) * 8;
  }
} // namespace kolsky::dem
