// fem::Bar: its settings' names, construction, properties and stable step.
// Mesh and assembly are in bar_assembly.cc, the λmax estimate in
// largest_eigenvalue.cc, stepping, face loads and gauges in bar_stepping.cc.

#include "bar_discretisation.h"

#include <kolsky/core/input_error.h>
#include <kolsky/fem/largest_eigenvalue.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace kolsky::fem
{
  using dealii::Vector;

  // ------------------------------------------------------------ enum names
  namespace
  {
    // One table per enum gives both directions and the error's list of names.
    template <class E>
    struct Name
    {
      const char *text;
      E value;
    };

    template <class E, std::size_t N>
    E parse_name(const std::string &name, const Name<E> (&names)[N], const char *what)
    {
      std::string expected;
      for (const Name<E> &n : names)
        {
          if (name == n.text)
            return n.value;
          expected += (expected.empty() ? "" : ", ") + std::string(n.text);
        }
      throw std::invalid_argument("unknown " + std::string(what) + " '" + name + "' (" + expected + ")");
    }

    template <class E, std::size_t N>
    std::string name_of(E value, const Name<E> (&names)[N])
    {
      for (const Name<E> &n : names)
        if (n.value == value)
          return n.text;
      throw std::logic_error("an enum value without a name");
    }

    constexpr Name<BarModel> bar_models[] = {
      {"fem1d", BarModel::fem1d}, {"fem2d", BarModel::fem2d}, {"axisymmetric", BarModel::axisymmetric}};
    constexpr Name<CrossSection> cross_sections[] = {{"strip", CrossSection::strip}, {"round", CrossSection::round}};
    constexpr Name<EndCondition> end_conditions[] = {
      {"free", EndCondition::free}, {"fixed", EndCondition::fixed}, {"dashpot", EndCondition::dashpot}};
    constexpr Name<StiffnessOperator> stiffness_operators[] = {{"auto", StiffnessOperator::automatic},
                                                               {"sparse matrix", StiffnessOperator::sparse_matrix},
                                                               {"matrix-free", StiffnessOperator::matrix_free}};
  } // namespace

  BarModel parse_bar_model(const std::string &name) { return parse_name(name, bar_models, "bar model"); }
  CrossSection parse_cross_section(const std::string &name)
  {
    return parse_name(name, cross_sections, "cross-section");
  }
  EndCondition parse_end_condition(const std::string &name)
  {
    return parse_name(name, end_conditions, "end condition");
  }
  StiffnessOperator parse_stiffness_operator(const std::string &name)
  {
    return parse_name(name, stiffness_operators, "stiffness operator");
  }
  std::string to_string(BarModel m) { return name_of(m, bar_models); }
  std::string to_string(CrossSection c) { return name_of(c, cross_sections); }
  std::string to_string(EndCondition e) { return name_of(e, end_conditions); }
  std::string to_string(StiffnessOperator o) { return name_of(o, stiffness_operators); }

  // `kolsky bench fem` (400 cells along a 1.5 m bar, 8 across in 2D; table
  // in examples/wave-fidelity/README.md) measured the cell loop faster for
  // every model and order but one: 1.6-2.2x for fem1d p = 2..4, 1.9-3.7x
  // for the 2D models, the same ranking at 100 cells and with two threads.
  // Its element matrices stay in cache while the sparse product streams a
  // value and a column index for each of its entries. fem1d p = 1 is a tie
  // (1.0-1.4x): the tridiagonal matrix is hardly more work than the loop,
  // and there the cell loop's better round-off under a rigid axial shift
  // (CellStiffness) decides. So no model or order picks the sparse matrix.
  StiffnessOperator preferred_stiffness_operator(BarModel, unsigned)
  {
    return StiffnessOperator::matrix_free;
  }

  BarCellCount bar_cell_count(const BarSettings &s)
  {
    BarCellCount count;
    count.along = std::max(1.0, std::round(s.length / s.element_size));
    if (s.model != BarModel::fem1d)
      {
        const double width = s.model == BarModel::axisymmetric ? 0.5 * s.diameter : s.diameter;
        count.across = s.lateral_cells > 0 ? double(s.lateral_cells) : std::max(1.0, std::round(width / s.element_size));
      }
    return count;
  }

  // ------------------------------------------------------------------- Bar
  namespace
  {
    void check_settings(const BarSettings &s)
    {
      auto fail = [&](const std::string &what) { throw std::invalid_argument("bar '" + s.name + "': " + what); };
      if (s.degree < 1 || s.degree > 4)
        fail("element order must be 1..4");
      if (!(s.length > 0.0 && s.diameter > 0.0 && s.element_size > 0.0 && s.youngs_modulus > 0.0 && s.density > 0.0))
        fail("length, diameter, element size, Young's modulus and density must be positive");
      if (!(s.poisson_ratio > -1.0 && s.poisson_ratio < 0.5))
        fail("Poisson ratio must lie in (-1, 0.5)");
      if (s.model == BarModel::axisymmetric && s.cross_section == CrossSection::strip)
        fail("the axisymmetric bar is round; the strip convention needs fem1d or fem2d");
      if (s.cross_section == CrossSection::strip && !(s.thickness > 0.0))
        fail("the strip convention needs a positive thickness");
      if (!(s.safety_factor > 0.0 && s.safety_factor <= 1.0))
        fail("the safety factor must lie in (0, 1]");
      // deal.II counts cells in unsigned int.
      if (!(bar_cell_count(s).total() < double(std::numeric_limits<unsigned>::max())))
        fail("the element size " + std::to_string(s.element_size) + " m gives " +
             std::to_string(bar_cell_count(s).total()) + " cells, more than a mesh can count");
    }
  } // namespace

  Bar::Bar(const BarSettings &s) : settings_(s)
  {
    check_settings(s);
    mesh_ = discretise(s);
    state_ = std::make_unique<BarState>(mesh_->mass.size(), mesh_->faces);
  }

  Bar::~Bar() = default;

  double Bar::area() const { return mesh_->area; }
  std::string Bar::cross_section_description() const
  {
    std::ostringstream o;
    o.precision(6);
    if (settings_.model == BarModel::axisymmetric || settings_.cross_section == CrossSection::round)
      o << "round (A = pi d^2/4 = " << area() << " m^2)";
    else
      o << "strip (A = d t = " << area() << " m^2)";
    if (settings_.model == BarModel::fem2d)
      o << ", strip thickness " << strip_thickness() << " m";
    return o.str();
  }
  double Bar::strip_thickness() const { return mesh_->thickness; }
  double Bar::c0() const { return std::sqrt(settings_.youngs_modulus / settings_.density); }
  double Bar::impedance() const { return settings_.density * c0() * area(); }
  double Bar::total_mass() const { return mesh_->total_mass; }
  unsigned Bar::n_dofs() const { return mesh_->mass.size(); }
  unsigned Bar::n_cells() const { return mesh_->n_cells; }
  StiffnessOperator Bar::stiffness_operator() const { return mesh_->stiffness_operator; }
  std::array<double, 2> Bar::cell_size() const { return mesh_->h; }

  // ------------------------------------------------------------- time step
  double Bar::largest_eigenvalue() const
  {
    if (lambda_max_ < 0.0)
      lambda_max_ = largest_eigenvalue_estimate(
        [this](const Vector<double> &src, Vector<double> &dst) { mesh_->apply_stiffness(src, dst); }, mesh_->mass,
        mesh_->constrained);
    return lambda_max_;
  }
  double Bar::critical_time_step() const { return 2.0 / std::sqrt(largest_eigenvalue()); }
  double Bar::stable_time_step() const { return settings_.safety_factor * critical_time_step(); }

  void Bar::set_time_step(double dt)
  {
    const double stable = stable_time_step();
    if (!(dt > 0.0) || dt > stable)
    {
      std::ostringstream o;
      o.precision(6);
      o << "bar '" << name() << "' (" << to_string(settings_.model) << ", p = " << settings_.degree
        << ", h = " << mesh_->h[0] << " m): the requested time step " << dt
        << " s is above its stable step " << stable << " s (safety " << settings_.safety_factor
        << " x 2/sqrt(lambda_max(M^-1 K)) = " << critical_time_step() << " s)";
      throw core::InputError(o.str());
    }
    dt_ = dt;
  }

  void Bar::check_face(unsigned face) const
  {
    if (face > 1)
      throw std::out_of_range("bar face index must be 0 (x = 0) or 1 (x = length)");
  }

  // ------------------------------------------------- state (tests, analysis)
  dealii::Vector<double> &Bar::displacement() { return state_->u; }
  dealii::Vector<double> &Bar::velocity() { return state_->v; }
  const dealii::Vector<double> &Bar::displacement() const { return state_->u; }
  const dealii::Vector<double> &Bar::velocity() const { return state_->v; }
  const dealii::Vector<double> &Bar::lumped_mass() const { return mesh_->mass; }
  void Bar::apply_stiffness(const Vector<double> &src, Vector<double> &dst) const { mesh_->apply_stiffness(src, dst); }
  std::array<double, 2> Bar::dof_point(unsigned i) const { return mesh_->points.at(i); }
  unsigned Bar::dof_component(unsigned i) const { return mesh_->component.at(i); }
  bool Bar::dof_constrained(unsigned i) const { return mesh_->constrained.at(i); }
  std::vector<double> Bar::nodal_axial_strain() const { return mesh_->nodal_axial_strain(state_->u); }

  io::PointCloud Bar::field_cloud(double x0) const
  {
    const std::vector<double> strain = nodal_axial_strain();
    io::PointCloud cloud;
    std::vector<double> u, v, eps, sigma;
    for (unsigned i = 0; i < n_dofs(); ++i)
      if (dof_component(i) == 0)
        {
          const auto point = dof_point(i);
          cloud.x.push_back(x0 + point[0]);
          cloud.y.push_back(point[1]);
          u.push_back(state_->u[i]);
          v.push_back(state_->v[i]);
          eps.push_back(strain[i]);
          sigma.push_back(settings_.youngs_modulus * strain[i]);
        }
    cloud.scalars = {{"axial_displacement", u}, {"axial_velocity", v}, {"axial_strain", eps}, {"axial_stress", sigma}};
    return cloud;
  }
} // namespace kolsky::fem
