#pragma once

// A particle bar (doc/model.md 3.2): equal bonded disks in square packing,
// a strip of width equal to the bar diameter and the specimen's thickness,
// with unbreakable bonds and frictionless contacts, as the paper's PFC bars.
// Its topology is fixed, so it needs no neighbour search: each disk is joined
// to its four lattice neighbours, and the pair law is the DEM contact law
// (contact_law.h) linearised about the packing (the pair normals stay along
// the lattice axes; strains in a bar are of order 1e-3). The contact part
// keeps its no-tension switch, so the bar is stiffer in compression than in
// tension (SquareLattice::axial_wave_speed).
//
// Time stepping is leapfrog (velocity Verlet with the two half kicks of
// consecutive steps merged): velocities are held half a step ahead of the
// displacements, and one step is a single sweep along the bar that drifts a
// column, computes the forces of the column behind it and kicks it, reading
// and writing each particle once. Columns that no wave has reached (all
// zero, with zero neighbours) are skipped; their state would stay exactly
// zero, so skipping changes no bit.

#include <kolsky/dem/square_lattice.h>
#include <kolsky/io/vtu.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace kolsky::core
{
  class BinaryWriter;
  class BinaryReader;
} // namespace kolsky::core

namespace kolsky::dem
{
  struct ParticleBarSettings
  {
    std::string name = "bar";      ///< named in messages ("incident", "transmitted", ...)
    double length = 1.5;           ///< m
    double width = 0.05;           ///< m, the strip width (the bar diameter)
    double thickness = 0.015;      ///< m, out-of-plane thickness t
    double radius = 1e-4;          ///< m, the disks' radius asked for
    double density = 9931;         ///< kg/m^3 of the disks (packed bar: pi/4 of it)
    double contact_modulus = 210e9;  ///< E_c, Pa
    double bond_modulus = 210e9;     ///< Ebar_c, Pa
    double bond_stiffness_ratio = 2.5; ///< kbar_n / kbar_s
    /// Dashpots on the column at x = length (else it is free).
    bool far_end_dashpot = true;
    /// The loaded column (x = 0) becomes a dashpot once its pulse is over.
    bool loaded_end_absorbs_after_pulse = true;
    double safety_factor = 0.9; ///< dt_stable = safety x 2 / omega_max of the lattice
    unsigned threads = 1;
  };

  /// How the disks fill the strip: a whole number of rows across the width and
  /// of columns along the length. A radius that does not divide the width a
  /// whole number of times is rounded to the nearest that does, and `note`
  /// says so; the length is then the nearest whole number of columns.
  struct ParticleBarLayout
  {
    unsigned columns = 0, rows = 0;
    double radius = 0; ///< m, the radius in use
    double length = 0; ///< m, columns x 2 radius
    std::string note;  ///< empty, or one sentence on the rounding
  };
  /// core::InputError naming the bar when the counts are below 2 or the bar
  /// would hold more than 5e8 disks.
  ParticleBarLayout particle_bar_layout(const ParticleBarSettings &settings);

  /// Energies of a particle bar, J. The kinetic energy is leapfrog's,
  /// m v(n - 1/2).v(n + 1/2) / 2 summed over the disks (I omega(n - 1/2) omega(n + 1/2) / 2
  /// for the rotations), which differs from m v(n)^2 / 2 by dt^2/8 m a^2 (a
  /// fraction (omega dt)^2 / 8 of it) and with which the balance
  /// kinetic + strain + dashpot_absorbed = external_work holds to round-off
  /// for the bonds; the contacts' no-tension switch adds an O(dt^2) term
  /// where a contact opens or closes within a step.
  struct ParticleBarEnergy
  {
    double kinetic = 0, strain = 0;
    double dashpot_absorbed = 0; ///< work taken out by the end dashpots (>= 0), J
    double external_work = 0;    ///< work of the pulse and the end forces on the bar, J
    double total() const { return kinetic + strain; }
  };

  /// A measurement circle: the disks whose centres lie within its radius.
  struct ParticleBarGauge
  {
    std::string name;
    double x = 0, y = 0, radius = 0;
    std::vector<std::uint32_t> members;
  };

  class ParticleBar
  {
  public:
    explicit ParticleBar(const ParticleBarSettings &settings);

    const ParticleBarSettings &settings() const { return settings_; }
    const std::string &name() const { return settings_.name; }
    const ParticleBarLayout &layout() const { return layout_; }
    unsigned columns() const { return layout_.columns; }
    unsigned rows() const { return layout_.rows; }
    std::size_t particle_count() const { return std::size_t(layout_.columns) * layout_.rows; }
    double radius() const { return layout_.radius; }
    double length() const { return layout_.length; }
    double area() const { return settings_.width * settings_.thickness; } ///< m^2
    double particle_mass() const { return lattice_.mass; }
    const SquareLattice &lattice() const { return lattice_; }
    double total_mass() const { return lattice_.mass * double(particle_count()); }
    /// Effective density of the packed strip, m / (2r)^2 t, kg/m^3.
    double bulk_density() const;
    /// Index of the disk in column c (x = r + 2 r c) and row j (y = -w/2 + r + 2 r j).
    std::size_t index(unsigned column, unsigned row) const { return std::size_t(column) * layout_.rows + row; }
    double site_x(unsigned column) const { return layout_.radius * (1.0 + 2.0 * column); }
    double site_y(unsigned row) const { return -0.5 * settings_.width + layout_.radius * (1.0 + 2.0 * row); }

    // ---- time step ------------------------------------------------------
    double critical_time_step() const { return critical_dt_; } ///< 2 / SquareLattice::largest_frequency(), s
    double stable_time_step() const { return settings_.safety_factor * critical_time_step(); }
    /// core::InputError naming the bar and both numbers above stable_time_step().
    /// After initialize(), a new step takes effect from the next step on as
    /// in velocity Verlet (the half-step velocities are re-centred on it), so
    /// that a run can change its step between phases.
    void set_time_step(double dt);
    /// Sets dt without the check: for a coupling that has checked the common
    /// step itself, and for studies of the scheme at and beyond its limit.
    void set_time_step_unchecked(double dt);
    double time_step() const { return dt_; }
    void set_threads(unsigned threads) { settings_.threads = threads == 0 ? 1 : threads; }

    // ---- loading --------------------------------------------------------
    /// The stress history at x = 0, compression positive, as its mean over a
    /// time window [t0, t1] (Pa): each disk of column 0 gets mean x 2 r t in
    /// +x. After `end_time` the column becomes a dashpot when
    /// loaded_end_absorbs_after_pulse.
    void set_pulse(std::function<double(double, double)> mean_stress, double end_time);
    /// Adds a force (N) and a moment (N m) on a disk of an end column for the
    /// step in progress (see step()); it enters that step's kick and the
    /// external work.
    void add_end_force(std::size_t particle, double fx, double fy, double moment = 0.0);

    // ---- time stepping --------------------------------------------------
    /// Sets the time and the opening half kick from the forces now (the
    /// pulse at t). Call after set_time_step().
    void initialize(double t = 0.0);
    /// One step of time_step(). `at_end_columns`, when given, runs once the
    /// end columns have moved to their new positions and before their forces
    /// are summed: a coupling computes its contact forces there and passes
    /// them with add_end_force().
    void step(const std::function<void()> &at_end_columns = {});
    double time() const { return time_; }
    std::uint64_t step_count() const { return steps_; }
    /// Columns the last step computed (the rest held no motion), for cost reports.
    std::size_t active_columns() const { return active_columns_; }
    /// Disk steps computed so far: the active columns' disks summed over the steps.
    std::uint64_t particle_steps() const { return particle_steps_; }
    /// Sweep every column, reached or not (for the test that skipping changes nothing).
    void set_skip_quiet_columns(bool skip) { skip_quiet_ = skip; }

    // ---- state ------------------------------------------------------------
    /// Displacement from the lattice site (m), rotation (rad), and velocity
    /// half a step ahead (m/s, rad/s).
    const std::vector<double> &ux() const { return ux_; }
    const std::vector<double> &uy() const { return uy_; }
    const std::vector<double> &rotation() const { return th_; }
    const std::vector<double> &vx_half() const { return vx_; }
    const std::vector<double> &vy_half() const { return vy_; }
    const std::vector<double> &omega_half() const { return om_; }
    /// Velocity of a disk at the current time (the half-step velocity less
    /// half a step of its forces), m/s.
    std::array<double, 2> velocity(std::size_t particle) const;

    // ---- gauges -----------------------------------------------------------
    /// A measurement circle at (x, y) of radius `radius`; core::InputError
    /// naming the gauge when it holds no disk or leaves the bar.
    unsigned add_gauge(const std::string &name, double x, double y, double radius);
    unsigned n_gauges() const { return unsigned(gauges_.size()); }
    const ParticleBarGauge &gauge(unsigned g) const { return gauges_.at(g); }
    /// Axial strain du_x/dx, least squares over the circle's disks (tension positive).
    double gauge_strain(unsigned g) const;
    /// Axial stress of the circle, (1/V) sum over its disks of branch x force
    /// (tension positive), V the lattice cells' volume (2r)^2 t each, Pa.
    double gauge_stress(unsigned g) const;
    /// The same stress of every disk alone, (1/V) branch x force over its
    /// own cell V = (2r)^2 t, Pa, by disk index (a snapshot's field).
    std::vector<double> axial_stress() const;
    /// The disks where they are now (the bar's x = 0 end at global `x0`)
    /// with radius (m), axial_displacement (m), axial_velocity (m/s) and
    /// axial_stress (Pa, tension positive): a snapshot's point cloud.
    io::PointCloud field_cloud(double x0) const;
    /// Mean axial velocity of the circle's disks, m/s.
    double gauge_velocity(unsigned g) const;

    // ---- energy -----------------------------------------------------------
    ParticleBarEnergy energy() const;
    /// Memory held by the bar's arrays, bytes.
    std::size_t bytes() const;

    // ---- checkpoints ------------------------------------------------------
    /// What the bar's future depends on beyond its settings: the disks'
    /// motion, the end columns' forces and work, the step, the clock, the
    /// step counters and the columns reached. The pulse and the gauges are
    /// the caller's, set again on a bar built from the same settings.
    void save_state(core::BinaryWriter &out) const;
    /// Restores save_state() into a bar built from the same settings;
    /// core::InputError when the sizes differ.
    void restore_state(core::BinaryReader &in);

  private:
    struct Force
    {
      double fx = 0, fy = 0, m = 0;
    };
    /// What an end column carries besides the lattice: the forces added for
    /// the step in progress, those of the last step (for the trapezoidal
    /// work), its dashpot forces and integer-time velocities, and the work
    /// done on it so far.
    struct EndColumn
    {
      explicit EndColumn(std::size_t rows)
        : fx(rows), fy(rows), m(rows), last_fx(rows), last_fy(rows), last_m(rows), dash_fx(rows), dash_fy(rows),
          vx(rows), vy(rows)
      {}
      std::vector<double> fx, fy, m, last_fx, last_fy, last_m, dash_fx, dash_fy, vx, vy;
      double work = 0, absorbed = 0;
    };
    Force lattice_force(unsigned column, unsigned row) const;
    bool is_dashpot(unsigned end, double t) const;
    double pulse_force(double t) const; // per disk of column 0, +x
    std::array<double, 2> dashpot_coefficients(unsigned end, unsigned row) const;
    void retime(double dt);
    void drift_column(std::size_t c);
    template <bool Add>
    void horizontal_pairs(std::size_t c, double *fx, double *fy, double *fm, double *cx, double *cy, double *cm) const;
    struct VerticalBuffers
    {
      double *below_x, *below_y, *below_m, *above_x, *above_y, *above_m;
    };
    void vertical_pairs(std::size_t c, VerticalBuffers &buf, double *fx, double *fy, double *fm) const;
    void kick_column(std::size_t c, double t, const double *fx, const double *fy, const double *fm);
    void sweep(std::size_t first, std::size_t last, double t, std::vector<double> &scratch);

    ParticleBarSettings settings_;
    ParticleBarLayout layout_;
    SquareLattice lattice_;
    double critical_dt_ = 0;
    std::vector<double> ux_, uy_, th_, vx_, vy_, om_;
    std::vector<EndColumn> end_; // x = 0, x = length
    std::function<double(double, double)> pulse_;
    double pulse_end_ = 0;
    double dt_ = 0, time_ = 0;
    bool started_ = false; // initialize() has run
    std::uint64_t steps_ = 0, particle_steps_ = 0;
    // columns from each end that may hold motion; the rest are exactly zero
    std::size_t reach_[2] = {0, 0};
    std::size_t active_columns_ = 0;
    bool skip_quiet_ = true;
    std::vector<std::uint8_t> drifted_;
    std::vector<std::vector<double>> scratch_;
    std::vector<ParticleBarGauge> gauges_;
  };
} // namespace kolsky::dem
