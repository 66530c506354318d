#pragma once

#include <kolsky/fem/bar.h>

namespace kolsky::fem
{
  /// A striker bar hitting the x = 0 face of a target bar: the striker's
  /// x = length face meets the target through a penalty contact that only
  /// pushes, F = k max(0, ū_s − ū_t), ū the area-mean face displacements
  /// (the two faces touch at t = 0). F loads each face as a uniform pressure,
  /// equal and opposite, at the same time level, so momentum is conserved
  /// and the contact spring's energy is returned on separation.
  ///
  /// For bars of the same material and area the 1D theory gives a
  /// rectangular pulse of stress ρ c0 v0 / 2 lasting 2 L_s / c0.
  class StrikerImpact
  {
  public:
    /// The striker starts with axial velocity v0 (m/s, towards the target).
    /// `stiffness` in N/m; 0 picks E A / h, the stiffness of one target
    /// element, which adds about one element of compliance.
    StrikerImpact(Bar &striker, Bar &target, double impact_velocity, double stiffness = 0.0);

    /// 2 / sqrt(λmax) of the joined system: max over the two bars plus the
    /// contact spring acting on the face masses (Weyl's bound, errs small).
    double critical_time_step() const;
    /// Sets dt on both bars (each refuses a dt above its own stable step) and
    /// refuses one above safety × critical_time_step().
    void set_time_step(double dt);
    double time_step() const { return dt_; }
    void initialize(double t = 0.0);
    /// One velocity-Verlet step of both bars with the contact between drift
    /// and force evaluation.
    void step();
    double contact_force() const { return force_; }

  private:
    double overlap() const;
    Bar &striker_, &target_;
    double k_;
    double force_ = 0.0;
    double dt_ = 0.0;
  };
} // namespace kolsky::fem
