#pragma once

// What a scene asks of the coupling between its bars and the DEM specimen,
// whichever bars it has (doc/model.md 3.3): FE bars whose end faces are DEM
// walls (bar_coupling.h), or particle bars whose end disks touch the
// specimen's particles (particle_bar_coupling.h).

#include <cstddef>
#include <string>
#include <vector>

namespace kolsky::core
{
  class BinaryWriter;
  class BinaryReader;
} // namespace kolsky::core

namespace kolsky::coupling
{
  /// Interface bookkeeping of one link [SI]. Forces are on the bar, +x.
  struct InterfaceRecord
  {
    double force = 0;          ///< axial force the specimen exerts on the bar's end at the last step [N]
    double impulse_on_bar = 0; ///< time integral of that force [N s]
    double impulse_on_dem = 0; ///< time integral of the interface force on the particles [N s]
    double work_bar_side = 0;  ///< work of the interface force on the bar's end, from its motion [J]
    double work_dem_side = 0;  ///< work of the interface force on the particles, from theirs [J]
  };

  class SpecimenCoupling
  {
  public:
    virtual ~SpecimenCoupling() = default;
    /// The common stable step of DEM, bars and interfaces.
    virtual double stable_time_step() = 0;
    /// Which component limits it, as a sentence.
    virtual std::string stable_time_step_limiter() = 0;
    /// core::InputError naming the limiting component when dt is too large.
    virtual void check_time_step(double dt) = 0;
    /// One coupled step of dt. The bars must have been initialised.
    virtual void step(double dt) = 0;

    virtual const std::vector<InterfaceRecord> &interfaces() const = 0;
    virtual const std::string &link_name(std::size_t link) const = 0;
    /// Work done on the specimen through a link since the coupling started,
    /// as the DEM's own account measures it, J.
    virtual double work_on_specimen(std::size_t link) const = 0;
    /// Energy the interface itself holds or has dissipated, J: the strain
    /// and slip of a particle bar's contacts with the specimen, so that the
    /// work into the specimen seen from the bar's side is the DEM side's
    /// plus this. Zero for FE faces, whose contacts are DEM wall contacts
    /// with their energy in the DEM's account.
    virtual double interface_energy_total(std::size_t) const { return 0.0; }
    /// Wall-clock seconds spent in the DEM and in the bars by step().
    struct Timing
    {
      double dem = 0, bars = 0;
    };
    virtual const Timing &timing() const = 0;

    /// The coupling's own state for a checkpoint: the interface records,
    /// what its next step reads of the last one, its clock (the bars and the
    /// DEM model are saved by their owners).
    virtual void save_state(core::BinaryWriter &out) const = 0;
    /// Restores save_state() into a coupling of the same parts built again;
    /// core::InputError when the links differ.
    virtual void restore_state(core::BinaryReader &in) = 0;
  };
} // namespace kolsky::coupling
