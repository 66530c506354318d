#pragma once

// Particle bars against the DEM specimen (doc/model.md 3.3), the paper's
// configuration: the disc touches the disks of a bar's end column through
// ordinary unbonded contacts of the linear contact law (doc/model.md 2.3),
// not a flat face. Each contact's force enters the bar's end disk and the
// specimen particle at the same time level with opposite signs, so that
// momentum crosses the interface exactly; the work is recorded on both sides,
// and the contacts' own strain energy and slip separately, so that
// work on the bar + work on the specimen + interface energy = 0.

#include <kolsky/coupling/specimen_coupling.h>
#include <kolsky/dem/model.h>
#include <kolsky/dem/particle_bar.h>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace kolsky::coupling
{
  /// A particle bar's end column facing the specimen. The bar's axis is the
  /// global x axis: disk (column c, row j) sits at origin + (site_x(c) + u_x,
  /// site_y(j) + u_y).
  struct ParticleFaceLink
  {
    dem::ParticleBar *bar = nullptr;
    unsigned end = 0;  ///< 0: the column at x = 0, 1: the column at x = length
    dem::Vec2 origin;  ///< global position of the bar's x = 0, y = 0
    std::string name;  ///< "incident" / "transmitted", in messages and results
  };

  /// The contact law of the bar-specimen contacts: k_n = A E / L of PFC's
  /// rule for the two radii, k_s = k_n / ratio, Coulomb friction.
  struct InterfaceContactLaw
  {
    double modulus = 210e9;
    double stiffness_ratio = 2.5;
    double friction = 0.0;
  };

  /// What the contacts of one link hold now, J.
  struct InterfaceEnergy
  {
    double strain = 0; ///< in the contact springs
    double slip = 0;   ///< dissipated by sliding so far
  };

  /// Steps the DEM and the particle bars together with one common step:
  /// half-kick and drift the DEM, DEM forces, the bars' step with the
  /// interface contacts computed once their end columns have moved, the
  /// DEM's closing half kick.
  class ParticleBarSpecimenCoupling : public SpecimenCoupling
  {
  public:
    ParticleBarSpecimenCoupling(dem::Model &model, std::vector<ParticleFaceLink> links,
                                const InterfaceContactLaw &law);

    /// The x of a bar's origin at which the disks of its `end` column just
    /// touch the nearest specimen particle, the bar's axis at y = `axis_y`,
    /// the bar on the specimen's -x side when end = 1 and on its +x side
    /// when end = 0. The end disks are round, so that between two rows the
    /// bar's end lies back from the plane of their tips: a bar placed with
    /// its tips on the specimen's outermost point may touch nothing.
    static double touching_origin_x(const dem::Model &model, const dem::ParticleBar &bar, unsigned end,
                                    double axis_y);

    /// The common stable step: the DEM's, each bar's, and a bound for the
    /// disks on either side of the interface with the stiffness its contacts
    /// can add to them.
    double stable_time_step() override;
    std::string stable_time_step_limiter() override;
    void check_time_step(double dt) override;

    /// One coupled step of dt (the bars' time step is set to it).
    void step(double dt) override;

    /// Work on either side is trapezoidal in the contact forces over each
    /// step's motion of the disks they act on.
    const std::vector<InterfaceRecord> &interfaces() const override { return records_; }
    const std::string &link_name(std::size_t link) const override { return links_.at(link).name; }
    double work_on_specimen(std::size_t link) const override { return records_.at(link).work_dem_side; }
    InterfaceEnergy interface_energy(std::size_t link) const;
    double interface_energy_total(std::size_t link) const override
    {
      const InterfaceEnergy e = interface_energy(link);
      return e.strain + e.slip;
    }
    /// Contacts of a link now.
    std::size_t contact_count(std::size_t link) const { return links_state_.at(link).pairs.size(); }
    const Timing &timing() const override { return timing_; }
    double time() const { return time_; }
    void save_state(core::BinaryWriter &out) const override;
    void restore_state(core::BinaryReader &in) override;

  private:
    struct Pair
    {
      double fs = 0;      // shear force history
      double kn = 0, ks = 0, gap = 0;
    };
    struct LinkState
    {
      std::map<std::pair<std::uint32_t, std::uint32_t>, Pair> pairs; // (specimen particle, bar row)
      std::map<std::uint32_t, std::array<double, 3>> last_on_dem;     // last force and moment on specimen particles
      std::map<std::uint32_t, std::array<double, 3>> last_on_bar;     // on bar disks (by row)
      double slip = 0;
    };
    void contact_forces(std::size_t link, double dt);
    struct Limit
    {
      double dt;
      std::string what;
    };
    Limit limit();

    dem::Model &model_;
    std::vector<ParticleFaceLink> links_;
    InterfaceContactLaw law_;
    std::vector<LinkState> links_state_;
    std::vector<InterfaceRecord> records_;
    double time_ = 0;
    Timing timing_;
  };
} // namespace kolsky::coupling
