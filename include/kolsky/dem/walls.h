#pragma once

// Straight walls that translate (platens, bar faces), optionally flexible
// (a bar face that bends), and their particle contacts: where the walls are,
// the candidate particles within the skin, the contact forces (linear
// unbonded contacts of contact_law.h), and the work each wall does.
// doc/model.md 2.3, 3.3.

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

  /// The point of a wall that a particle touches: where it is and how fast it
  /// moves, and, on a flexible wall, the two stations whose linear weights
  /// place it (weights summing to 1; one station past the end stations).
  struct WallPoint
  {
    Vec2 at, velocity;
    std::uint32_t station[2] = {0, 0};
    double weight[2] = {0.0, 0.0};
  };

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

    /// Makes an externally driven wall flexible: beyond its rigid offset, its
    /// points move along the unit vector `direction` by a piecewise-linear
    /// function of the distance s from its end a, given at the ascending
    /// `stations` (s in m, within the wall; the end stations' values hold out
    /// to the wall's ends). The contacts' forces are lumped to the stations
    /// with the same linear weights, so that the work the wall does is
    /// sum_j F_j du_j, the product a deformable body behind it sees at its
    /// own nodes (a bar face whose nodes are the stations).
    void set_profile(std::size_t id, std::vector<double> stations, Vec2 direction);
    bool flexible(std::size_t id) const { return !walls_.at(id).station.empty(); }
    /// The flexible wall's displacements and velocities along its direction at
    /// its stations [m, m/s], set after the drift and before compute_forces.
    void set_profile_state(std::size_t id, const std::vector<double> &u, const std::vector<double> &v);
    /// Force of the particles on the flexible wall lumped to each station,
    /// along its direction, at the last compute_forces [N].
    const std::vector<double> &profile_forces(std::size_t id) const { return walls_.at(id).station_force; }
    /// The point of wall `id` a particle at p touches (the closest point).
    WallPoint contact_point(std::size_t id, Vec2 p) const;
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
      // flexible walls (set_profile); empty for a rigid wall
      Vec2 direction;
      std::vector<double> station, shape_u, shape_v, shape_u_at_forces, station_force, station_force_old;
    };
    /// Where wall w is now (its definition translated by its offset).
    void segment(std::size_t w, Vec2 &a, Vec2 &b) const;
    void contact_force(std::size_t k, Particles &p, double dt, double thickness, double viscous_damping,
                       double &slip_work, double &viscous_work);
    void integrate_work();
    WallPoint flexible_point(const Wall &wall, Vec2 a, Vec2 b, Vec2 p) const;

    std::vector<Wall> walls_;
    // particle-wall contacts, sorted by (wall, particle)
    std::vector<std::uint32_t> wc_wall_, wc_particle_;
    std::vector<double> wc_fs_, wc_fx_, wc_fy_, wc_m_;
    std::vector<Vec2> force_old_; // the wall forces of the previous compute_forces

    friend class Model; // checkpoints
  };
} // namespace kolsky::dem
