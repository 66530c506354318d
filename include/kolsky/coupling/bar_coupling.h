#pragma once

// The one place where the FEM bars and the DEM specimen meet (doc/model.md 3.3).
// Each coupled bar end face is a flat rigid DEM wall. The wall's contact
// force goes back into the bar at the same time level with the opposite
// sign, through the face's shape functions (fem::FaceTrace) at the load
// points (the line of contact r in [0, t/2] for the axisymmetric bar; the end
// node for the rod), and the wall moves with the same shape functions'
// interpolation of the face at those points. The plane-stress strip's face,
// which lies in the disc's plane, is a flexible wall instead: it follows the
// face nodes, and the force each contact puts on it goes to the nodes beside
// the contact with the same linear weights (dem::Walls::set_profile). Either
// way the work through the interface is one product seen from both sides.

#include <kolsky/coupling/specimen_coupling.h>
#include <kolsky/dem/model.h>
#include <kolsky/fem/bar.h>

#include <string>
#include <vector>

namespace kolsky::coupling
{
  /// A bar end face coupled to an externally driven DEM wall. The bar's axis
  /// is the global x axis: its axial displacement is the wall's x offset.
  struct FaceLink
  {
    fem::Bar *bar = nullptr;
    unsigned face = 0;     ///< 0: x = 0 end of the bar, 1: x = length
    std::size_t wall = 0;  ///< the DEM wall (WallDrive::external)
    std::string name;      ///< "incident" / "transmitted", in messages and results
  };

  /// Steps DEM and bars together with one common step, in the order of
  /// doc/model.md 3.3: half-kick both, drift both, faces -> walls, DEM forces,
  /// wall forces -> faces, FE forces, half-kick both.
  class BarSpecimenCoupling : public SpecimenCoupling
  {
  public:
    BarSpecimenCoupling(dem::Model &model, std::vector<FaceLink> links);

    /// The common stable step: the DEM's, each bar's, and each interface's
    /// (the face nodes' lumped mass against the bar stiffness plus the summed
    /// normal stiffness of the wall contacts that can act on them).
    double stable_time_step() override;
    std::string stable_time_step_limiter() override;
    void check_time_step(double dt) override;
    void step(double dt) override;

    /// work_bar_side is 1/2 (F^n + F^n+1) (u^n+1 - u^n), u the FE face
    /// motion at the load points; work_dem_side the DEM wall's own account.
    const std::vector<InterfaceRecord> &interfaces() const override { return records_; }
    const std::string &link_name(std::size_t link) const override { return links_.at(link).name; }
    /// The wall's work account (it starts when the DEM's account is reset).
    double work_on_specimen(std::size_t link) const override { return model_.wall_work(links_.at(link).wall); }
    const Timing &timing() const override { return timing_; }
    const std::vector<FaceLink> &links() const { return links_; }
    void save_state(core::BinaryWriter &out) const override;
    void restore_state(core::BinaryReader &in) override;
    double time() const { return time_; }

    /// Axial momentum of a bar, sum of M_i v_i over axial dofs [N s].
    static double bar_momentum(const fem::Bar &bar);
    /// x momentum of the DEM particles [N s].
    static double dem_momentum(const dem::Model &model);

  private:
    /// A face that bends: the face nodes in ascending lateral order (the
    /// wall's stations), their motion, and the last step's nodal forces.
    struct FlexibleFace
    {
      std::vector<unsigned> node;
      std::vector<double> u, v, last_u, last_force;
    };
    void make_flexible(std::size_t link);
    void push_faces();
    void pull_forces(double dt);
    double interface_stiffness(const FaceLink &link) const;
    /// The link's own stable step: its face nodes' smallest lumped mass
    /// against the bar stiffness plus interface_stiffness().
    double interface_time_step(const FaceLink &link) const;
    double smallest_face_mass(const FaceLink &link) const;

    dem::Model &model_;
    std::vector<FaceLink> links_;
    std::vector<fem::Bar *> bars_; // distinct bars of the links, in link order (each stepped once)
    std::vector<InterfaceRecord> records_;
    std::vector<std::vector<std::pair<double, double>>> points_; // load points (lateral, weight) a link
    std::vector<FlexibleFace> flexible_; // empty node lists for the flat faces
    std::vector<double> last_u_;
    std::vector<double> last_dem_work_;
    double time_ = 0;
    bool forces_started_ = false;
    Timing timing_;
  };
} // namespace kolsky::coupling
