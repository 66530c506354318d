#pragma once

#include <kolsky/fem/face_trace.h>
#include <kolsky/fem/pulse.h>
#include <kolsky/io/vtu.h>

#include <deal.II/lac/vector.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace kolsky::core
{
  class BinaryWriter;
  class BinaryReader;
} // namespace kolsky::core

namespace kolsky::fem
{
  /// The three bar discretisations (doc/model.md 3.1).
  enum class BarModel
  {
    fem1d,       ///< elementary rod, 1D mesh, cross-section A
    fem2d,       ///< plane-stress strip, width = diameter, thickness t
    axisymmetric ///< round bar in r-z (Pochhammer-Chree dispersion)
  };
  /// `strip`: A = d t. `round`: A = π d²/4 (for fem2d the strip then gets the
  /// equivalent thickness t = π d / 4; axisymmetric is always round).
  enum class CrossSection
  {
    strip,
    round
  };
  /// What an end of the bar does when no pulse is applied to it.
  enum class EndCondition
  {
    free,   ///< traction free: reflects a compressive pulse as tension
    fixed,  ///< axial displacement held at zero
    dashpot ///< non-reflecting: impedance-matched dashpots (see BarSettings)
  };

  /// How K u is computed: from the sparse matrix assembled once, or cell by
  /// cell from the element matrices (CellStiffness); `automatic` takes the one
  /// preferred_stiffness_operator() names.
  enum class StiffnessOperator
  {
    automatic,
    sparse_matrix,
    matrix_free
  };

  BarModel parse_bar_model(const std::string &name);       ///< "fem1d", "fem2d", "axisymmetric"
  CrossSection parse_cross_section(const std::string &name); ///< "strip", "round"
  EndCondition parse_end_condition(const std::string &name); ///< "free", "fixed", "dashpot"
  /// "auto", "sparse matrix", "matrix-free"
  StiffnessOperator parse_stiffness_operator(const std::string &name);
  std::string to_string(BarModel m);
  std::string to_string(CrossSection c);
  std::string to_string(EndCondition e);
  std::string to_string(StiffnessOperator o);
  /// The operator `kolsky bench fem` measured faster for the model and order.
  StiffnessOperator preferred_stiffness_operator(BarModel model, unsigned degree);

  struct BarSettings
  {
    std::string name = "bar"; ///< named in messages ("incident", "transmitted", ...)
    BarModel model = BarModel::fem1d;
    CrossSection cross_section = CrossSection::round;
    double length = 1.5;      ///< m
    double diameter = 0.05;   ///< m (fem2d: width of the strip)
    double thickness = 0.015; ///< m, strip thickness t for the `strip` convention
    double youngs_modulus = 210e9; ///< Pa
    double density = 7800.0;       ///< kg/m³
    double poisson_ratio = 0.3;
    unsigned degree = 1;          ///< element order p = 1..4 (Gauss-Lobatto nodes)
    double element_size = 2.5e-3; ///< m, target edge length of the elements
    /// Cells across the width (fem2d) or radius (axisymmetric); 0: from element_size.
    unsigned lateral_cells = 0;
    /// x = 0 (the loaded end) and x = length.
    EndCondition end_condition[2] = {EndCondition::free, EndCondition::dashpot};
    /// 2D dashpots: the normal coefficient per unit area is ρ c0 ("bar": the
    /// exact impedance of the fundamental bar mode at low frequency) or ρ c_P
    /// (classic Lysmer-Kuhlemeyer for body waves); the tangential one is ρ c_S.
    bool dashpot_uses_p_wave_speed = false;
    double safety_factor = 0.9; ///< dt_stable = safety × 2 / sqrt(λmax(M⁻¹K))
    /// The loaded end becomes a dashpot when its pulse is over (doc/model.md 3.1).
    bool loaded_end_absorbs_after_pulse = true;
    StiffnessOperator stiffness_operator = StiffnessOperator::automatic;
  };

  /// The cells of the mesh a bar's settings give, counted in double: a size
  /// far too small for the bar shows as the count it asks for instead of
  /// wrapping the mesh's unsigned count. `across` is the cells across the
  /// width (fem2d) or the radius (axisymmetric), 1 for fem1d.
  struct BarCellCount
  {
    double along = 1, across = 1;
    double total() const { return along * across; }
  };
  BarCellCount bar_cell_count(const BarSettings &settings);

  /// The largest mesh a parameter file may ask of a bar (about 1 kB of
  /// memory a cell with its dofs at order 1, more at higher orders).
  inline constexpr double max_bar_cells = 1e7;
  /// The fewest cells along a bar a parameter file may ask for: a coarser
  /// mesh runs, but its waves and gauge readings mean nothing.
  inline constexpr double min_bar_cells_along = 4;

  /// Energies of a bar, J. The balance strain + kinetic + dashpot_absorbed =
  /// external_work holds to O(dt²) (velocity Verlet).
  struct BarEnergy
  {
    double kinetic = 0.0;
    double strain = 0.0;
    double dashpot_absorbed = 0.0; ///< work taken out by the dashpots so far (>= 0)
    double external_work = 0.0;    ///< work done on the bar by pulses and face forces
    double total() const { return kinetic + strain; }
  };

  class BarDiscretisation;
  struct BarState;

  /// One explicit FE bar: a deal.II mesh along x in [0, length] (2D: y across
  /// the strip in [-d/2, d/2], or r in [0, d/2] for the axisymmetric bar, with
  /// u_r = 0 on the axis), FE_Q of order p on Gauss-Lobatto points, diagonal
  /// mass (Gauss-Lobatto nodal quadrature; HRZ-scaled diagonal in the
  /// axisymmetric cells touching the axis, where r = 0 would give the nodes no
  /// mass), stiffness integrated once with Gauss quadrature into a sparse
  /// matrix or into the element matrices of a matrix-free CellStiffness.
  ///
  /// Time stepping is velocity Verlet, split so that a coupling can interleave
  /// its own steps (doc/model.md 3.3):
  ///     bar.half_kick(dt);          // v += dt/2 a            (opening kick)
  ///     bar.drift(dt);              // u += dt v, time += dt
  ///     ... read face positions, compute contact forces,
  ///         bar.add_face_force(...)  ...
  ///     bar.compute_forces(t + dt); // internal, pulse, external face forces
  ///     bar.half_kick(dt);          // closing kick, dashpots implicit
  /// The first half_kick after compute_forces is the closing one: the dashpot
  /// forces -C v enter it trapezoidally, v = (v + dt/2 M⁻¹ f) / (1 + dt/2 M⁻¹ C)
  /// (C diagonal), which is unconditionally stable for the dashpot. step() does
  /// the four calls. Before the first step, set_time_step() and initialize().
  ///
  /// Forces and displacements are axial along +x; a compressive pulse pushes
  /// the x = 0 face in +x; strains are engineering strains, tension positive.
  class Bar
  {
  public:
    explicit Bar(const BarSettings &settings);
    ~Bar();
    Bar(const Bar &) = delete;
    Bar &operator=(const Bar &) = delete;

    const BarSettings &settings() const { return settings_; }
    const std::string &name() const { return settings_.name; }
    /// Cross-section area, m²; its convention in words ("round (A = pi d^2/4)").
    double area() const;
    std::string cross_section_description() const;
    /// Out-of-plane thickness of the fem2d strip (t, or π d / 4 for `round`), m.
    double strip_thickness() const;
    double c0() const;        ///< sqrt(E / ρ), m/s
    double impedance() const; ///< ρ c0 A, kg/s
    double total_mass() const;

    unsigned n_dofs() const;
    unsigned n_cells() const;
    /// The operator in use: sparse_matrix or matrix_free, never automatic.
    StiffnessOperator stiffness_operator() const;
    /// Element edge lengths actually used, m (axial, lateral).
    std::array<double, 2> cell_size() const;

    // ---------------------------------------------------------------- time step
    /// 2 / sqrt(λmax(M⁻¹K)) with λmax from largest_eigenvalue_estimate()
    /// (Lanczos plus the Ritz residual, so the estimate errs high), s.
    /// Computed on first use.
    double critical_time_step() const;
    double largest_eigenvalue() const;
    /// safety_factor × critical_time_step().
    double stable_time_step() const;
    /// Sets dt; core::InputError naming the bar and both numbers when it is
    /// above stable_time_step(). A coupling with stiffer parts passes its own
    /// smaller dt here.
    void set_time_step(double dt);
    /// Sets dt without the stability check: only for studies of the scheme at
    /// its exact limit (Courant number 1 of the p = 1 rod, where the Lanczos
    /// estimate, which errs high, would refuse it).
    void set_time_step_unchecked(double dt) { dt_ = dt; }
    double time_step() const { return dt_; }

    // ---------------------------------------------------------------- loading
    /// Applies the pressure history σ(t) (compression positive) uniformly on
    /// the end face `face` (0: x = 0, 1: x = length). The load enters as its
    /// mean over [t - dt, t + dt]. After pulse.end_time() the face becomes a
    /// dashpot when loaded_end_absorbs_after_pulse, else its end condition.
    void set_pulse(unsigned face, std::shared_ptr<const Pulse> pulse);

    // ----------------------------------------------------------- time stepping
    /// Computes the accelerations at the current state and time t (t = time()).
    void initialize(double t = 0.0);
    void half_kick(double dt);
    void drift(double dt);
    /// Forces at time t on the current displacements: -K u, the pulse, the
    /// face forces added since the last call (then cleared). Dashpots enter in
    /// the closing half_kick.
    void compute_forces(double t);
    /// One full velocity-Verlet step of time_step().
    void step();
    double time() const { return time_; }

    // ---------------------------------------------------------- end-face API
    /// The end face's nodes, areas and shape functions: what spreads a face
    /// force to the nodes and reads the face's motion back (0: x = 0, 1: x = length).
    const FaceTrace &face_trace(unsigned face) const;
    /// Nodes of an end face, ordered by lateral coordinate (one node for fem1d).
    unsigned face_n_nodes(unsigned face) const;
    /// The face node's lumped mass (axial component), kg.
    double face_node_mass(unsigned face, unsigned k) const;
    /// The share of the face area a node carries, m² (sums to area()).
    double face_node_area(unsigned face, unsigned k) const;
    /// Axial displacement of a face node, m, and its axial velocity, m/s.
    double face_node_displacement(unsigned face, unsigned k) const;
    double face_node_velocity(unsigned face, unsigned k) const;
    /// Area-weighted mean axial displacement of the face.
    double face_mean_displacement(unsigned face) const;
    /// Adds an axial force F (N, +x) acting at lateral coordinate `lateral`
    /// (y or r; ignored for fem1d) of the face, distributed to the face nodes
    /// with face_trace(face).shape_values(lateral). It enters the next
    /// compute_forces() and is then cleared.
    void add_face_force(unsigned face, double lateral, double force);
    /// Adds F distributed as a uniform pressure F / A over the face.
    void add_face_uniform_force(unsigned face, double force);
    /// The face's axial force of the last compute_forces() from external face
    /// forces and the pulse (N, +x), for interface bookkeeping.
    double face_applied_force(unsigned face) const;

    // ---------------------------------------------------------------- gauges
    /// A gauge at axial position x and lateral coordinate (y or r); the shape
    /// function weights are precomputed here. `name` appears in the error
    /// for a point outside the bar. Returns its index.
    unsigned add_gauge(const std::string &name, double x, double lateral = 0.0);
    unsigned n_gauges() const;
    double gauge_strain(unsigned g) const;       ///< ∂u_x/∂x at the point
    double gauge_displacement(unsigned g) const; ///< u_x at the point, m
    double gauge_velocity(unsigned g) const;     ///< axial velocity at the point, m/s

    // ---------------------------------------------------------------- energy
    BarEnergy energy() const;
    /// The quadratic form velocity Verlet conserves exactly for a free linear
    /// system: ½ vᵀMv + ½ uᵀKu - dt²/8 (Ku)ᵀM⁻¹(Ku).
    double shadow_energy() const;

    // ------------------------------------------------- state (tests, analysis)
    dealii::Vector<double> &displacement();
    dealii::Vector<double> &velocity();
    const dealii::Vector<double> &displacement() const;
    const dealii::Vector<double> &velocity() const;
    const dealii::Vector<double> &lumped_mass() const;
    /// dst = K src.
    void apply_stiffness(const dealii::Vector<double> &src, dealii::Vector<double> &dst) const;
    /// Support point (x, y-or-r) and vector component (0 axial, 1 lateral) of a dof.
    std::array<double, 2> dof_point(unsigned i) const;
    unsigned dof_component(unsigned i) const;
    /// Axial strain du_x/dx at each dof's node (the mean over the cells that
    /// share it; 0 at lateral dofs), tension positive: the field a snapshot
    /// of the bar shows.
    std::vector<double> nodal_axial_strain() const;
    /// The bar's nodes (the axial dofs' points, x shifted by `x0`) with
    /// axial_displacement (m), axial_velocity (m/s), axial_strain and
    /// axial_stress = E axial_strain (Pa, tension positive, the stress a
    /// gauge reads): a snapshot's point cloud.
    io::PointCloud field_cloud(double x0) const;
    /// Dofs held at zero (u_r on the axis, fixed ends).
    bool dof_constrained(unsigned i) const;

    // ------------------------------------------------------------ checkpoints
    /// What the bar's future depends on beyond its settings: the nodal
    /// vectors, the end faces' pending loads and energy bookkeeping, the
    /// step and the clock. Pulses and gauges are the caller's, set again on
    /// a bar built from the same settings.
    void save_state(core::BinaryWriter &out) const;
    /// Restores save_state() into a bar built from the same settings;
    /// core::InputError when the sizes differ.
    void restore_state(core::BinaryReader &in);

  private:
    void check_face(unsigned face) const;
    BarSettings settings_;
    std::unique_ptr<BarDiscretisation> mesh_; // mesh and assembly, fixed once built
    std::unique_ptr<BarState> state_;         // what the time loop advances
    mutable double lambda_max_ = -1.0;        // computed on first use
    double dt_ = 0.0;
    double time_ = 0.0;
  };
} // namespace kolsky::fem
