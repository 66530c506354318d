#pragma once

// Two particle bars end to end (doc/model.md 3.2): the first bar's column at
// x = length faces the second bar's column at x = 0, row by row, and each
// pair of facing end disks touches through the contact part of the lattice's
// pair law without its bond: a compression-only normal spring, frictionless.
// This is the particle bars' bar-to-bar contact, as fem::StrikerImpact is
// the FE bars'.

#include <kolsky/dem/particle_bar.h>

#include <vector>

namespace kolsky::dem
{
  class ParticleBarContact
  {
  public:
    /// `modulus` E gives k_n = E t a row (PFC's A E / L for two disks of one
    /// radius); `gap` is the clearance between the facing disks' tips at
    /// rest, m. std::invalid_argument when the bars' rows or radii differ.
    ParticleBarContact(ParticleBar &first, ParticleBar &second, double modulus, double gap = 0.0);

    /// The stable step of both bars, their end disks stiffened by the
    /// contact: safety x 2 / sqrt(omega_max^2 + k_n / m), s.
    double stable_time_step() const;
    /// Sets dt on both bars; core::InputError above stable_time_step().
    void set_time_step(double dt);
    void initialize(double t = 0.0);
    /// One step of both bars: the contact forces at the new positions enter
    /// both at the same time level with opposite signs.
    void step();

    /// Compressive force across the contact at the last step, N.
    double force() const { return force_; }
    /// Strain energy the contact springs hold, J.
    double energy() const;

  private:
    ParticleBar &first_, &second_;
    double k_, gap_;
    std::vector<double> row_force_; // +x on the second bar's disk of each row
    double force_ = 0.0;
  };
} // namespace kolsky::dem
