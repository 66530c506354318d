#include <kolsky/core/input_error.h>
#include <kolsky/fem/bar.h>
#include <kolsky/fem/cell_stiffness.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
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
  // in examples/bar-convergence/README.md) measured the cell loop faster for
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

  // ------------------------------------------------------- implementation data
  /// Everything the time loop needs, free of the mesh dimension; the
  /// dimension-dependent part only builds it (and locates gauges).
  class BarImplBase
  {
  public:
    virtual ~BarImplBase() = default;

    struct Stencil
    {
      std::vector<unsigned> dofs;
      std::vector<double> value, dx; // shape value and x-derivative of the axial component
    };
    struct FaceSegment
    {
      std::vector<double> s;      // lateral coordinates of the segment's nodes
      std::vector<unsigned> node; // face node index of each
    };
    struct Face
    {
      double x = 0.0;
      std::vector<unsigned> axial_dof, lateral_dof; // lateral_dof: numbers::invalid for fem1d
      std::vector<double> lateral, area, damp_axial, damp_lateral;
      std::vector<FaceSegment> segments;
      std::vector<double> pending, applied; // axial external force per node, N
      std::shared_ptr<const Pulse> pulse;
      double applied_total = 0.0;
      // energy bookkeeping: per node, the last step's axial displacement
      // increment, external force and dashpot forces (axial, lateral)
      std::vector<double> du_axial, du_lateral, fext_prev, fd_axial_prev, fd_lateral_prev;
    };

    virtual Stencil locate(double x, double lateral) const = 0;

    /// dst = K src with the operator in use.
    void apply_stiffness(const Vector<double> &src, Vector<double> &dst) const
    {
      if (stiffness_operator == StiffnessOperator::matrix_free)
        cell_K.vmult(dst, src);
      else
        K.vmult(dst, src);
    }

    StiffnessOperator stiffness_operator = StiffnessOperator::sparse_matrix;
    dealii::SparsityPattern sparsity; // sparse_matrix only
    dealii::SparseMatrix<double> K;
    CellStiffness cell_K; // matrix_free only
    Vector<double> u, v, a, f, ku, mass;
    std::vector<bool> constrained;
    std::vector<std::array<double, 2>> points;
    std::vector<unsigned> component;
    Face faces[2];
    unsigned n_cells = 0;
    std::array<double, 2> h{{0.0, 0.0}};
    double area = 0.0, thickness = 0.0, total_mass = 0.0;
    double c_normal = 0.0, c_shear = 0.0; // dashpot speeds

    mutable double lambda_max = -1.0;
    bool forces_fresh = false;
    double dashpot_work = 0.0, external_work = 0.0;

    struct Gauge
    {
      std::string name;
      std::array<double, 2> position;
      Stencil stencil;
    };
    std::vector<Gauge> gauges;

    double largest_eigenvalue() const;
  };

  namespace
  {
    // Largest eigenvalue of the symmetric tridiagonal matrix (alpha, beta) by
    // Sturm-sequence bisection, and the last component of its eigenvector.
    std::pair<double, double> tridiagonal_top(const std::vector<double> &alpha,
                                              const std::vector<double> &beta)
    {
      const std::size_t m = alpha.size();
      double lo = alpha[0], hi = alpha[0];
      for (std::size_t i = 0; i < m; ++i)
      {
        const double r = (i > 0 ? std::abs(beta[i - 1]) : 0.0) + (i + 1 < m ? std::abs(beta[i]) : 0.0);
        lo = std::min(lo, alpha[i] - r);
        hi = std::max(hi, alpha[i] + r);
      }
      auto count_above = [&](double x) { // eigenvalues greater than x
        unsigned count = 0;
        double d = 1.0;
        for (std::size_t i = 0; i < m; ++i)
        {
          const double b2 = i > 0 ? beta[i - 1] * beta[i - 1] : 0.0;
          d = alpha[i] - x - (i > 0 ? b2 / d : 0.0);
          if (d == 0.0)
            d = 1e-300;
          if (d > 0.0)
            ++count;
        }
        return count;
      };
      for (int it = 0; it < 200 && hi - lo > 1e-15 * std::abs(hi); ++it)
      {
        const double mid = 0.5 * (lo + hi);
        (count_above(mid) >= 1 ? lo : hi) = mid;
      }
      const double theta = hi;
      // eigenvector by inverse iteration with a slightly shifted matrix
      std::vector<double> y(m, 1.0), c(m), d(m), z(m);
      const double shift = theta * (1.0 + 1e-10) + 1e-300;
      for (int it = 0; it < 3; ++it)
      {
        // Thomas algorithm on (T - shift I) z = y
        for (std::size_t i = 0; i < m; ++i)
        {
          const double diag = alpha[i] - shift - (i > 0 ? beta[i - 1] * c[i - 1] : 0.0);
          const double dd = diag == 0.0 ? 1e-300 : diag;
          c[i] = i + 1 < m ? beta[i] / dd : 0.0;
          d[i] = (y[i] - (i > 0 ? beta[i - 1] * d[i - 1] : 0.0)) / dd;
        }
        for (std::size_t i = m; i-- > 0;)
          z[i] = d[i] - (i + 1 < m ? c[i] * z[i + 1] : 0.0);
        double norm = 0.0;
        for (double zi : z)
          norm += zi * zi;
        norm = std::sqrt(norm);
        for (std::size_t i = 0; i < m; ++i)
          y[i] = z[i] / norm;
      }
      return {theta, y[m - 1]};
    }
  } // namespace

  double BarImplBase::largest_eigenvalue() const
  {
    if (lambda_max >= 0.0)
      return lambda_max;
    const unsigned n = u.size();
    std::vector<unsigned> active;
    for (unsigned i = 0; i < n; ++i)
      if (!constrained[i])
        active.push_back(i);
    const unsigned m_max = std::min<unsigned>(active.size(), 120);
    Vector<double> q(n), q_old(n), w(n), tmp(n);
    std::vector<double> s(n); // M^{-1/2}
    for (unsigned i = 0; i < n; ++i)
      s[i] = constrained[i] ? 0.0 : 1.0 / std::sqrt(mass[i]);
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (unsigned i : active)
      q[i] = uni(rng);
    q /= q.l2_norm();
    std::vector<double> alpha, beta;
    double beta_prev = 0.0;
    for (unsigned j = 0; j < m_max; ++j)
    {
      for (unsigned i = 0; i < n; ++i)
        tmp[i] = s[i] * q[i];
      apply_stiffness(tmp, w);
      for (unsigned i = 0; i < n; ++i)
        w[i] *= s[i];
      const double al = q * w;
      alpha.push_back(al);
      for (unsigned i = 0; i < n; ++i)
        w[i] -= al * q[i] + beta_prev * q_old[i];
      const double be = w.l2_norm();
      beta.push_back(be);
      if (be <= 1e-12 * std::abs(al))
        break;
      q_old = q;
      for (unsigned i = 0; i < n; ++i)
        q[i] = w[i] / be;
      beta_prev = be;
    }
    const double last_beta = beta.back();
    beta.pop_back();
    const auto [theta, y_last] = tridiagonal_top(alpha, beta);
    // the Ritz residual bounds the distance to an eigenvalue; adding it makes
    // the estimate err on the safe (large) side
    lambda_max = theta + std::abs(last_beta * y_last);
    return lambda_max;
  }

  // --------------------------------------------------------- the dim-dependent part
  namespace
  {
    using namespace dealii;

    template <int dim>
    class BarImpl : public BarImplBase
    {
    public:
      explicit BarImpl(const BarSettings &s);
      Stencil locate(double x, double lateral) const override;

    private:
      void make_mesh();
      void assemble();
      void build_faces();
      double radial_factor(double r) const; // weight of an area element: t or 2πr
      double t_ = 0.0;

      const BarSettings settings_;
      Triangulation<dim> tria_;
      std::unique_ptr<FiniteElement<dim>> fe_;
      DoFHandler<dim> dof_handler_;
      MappingQ1<dim> mapping_;
    };

    template <int dim>
    BarImpl<dim>::BarImpl(const BarSettings &s) : settings_(s)
    {
      stiffness_operator = s.stiffness_operator == StiffnessOperator::automatic
                             ? preferred_stiffness_operator(s.model, s.degree)
                             : s.stiffness_operator;
      const double E = s.youngs_modulus, rho = s.density, nu = s.poisson_ratio;
      const double d = s.diameter;
      if (s.model == BarModel::axisymmetric)
        area = M_PI * d * d / 4.0;
      else if (s.cross_section == CrossSection::round)
        area = M_PI * d * d / 4.0;
      else
        area = d * s.thickness;
      thickness = s.model == BarModel::fem2d ? area / d : 0.0;
      t_ = thickness;
      const double c0 = std::sqrt(E / rho);
      const double mu = E / (2.0 * (1.0 + nu));
      c_shear = std::sqrt(mu / rho);
      if (s.model == BarModel::fem2d)
        c_normal = s.dashpot_uses_p_wave_speed ? std::sqrt(E / (rho * (1.0 - nu * nu))) : c0;
      else if (s.model == BarModel::axisymmetric)
        c_normal = s.dashpot_uses_p_wave_speed
                     ? std::sqrt(E * (1.0 - nu) / (rho * (1.0 + nu) * (1.0 - 2.0 * nu)))
                     : c0;
      else
        c_normal = c0;
      make_mesh();
      assemble();
      build_faces();
    }

    template <int dim>
    double BarImpl<dim>::radial_factor(double r) const
    {
      return settings_.model == BarModel::axisymmetric ? 2.0 * M_PI * r : t_;
    }

    template <int dim>
    void BarImpl<dim>::make_mesh()
    {
      const BarSettings &s = settings_;
      const unsigned nx = std::max(1u, unsigned(std::lround(s.length / s.element_size)));
      if constexpr (dim == 1)
      {
        GridGenerator::subdivided_hyper_rectangle(tria_, std::vector<unsigned>{nx}, Point<1>(0.0),
                                                  Point<1>(s.length));
        h = {{s.length / nx, 0.0}};
      }
      else
      {
        const bool axi = s.model == BarModel::axisymmetric;
        const double width = axi ? 0.5 * s.diameter : s.diameter;
        const unsigned ny = s.lateral_cells > 0
                              ? s.lateral_cells
                              : std::max(1u, unsigned(std::lround(width / s.element_size)));
        GridGenerator::subdivided_hyper_rectangle(tria_, std::vector<unsigned>{nx, ny},
                                                  Point<2>(0.0, axi ? 0.0 : -0.5 * width),
                                                  Point<2>(s.length, axi ? width : 0.5 * width));
        h = {{s.length / nx, width / ny}};
      }
      n_cells = tria_.n_active_cells();
      const QGaussLobatto<1> gl(s.degree + 1);
      if constexpr (dim == 1)
        fe_ = std::make_unique<FE_Q<1>>(gl);
      else
        fe_ = std::make_unique<FESystem<2>>(FE_Q<2>(gl), 2);
      dof_handler_.reinit(tria_);
      dof_handler_.distribute_dofs(*fe_);
      DoFRenumbering::Cuthill_McKee(dof_handler_);
    }

    template <int dim>
    void BarImpl<dim>::assemble()
    {
      const BarSettings &s = settings_;
      const unsigned n = dof_handler_.n_dofs();
      const double E = s.youngs_modulus, rho = s.density, nu = s.poisson_ratio;
      const bool axi = s.model == BarModel::axisymmetric;

      const bool matrix_free = stiffness_operator == StiffnessOperator::matrix_free;
      if (matrix_free)
      {
        std::vector<bool> axial(fe_->n_dofs_per_cell());
        for (unsigned i = 0; i < axial.size(); ++i)
          axial[i] = fe_->system_to_component_index(i).first == 0;
        cell_K.reinit(n, axial);
      }
      else
      {
        DynamicSparsityPattern dsp(n, n);
        DoFTools::make_sparsity_pattern(dof_handler_, dsp);
        sparsity.copy_from(dsp);
        K.reinit(sparsity);
      }
      u.reinit(n);
      v.reinit(n);
      a.reinit(n);
      f.reinit(n);
      ku.reinit(n);
      mass.reinit(n);
      constrained.assign(n, false);

      std::vector<Point<dim>> support(n);
      DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
      points.resize(n);
      component.assign(n, 0);
      for (unsigned i = 0; i < n; ++i)
        points[i] = {{support[i][0], dim > 1 ? support[i][dim - 1] : 0.0}};

      // Elastic matrix on (xx, yy, xy[, θθ]).
      double D[4][4] = {};
      if constexpr (dim == 2)
      {
        if (axi)
        {
          const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
          const double mu = E / (2.0 * (1.0 + nu));
          const int normal[3] = {0, 1, 3};
          for (int i : normal)
            for (int j : normal)
              D[i][j] = lambda + (i == j ? 2.0 * mu : 0.0);
          D[2][2] = mu;
        }
        else
        {
          const double c = E / (1.0 - nu * nu);
          D[0][0] = D[1][1] = c;
          D[0][1] = D[1][0] = c * nu;
          D[2][2] = c * 0.5 * (1.0 - nu);
        }
      }

      const unsigned p = s.degree;
      const QGauss<dim> q_stiff(p + 1);
      const QGaussLobatto<dim> q_mass_gl(p + 1);
      const QGauss<dim> q_mass_axis(p + 2);
      const UpdateFlags flags = update_values | update_gradients | update_quadrature_points |
                                update_JxW_values;
      FEValues<dim> fv(mapping_, *fe_, q_stiff, flags);
      FEValues<dim> fm(mapping_, *fe_, q_mass_gl, update_values | update_quadrature_points |
                                                    update_JxW_values);
      FEValues<dim> fm_axis(mapping_, *fe_, q_mass_axis, update_values | update_quadrature_points |
                                                           update_JxW_values);
      const unsigned nd = fe_->n_dofs_per_cell();
      FullMatrix<double> ke(nd, nd);
      std::vector<double> me(nd);
      std::vector<types::global_dof_index> dofs(nd);
      std::vector<std::array<double, 4>> B(nd);
      std::vector<unsigned> comp(nd);
      for (unsigned i = 0; i < nd; ++i)
        comp[i] = fe_->system_to_component_index(i).first;
      // matrix-free: the element matrix of each row of cells (see CellStiffness)
      std::map<long, unsigned> row_matrix;
      std::vector<unsigned> cell_dofs(nd);

      total_mass = 0.0;
      for (const auto &cell : dof_handler_.active_cell_iterators())
      {
        cell->get_dof_indices(dofs);
        for (unsigned i = 0; i < nd; ++i)
          component[dofs[i]] = comp[i];
        fv.reinit(cell);
        ke = 0.0;
        for (unsigned q = 0; q < q_stiff.size(); ++q)
        {
          if constexpr (dim == 1)
          {
            const double w = E * area * fv.JxW(q);
            for (unsigned i = 0; i < nd; ++i)
              for (unsigned j = 0; j < nd; ++j)
                ke(i, j) += w * fv.shape_grad(i, q)[0] * fv.shape_grad(j, q)[0];
          }
          else
          {
            const double r = fv.quadrature_point(q)[1];
            const double w = radial_factor(r) * fv.JxW(q);
            for (unsigned i = 0; i < nd; ++i)
            {
              const Tensor<1, dim> g = fv.shape_grad(i, q);
              B[i] = {{0.0, 0.0, 0.0, 0.0}};
              if (comp[i] == 0)
              {
                B[i][0] = g[0];
                B[i][2] = g[1];
              }
              else
              {
                B[i][1] = g[1];
                B[i][2] = g[0];
                if (axi)
                  B[i][3] = fv.shape_value(i, q) / r;
              }
            }
            const int ns = axi ? 4 : 3;
            for (unsigned i = 0; i < nd; ++i)
            {
              double DB[4] = {0, 0, 0, 0};
              for (int a_ = 0; a_ < ns; ++a_)
                for (int b = 0; b < ns; ++b)
                  DB[a_] += D[a_][b] * B[i][b];
              for (unsigned j = 0; j < nd; ++j)
              {
                double sum = 0.0;
                for (int a_ = 0; a_ < ns; ++a_)
                  sum += DB[a_] * B[j][a_];
                ke(i, j) += w * sum;
              }
            }
          }
        }
        if (matrix_free)
        {
          const long row = axi ? std::lround(cell->center()[dim - 1] / h[1] - 0.5) : 0;
          auto it = row_matrix.find(row);
          if (it == row_matrix.end())
            it = row_matrix.emplace(row, cell_K.add_element_matrix(ke)).first;
          std::copy(dofs.begin(), dofs.end(), cell_dofs.begin());
          cell_K.add_cell(cell_dofs, it->second);
        }
        else
          for (unsigned i = 0; i < nd; ++i)
            for (unsigned j = 0; j < nd; ++j)
              K.add(dofs[i], dofs[j], ke(i, j));

        // Diagonal mass: Gauss-Lobatto nodal quadrature, where the diagonal of
        // the consistent matrix is the lumped mass itself; on the axis (r = 0
        // carries no GL weight) the diagonal of the exact consistent mass,
        // scaled to the element's mass (HRZ lumping).
        const bool on_axis = axi && cell->center()[dim - 1] < 1.0001 * h[1];
        FEValues<dim> &fmv = on_axis ? fm_axis : fm;
        fmv.reinit(cell);
        std::fill(me.begin(), me.end(), 0.0);
        double cell_mass = 0.0;
        for (unsigned q = 0; q < fmv.n_quadrature_points; ++q)
        {
          const double w = rho * fmv.JxW(q) *
                           (dim == 1 ? area : radial_factor(fmv.quadrature_point(q)[dim - 1]));
          cell_mass += w;
          for (unsigned i = 0; i < nd; ++i)
            me[i] += w * fmv.shape_value(i, q) * fmv.shape_value(i, q);
        }
        total_mass += cell_mass;
        for (unsigned c = 0; c < unsigned(dim); ++c)
        {
          double sum = 0.0;
          for (unsigned i = 0; i < nd; ++i)
            if (comp[i] == c)
              sum += me[i];
          for (unsigned i = 0; i < nd; ++i)
            if (comp[i] == c)
              mass[dofs[i]] += me[i] * cell_mass / sum;
        }
      }

      // constraints: u_r = 0 on the axis, u_x = 0 at fixed ends
      const double tol = 1e-9 * s.length;
      for (unsigned i = 0; i < n; ++i)
      {
        if (axi && component[i] == 1 && std::abs(points[i][1]) < tol)
          constrained[i] = true;
        for (unsigned e = 0; e < 2; ++e)
          if (s.end_condition[e] == EndCondition::fixed && component[i] == 0 &&
              std::abs(points[i][0] - (e == 0 ? 0.0 : s.length)) < tol)
            constrained[i] = true;
      }
      if (matrix_free)
        cell_K.set_constrained(constrained);
      else
        for (auto it = K.begin(); it != K.end(); ++it)
          if (constrained[it->row()] || constrained[it->column()])
            it->value() = 0.0;
    }

    template <int dim>
    void BarImpl<dim>::build_faces()
    {
      const BarSettings &s = settings_;
      const double tol = 1e-9 * s.length;
      const unsigned p = s.degree;
      const double rho = s.density;
      for (unsigned e = 0; e < 2; ++e)
      {
        Face &face = faces[e];
        face.x = e == 0 ? 0.0 : s.length;
        std::vector<std::pair<double, unsigned>> ax, lat;
        for (unsigned i = 0; i < points.size(); ++i)
          if (std::abs(points[i][0] - face.x) < tol)
            (component[i] == 0 ? ax : lat).push_back({points[i][1], i});
        std::sort(ax.begin(), ax.end());
        std::sort(lat.begin(), lat.end());
        std::map<unsigned, unsigned> node_of_dof;
        for (unsigned k = 0; k < ax.size(); ++k)
        {
          face.axial_dof.push_back(ax[k].second);
          face.lateral.push_back(ax[k].first);
          node_of_dof[ax[k].second] = k;
          face.lateral_dof.push_back(dim == 1 ? numbers::invalid_unsigned_int : lat[k].second);
        }
        const unsigned nn = face.axial_dof.size();
        face.area.assign(nn, 0.0);
        if constexpr (dim == 1)
        {
          face.area[0] = area;
          face.segments.push_back({{0.0}, {0}});
        }
        else
        {
          // exact face integrals of the shape functions (weight t or 2πr)
          const QGauss<dim - 1> qf(p + 2);
          FEFaceValues<dim> ffv(mapping_, *fe_, qf,
                                update_values | update_quadrature_points | update_JxW_values);
          std::vector<types::global_dof_index> dofs(fe_->n_dofs_per_cell());
          for (const auto &cell : dof_handler_.active_cell_iterators())
            for (unsigned fi = 0; fi < cell->n_faces(); ++fi)
            {
              if (!cell->face(fi)->at_boundary() || std::abs(cell->face(fi)->center()[0] - face.x) > tol)
                continue;
              ffv.reinit(cell, fi);
              cell->get_dof_indices(dofs);
              FaceSegment seg;
              std::vector<std::pair<double, unsigned>> nodes;
              for (unsigned i = 0; i < dofs.size(); ++i)
              {
                const auto it = node_of_dof.find(dofs[i]);
                if (it == node_of_dof.end())
                  continue;
                nodes.push_back({points[dofs[i]][1], it->second});
                double integral = 0.0;
                for (unsigned q = 0; q < qf.size(); ++q)
                  integral += ffv.shape_value(i, q) * ffv.JxW(q) *
                              radial_factor(ffv.quadrature_point(q)[1]);
                face.area[it->second] += integral;
              }
              std::sort(nodes.begin(), nodes.end());
              for (const auto &[sv, k] : nodes)
              {
                seg.s.push_back(sv);
                seg.node.push_back(k);
              }
              face.segments.push_back(seg);
            }
          std::sort(face.segments.begin(), face.segments.end(),
                    [](const FaceSegment &x, const FaceSegment &y) { return x.s.front() < y.s.front(); });
        }
        face.damp_axial.resize(nn);
        face.damp_lateral.resize(nn);
        for (unsigned k = 0; k < nn; ++k)
        {
          face.damp_axial[k] = rho * c_normal * face.area[k];
          face.damp_lateral[k] = dim == 1 ? 0.0 : rho * c_shear * face.area[k];
        }
        face.pending.assign(nn, 0.0);
        face.applied.assign(nn, 0.0);
        face.du_axial.assign(nn, 0.0);
        face.du_lateral.assign(nn, 0.0);
        face.fext_prev.assign(nn, 0.0);
        face.fd_axial_prev.assign(nn, 0.0);
        face.fd_lateral_prev.assign(nn, 0.0);
      }
    }

    template <int dim>
    BarImplBase::Stencil BarImpl<dim>::locate(double x, double lateral) const
    {
      Point<dim> pt;
      pt[0] = x;
      if constexpr (dim == 2)
        pt[1] = lateral;
      const auto found = GridTools::find_active_cell_around_point(mapping_, dof_handler_, pt);
      const Quadrature<dim> quad(std::vector<Point<dim>>{found.second}, std::vector<double>{1.0});
      FEValues<dim> fv(mapping_, *fe_, quad, update_values | update_gradients);
      fv.reinit(found.first);
      std::vector<types::global_dof_index> dofs(fe_->n_dofs_per_cell());
      found.first->get_dof_indices(dofs);
      Stencil st;
      for (unsigned i = 0; i < dofs.size(); ++i)
        if (fe_->system_to_component_index(i).first == 0)
        {
          st.dofs.push_back(dofs[i]);
          st.value.push_back(fv.shape_value(i, 0));
          st.dx.push_back(fv.shape_grad(i, 0)[0]);
        }
      return st;
    }

    template class BarImpl<1>;
    template class BarImpl<2>;
  } // namespace

  // ------------------------------------------------------------------- Bar
  Bar::Bar(const BarSettings &s) : settings_(s)
  {
    auto fail = [&](const std::string &what) {
      throw std::invalid_argument("bar '" + s.name + "': " + what);
    };
    if (s.degree < 1 || s.degree > 4)
      fail("element order must be 1..4");
    if (!(s.length > 0.0 && s.diameter > 0.0 && s.element_size > 0.0 && s.youngs_modulus > 0.0 &&
          s.density > 0.0))
      fail("length, diameter, element size, Young's modulus and density must be positive");
    if (!(s.poisson_ratio > -1.0 && s.poisson_ratio < 0.5))
      fail("Poisson ratio must lie in (-1, 0.5)");
    if (s.model == BarModel::axisymmetric && s.cross_section == CrossSection::strip)
      fail("the axisymmetric bar is round; the strip convention needs fem1d or fem2d");
    if (s.cross_section == CrossSection::strip && !(s.thickness > 0.0))
      fail("the strip convention needs a positive thickness");
    if (!(s.safety_factor > 0.0 && s.safety_factor <= 1.0))
      fail("the safety factor must lie in (0, 1]");
    if (s.model == BarModel::fem1d)
      impl_ = std::make_unique<BarImpl<1>>(s);
    else
      impl_ = std::make_unique<BarImpl<2>>(s);
  }

  Bar::~Bar() = default;

  double Bar::area() const { return impl_->area; }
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
  double Bar::strip_thickness() const { return impl_->thickness; }
  double Bar::c0() const { return std::sqrt(settings_.youngs_modulus / settings_.density); }
  double Bar::impedance() const { return settings_.density * c0() * area(); }
  double Bar::total_mass() const { return impl_->total_mass; }
  unsigned Bar::n_dofs() const { return impl_->u.size(); }
  unsigned Bar::n_cells() const { return impl_->n_cells; }
  StiffnessOperator Bar::stiffness_operator() const { return impl_->stiffness_operator; }
  std::array<double, 2> Bar::cell_size() const { return impl_->h; }

  double Bar::largest_eigenvalue() const { return impl_->largest_eigenvalue(); }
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
        << ", h = " << impl_->h[0] << " m): the requested time step " << dt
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

  void Bar::set_pulse(unsigned face, std::shared_ptr<const Pulse> pulse)
  {
    check_face(face);
    impl_->faces[face].pulse = std::move(pulse);
  }

  namespace
  {
    // A loaded face turns into a dashpot once the load window [t - dt, t + dt]
    // of compute_forces() has left the pulse entirely, so that load and
    // dashpot never act together.
    bool dashpot_active(const BarSettings &s, const BarImplBase::Face &face, unsigned e, double t,
                        double dt)
    {
      if (face.pulse)
      {
        const bool over = t - dt >= face.pulse->end_time();
        return over && (s.loaded_end_absorbs_after_pulse || s.end_condition[e] == EndCondition::dashpot);
      }
      return s.end_condition[e] == EndCondition::dashpot;
    }
  } // namespace

  void Bar::initialize(double t)
  {
    if (!(dt_ > 0.0))
      throw std::logic_error("bar '" + name() + "': set_time_step() before initialize()");
    time_ = t;
    compute_forces(t);
    // the accelerations of the opening kick, with the dashpots at the initial velocity
    BarImplBase &m = *impl_;
    for (unsigned i = 0; i < m.u.size(); ++i)
      m.a[i] = m.constrained[i] ? 0.0 : m.f[i] / m.mass[i];
    for (unsigned e = 0; e < 2; ++e)
    {
      BarImplBase::Face &face = m.faces[e];
      if (!dashpot_active(settings_, face, e, t, dt_))
        continue;
      for (unsigned k = 0; k < face.axial_dof.size(); ++k)
      {
        const unsigned i = face.axial_dof[k];
        if (!m.constrained[i])
          m.a[i] -= face.damp_axial[k] * m.v[i] / m.mass[i];
        if (face.lateral_dof[k] != dealii::numbers::invalid_unsigned_int)
        {
          const unsigned j = face.lateral_dof[k];
          if (!m.constrained[j])
            m.a[j] -= face.damp_lateral[k] * m.v[j] / m.mass[j];
        }
      }
    }
    m.forces_fresh = false;
  }

  void Bar::half_kick(double dt)
  {
    BarImplBase &m = *impl_;
    const unsigned n = m.u.size();
    if (!m.forces_fresh)
    {
      for (unsigned i = 0; i < n; ++i)
        m.v[i] += 0.5 * dt * m.a[i];
      return;
    }
    // closing kick: interior dofs explicit, dashpot dofs trapezoidal
    for (unsigned i = 0; i < n; ++i)
      if (!m.constrained[i])
      {
        m.a[i] = m.f[i] / m.mass[i];
        m.v[i] += 0.5 * dt * m.a[i];
      }
    for (unsigned e = 0; e < 2; ++e)
    {
      BarImplBase::Face &face = m.faces[e];
      const bool active = dashpot_active(settings_, face, e, time_, dt_);
      for (unsigned k = 0; k < face.axial_dof.size(); ++k)
      {
        auto damp = [&](unsigned i, double c, double &fd_prev, double du) {
          if (m.constrained[i])
            return;
          double fd = 0.0;
          if (active && c > 0.0)
          {
            m.v[i] /= 1.0 + 0.5 * dt * c / m.mass[i];
            fd = c * m.v[i];
            m.a[i] = (m.f[i] - fd) / m.mass[i];
          }
          m.dashpot_work += 0.5 * (fd_prev + fd) * du;
          fd_prev = fd;
        };
        damp(face.axial_dof[k], face.damp_axial[k], face.fd_axial_prev[k], face.du_axial[k]);
        if (face.lateral_dof[k] != dealii::numbers::invalid_unsigned_int)
          damp(face.lateral_dof[k], face.damp_lateral[k], face.fd_lateral_prev[k],
               face.du_lateral[k]);
        face.du_axial[k] = face.du_lateral[k] = 0.0;
      }
    }
    m.forces_fresh = false;
  }

  void Bar::drift(double dt)
  {
    BarImplBase &m = *impl_;
    for (unsigned e = 0; e < 2; ++e)
    {
      BarImplBase::Face &face = m.faces[e];
      for (unsigned k = 0; k < face.axial_dof.size(); ++k)
      {
        face.du_axial[k] = dt * m.v[face.axial_dof[k]];
        face.du_lateral[k] = face.lateral_dof[k] != dealii::numbers::invalid_unsigned_int
                               ? dt * m.v[face.lateral_dof[k]]
                               : 0.0;
      }
    }
    m.u.add(dt, m.v);
    time_ += dt;
  }

  void Bar::compute_forces(double t)
  {
    BarImplBase &m = *impl_;
    m.apply_stiffness(m.u, m.ku);
    m.f.equ(-1.0, m.ku);
    for (unsigned e = 0; e < 2; ++e)
    {
      BarImplBase::Face &face = m.faces[e];
      const double sign = e == 0 ? 1.0 : -1.0; // a compressive pressure pushes into the bar
      double pressure = 0.0;
      if (face.pulse && t - dt_ < face.pulse->end_time())
        pressure = face.pulse->average(t - dt_, t + dt_);
      face.applied_total = 0.0;
      for (unsigned k = 0; k < face.axial_dof.size(); ++k)
      {
        const double fk = sign * pressure * face.area[k] + face.pending[k];
        face.applied[k] = fk;
        face.applied_total += fk;
        face.pending[k] = 0.0;
        const unsigned i = face.axial_dof[k];
        if (!m.constrained[i])
          m.f[i] += fk;
        m.external_work += 0.5 * (face.fext_prev[k] + fk) * face.du_axial[k];
        face.fext_prev[k] = fk;
      }
    }
    for (unsigned i = 0; i < m.u.size(); ++i)
      if (m.constrained[i])
        m.f[i] = 0.0;
    m.forces_fresh = true;
  }

  void Bar::step()
  {
    half_kick(dt_);
    drift(dt_);
    compute_forces(time_);
    half_kick(dt_);
  }

  // ---------------------------------------------------------------- faces
  unsigned Bar::face_n_nodes(unsigned face) const
  {
    check_face(face);
    return impl_->faces[face].axial_dof.size();
  }
  double Bar::face_node_lateral(unsigned face, unsigned k) const
  {
    return impl_->faces[face].lateral.at(k);
  }
  double Bar::face_node_mass(unsigned face, unsigned k) const
  {
    return impl_->mass[impl_->faces[face].axial_dof.at(k)];
  }
  double Bar::face_node_area(unsigned face, unsigned k) const
  {
    return impl_->faces[face].area.at(k);
  }
  double Bar::face_node_displacement(unsigned face, unsigned k) const
  {
    return impl_->u[impl_->faces[face].axial_dof.at(k)];
  }
  double Bar::face_node_position(unsigned face, unsigned k) const
  {
    return impl_->faces[face].x + face_node_displacement(face, k);
  }
  double Bar::face_node_velocity(unsigned face, unsigned k) const
  {
    return impl_->v[impl_->faces[face].axial_dof.at(k)];
  }
  double Bar::face_mean_displacement(unsigned face) const
  {
    check_face(face);
    const auto &fc = impl_->faces[face];
    double s = 0.0;
    for (unsigned k = 0; k < fc.axial_dof.size(); ++k)
      s += fc.area[k] * impl_->u[fc.axial_dof[k]];
    return s / impl_->area;
  }
  double Bar::face_mean_velocity(unsigned face) const
  {
    check_face(face);
    const auto &fc = impl_->faces[face];
    double s = 0.0;
    for (unsigned k = 0; k < fc.axial_dof.size(); ++k)
      s += fc.area[k] * impl_->v[fc.axial_dof[k]];
    return s / impl_->area;
  }
  void Bar::add_face_force(unsigned face, double lateral, double force)
  {
    check_face(face);
    auto &fc = impl_->faces[face];
    if (settings_.model == BarModel::fem1d)
    {
      fc.pending[0] += force;
      return;
    }
    // the segment holding `lateral` (clamped to the face), Lagrange basis on its nodes
    const BarImplBase::FaceSegment *seg = &fc.segments.front();
    for (const auto &sg : fc.segments)
      if (lateral >= sg.s.front())
        seg = &sg;
    const double s = std::clamp(lateral, fc.segments.front().s.front(), fc.segments.back().s.back());
    for (unsigned j = 0; j < seg->s.size(); ++j)
    {
      double phi = 1.0;
      for (unsigned l = 0; l < seg->s.size(); ++l)
        if (l != j)
          phi *= (s - seg->s[l]) / (seg->s[j] - seg->s[l]);
      fc.pending[seg->node[j]] += force * phi;
    }
  }
  void Bar::add_face_node_force(unsigned face, unsigned k, double force)
  {
    check_face(face);
    impl_->faces[face].pending.at(k) += force;
  }
  void Bar::add_face_uniform_force(unsigned face, double force)
  {
    check_face(face);
    auto &fc = impl_->faces[face];
    for (unsigned k = 0; k < fc.axial_dof.size(); ++k)
      fc.pending[k] += force * fc.area[k] / impl_->area;
  }
  double Bar::face_applied_force(unsigned face) const
  {
    check_face(face);
    return impl_->faces[face].applied_total;
  }

  // ---------------------------------------------------------------- gauges
  unsigned Bar::add_gauge(const std::string &gname, double x, double lateral)
  {
    if (x < 0.0 || x > settings_.length)
      throw std::invalid_argument("bar '" + name() + "': gauge '" + gname + "' at x = " +
                                  std::to_string(x) + " m lies outside the bar");
    const double half = settings_.model == BarModel::fem1d ? 0.0 : 0.5 * settings_.diameter;
    const double lo = settings_.model == BarModel::fem2d ? -half : 0.0;
    if (lateral < lo - 1e-12 || lateral > half + 1e-12)
      throw std::invalid_argument("bar '" + name() + "': gauge '" + gname +
                                  "' lateral coordinate " + std::to_string(lateral) +
                                  " m lies outside the cross-section");
    impl_->gauges.push_back({gname, {{x, lateral}}, impl_->locate(x, lateral)});
    return impl_->gauges.size() - 1;
  }
  unsigned Bar::n_gauges() const { return impl_->gauges.size(); }
  const std::string &Bar::gauge_name(unsigned g) const { return impl_->gauges.at(g).name; }
  std::array<double, 2> Bar::gauge_position(unsigned g) const
  {
    return impl_->gauges.at(g).position;
  }
  double Bar::gauge_strain(unsigned g) const
  {
    const auto &st = impl_->gauges[g].stencil;
    double s = 0.0;
    for (unsigned i = 0; i < st.dofs.size(); ++i)
      s += st.dx[i] * impl_->u[st.dofs[i]];
    return s;
  }
  double Bar::gauge_displacement(unsigned g) const
  {
    const auto &st = impl_->gauges[g].stencil;
    double s = 0.0;
    for (unsigned i = 0; i < st.dofs.size(); ++i)
      s += st.value[i] * impl_->u[st.dofs[i]];
    return s;
  }
  double Bar::gauge_velocity(unsigned g) const
  {
    const auto &st = impl_->gauges[g].stencil;
    double s = 0.0;
    for (unsigned i = 0; i < st.dofs.size(); ++i)
      s += st.value[i] * impl_->v[st.dofs[i]];
    return s;
  }

  // ---------------------------------------------------------------- energy
  BarEnergy Bar::energy() const
  {
    const BarImplBase &m = *impl_;
    BarEnergy e;
    Vector<double> ku(m.u.size());
    m.apply_stiffness(m.u, ku);
    e.strain = 0.5 * (m.u * ku);
    for (unsigned i = 0; i < m.u.size(); ++i)
      e.kinetic += 0.5 * m.mass[i] * m.v[i] * m.v[i];
    e.dashpot_absorbed = m.dashpot_work;
    e.external_work = m.external_work;
    return e;
  }
  double Bar::shadow_energy() const
  {
    const BarImplBase &m = *impl_;
    Vector<double> ku(m.u.size());
    m.apply_stiffness(m.u, ku);
    double s = 0.5 * (m.u * ku), c = 0.0;
    for (unsigned i = 0; i < m.u.size(); ++i)
    {
      s += 0.5 * m.mass[i] * m.v[i] * m.v[i];
      if (!m.constrained[i])
        c += ku[i] * ku[i] / m.mass[i];
    }
    return s - dt_ * dt_ / 8.0 * c;
  }

  dealii::Vector<double> &Bar::displacement() { return impl_->u; }
  dealii::Vector<double> &Bar::velocity() { return impl_->v; }
  const dealii::Vector<double> &Bar::lumped_mass() const { return impl_->mass; }
  void Bar::apply_stiffness(const Vector<double> &src, Vector<double> &dst) const
  {
    impl_->apply_stiffness(src, dst);
  }
  std::array<double, 2> Bar::dof_point(unsigned i) const { return impl_->points.at(i); }
  unsigned Bar::dof_component(unsigned i) const { return impl_->component.at(i); }
  bool Bar::dof_constrained(unsigned i) const { return impl_->constrained.at(i); }
} // namespace kolsky::fem
