#pragma once

// The energy account of the DEM (doc/model.md 2.4): the work counters the
// steps add to, the work done through held (prescribed-velocity) dofs, and
// the account's report.

#include <kolsky/dem/blocks.h>
#include <kolsky/dem/particles.h>

#include <cstdint>
#include <vector>

namespace kolsky::dem
{
  /// The energy account [J]. Input work = initial energy + work of all walls
  /// + work of held dofs; the residual is input - (everything else).
  struct Energies
  {
    double kinetic_translational = 0;
    double kinetic_rotational    = 0;
    double strain_linear         = 0; ///< springs of the linear parts (contacts and walls)
    double strain_bond           = 0; ///< intact bonds
    double slip_work             = 0; ///< friction, particle-particle and particle-wall
    double local_damping_work    = 0;
    double viscous_damping_work  = 0;
    double broken_bond_energy    = 0; ///< strain energy released by broken bonds
    double initial_energy        = 0; ///< kinetic + strain energy when the account started
    double held_dof_work         = 0; ///< work done on particles through prescribed-velocity dofs
    double external_work         = 0; ///< work of the forces a coupling adds (Model::add_force)
    std::vector<double> wall_work;    ///< work done on the particles by each wall
    double input_work() const;
    double residual() const;
  };

  /// Translational and rotational kinetic energy of the particles [J],
  /// summed in the fixed blocking.
  void kinetic_energy(const Particles &p, const BlockLoop &loop, double &translational, double &rotational);

  class EnergyAccount
  {
  public:
    // the counters the steps add to [J]
    double slip = 0, local_damping = 0, viscous_damping = 0, broken = 0, initial = 0, held_work = 0;
    double external_work = 0;
    bool started = false;

    /// Keeps the list of held particles in step with particle p's fixity
    /// (after it changed from `was_held`).
    void update_held(const Particles &p, std::size_t q, bool was_held);
    /// Adds the work of the held dofs over the step dt that led to the
    /// particles' current forces: the holder supplies -F over the dof's
    /// displacement (trapezoidal in the force).
    void add_held_work(const Particles &p, double dt);
    /// Zeroes the work counters; `initial` is the energy held now.
    void restart(double energy_now);
    /// The counters into `e` (the kinetic and strain energies are the caller's).
    void report(Energies &e) const;

    std::size_t bytes() const;

  private:
    // held particles, sorted, and their force at the last compute_forces
    std::vector<std::uint32_t> held_;
    std::vector<double> held_fx_, held_fy_, held_m_;

    friend class Model; // checkpoints
  };
} // namespace kolsky::dem
