#pragma once

// Rigid straight walls that translate (platens, bar faces) and their
// particle contacts: the segments where the walls are, the candidate
// particles within the skin, the contact forces (linear unbonded contacts
// of contact_law.h), and the work each wall does. doc/model.md 2.3, 3.3.

#include <kolsky/dem/particles.h>

#include <cstdint>
#include <string>
#include <vector>

namespace kolsky::dem
{
  enum class WallDrive : std::uint8_t
  {
    prescribed, ///< moves with the velocity given by set_wall_velocity (a platen)
    external,   ///< position and velocity set from outside every step (a bar face)
  };

  /// A rigid straight segment that translates. Its contacts are linear
  /// unbonded contacts with k_n = A E / L, L = R (A = 2 R t), k_s = k_n / ratio.
  struct WallSpec
  {
    Vec2 a, b;                  ///< end points where the wall is defined
    WallDrive drive = WallDrive::prescribed;
    double modulus = 1e9;       ///< E of the wall contact [Pa]
    double stiffness_ratio = 1.0;
    double friction = 0.0;
    std::string name = "wall";
  };

  /// Closest point of segment a-b to p.
  Vec2 closest_on_segment(Vec2 a, Vec2 b, Vec2 p);

  class Walls
  {
  public:
    std::size_t add(const WallSpec &spec);
    std::size_t size() const { return walls_.size(); }
    const WallSpec &spec(std::size_t id) const { return walls_.at(id).spec; }
    void set_velocity(std::size_t id, Vec2 velocity);
    void set_state(std::size_t id, Vec2 offset, Vec2 velocity);
    Vec2 offset(std::size_t id) const { return walls_.at(id).offset; }
    Vec2 velocity(std::size_t id) const { return walls_.at(id).velocity; }
    Vec2 force(std::size_t id) const { return walls_.at(id).force; }
    double moment(std::size_t id, Vec2 point) const;
    double work(std::size_t id) const { return walls_.at(id).work; }
    std::size_t contact_count(std::size_t id) const;

    /// Moves the prescribed walls by dt times their velocity.
    void advance_prescribed(double dt);
    /// Largest distance a wall moved since the last find_candidates [m]
    /// (0 without walls).
    double max_travel() const;
    /// Lists the particles within `reach` of each wall, keeping the shear
    /// force of those listed before; sorted by (wall, particle).
    void find_candidates(const Particles &p, double reach);
    /// Adds the wall contact forces to the particles' forces, sums each
    /// wall's force and moment, and integrates the work of each wall over
    /// the offset it moved since the last call. The slip and dashpot work
    /// is added to `slip_work` and `viscous_work` contact by contact [J].
    void compute_forces(Particles &p, double dt, double thickness, double viscous_damping, double &slip_work,
                        double &viscous_work);
    /// Adds the strain energy of the wall contacts' springs to `strain` [J].
    void add_strain_energy(const Particles &p, double thickness, double &strain) const;
    /// Zeroes every wall's work counter.
    void reset_work();

    /// Number of particle-wall candidates and, of candidate k, the particle,
    /// the wall, and its stiffness sums (k_n + k_s, k_s R^2) for the stable step.
    std::size_t candidate_count() const { return wc_wall_.size(); }
    std::uint32_t candidate_particle(std::size_t k) const { return wc_particle_[k]; }
    std::uint32_t candidate_wall(std::size_t k) const { return wc_wall_[k]; }
    void candidate_stiffness(std::size_t k, const Particles &p, double thickness, double &translational,
                             double &rotational) const;

    std::size_t bytes() const;

  private:
    struct Wall
    {
      WallSpec spec;
      Vec2 offset, velocity;
      Vec2 force;               // on the wall, at the last compute_forces
      Vec2 offset_at_forces;    // offset at the last compute_forces
      double moment_origin = 0; // sum of x_c x f about the origin
      double work = 0;
      double travel = 0;        // distance moved since the last find_candidates
    };
    /// Where wall w is now (its definition translated by its offset).
    void segment(std::size_t w, Vec2 &a, Vec2 &b) const;
    void contact_force(std::size_t k, Particles &p, double dt, double thickness, double viscous_damping,
                       double &slip_work, double &viscous_work);
    void integrate_work();

    std::vector<Wall> walls_;
    // particle-wall contacts, sorted by (wall, particle)
    std::vector<std::uint32_t> wc_wall_, wc_particle_;
    std::vector<double> wc_fs_, wc_fx_, wc_fy_, wc_m_;
    std::vector<Vec2> force_old_; // the wall forces of the previous compute_forces

    friend class Model; // checkpoints
  };
} // namespace kolsky::dem
