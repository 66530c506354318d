// Mesh and assembly of a bar: the deal.II mesh, the dofs, the stiffness
// (sparse matrix or element matrices), the diagonal mass, the constraints,
// the end faces' traces and dashpots, and the location of gauge points.

#include "bar_discretisation.h"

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

#include <algorithm>
#include <cmath>
#include <map>

namespace kolsky::fem
{
  namespace
  {
    using namespace dealii;

    /// Elastic matrix on the strain components (xx, yy, xy[, θθ]): plane
    /// stress for fem2d, the axisymmetric solid's for axisymmetric; unused by fem1d.
    using ElasticMatrix = std::array<std::array<double, 4>, 4>;

    ElasticMatrix elastic_matrix(const BarSettings &s)
    {
      const double E = s.youngs_modulus, nu = s.poisson_ratio;
      ElasticMatrix D{};
      if (s.model == BarModel::axisymmetric)
        {
          const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
          const double mu = E / (2.0 * (1.0 + nu));
          const int normal[3] = {0, 1, 3};
          for (int i : normal)
            for (int j : normal)
              D[i][j] = lambda + (i == j ? 2.0 * mu : 0.0);
          D[2][2] = mu;
        }
      else if (s.model == BarModel::fem2d)
        {
          const double c = E / (1.0 - nu * nu);
          D[0][0] = D[1][1] = c;
          D[0][1] = D[1][0] = c * nu;
          D[2][2] = c * 0.5 * (1.0 - nu);
        }
      return D;
    }

    template <int dim>
    class MeshedBar : public BarDiscretisation
    {
    public:
      explicit MeshedBar(const BarSettings &s);
      Stencil locate(double x, double lateral) const override;
      std::vector<double> nodal_axial_strain(const Vector<double> &u) const override;

    private:
      void make_mesh();
      void allocate();
      void assemble();
      /// The element matrix and the nodal masses shared by the cells of one row.
      struct RowElement
      {
        FullMatrix<double> ke;
        std::vector<double> mass; // per local dof, kg
        double cell_mass = 0.0;
        unsigned cell_matrix = 0; // matrix-free: its index in cell_K
      };
      long row_of(const typename DoFHandler<dim>::active_cell_iterator &cell) const;
      RowElement row_element(const typename DoFHandler<dim>::active_cell_iterator &cell) const;
      void element_stiffness(const FEValues<dim> &fv, const ElasticMatrix &D, FullMatrix<double> &ke) const;
      void element_masses(const typename DoFHandler<dim>::active_cell_iterator &cell, RowElement &row) const;
      void constrain();
      void build_face(unsigned e);
      void integrate_face(FaceTrace::Node *nodes, const std::map<unsigned, unsigned> &node_of_dof, double x,
                          std::vector<std::vector<unsigned>> &edges) const;
      double radial_factor(double r) const; // weight of an area element: t or 2πr

      const BarSettings settings_;
      double c_normal_ = 0.0, c_shear_ = 0.0; // dashpot speeds
      std::vector<unsigned> local_component_; // vector component of each local dof
      Triangulation<dim> tria_;
      std::unique_ptr<FiniteElement<dim>> fe_;
      DoFHandler<dim> dof_handler_;
      MappingQ1<dim> mapping_;
    };

    template <int dim>
    MeshedBar<dim>::MeshedBar(const BarSettings &s) : settings_(s)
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
      const double c0 = std::sqrt(E / rho);
      const double mu = E / (2.0 * (1.0 + nu));
      c_shear_ = std::sqrt(mu / rho);
      if (s.model == BarModel::fem2d)
        c_normal_ = s.dashpot_uses_p_wave_speed ? std::sqrt(E / (rho * (1.0 - nu * nu))) : c0;
      else if (s.model == BarModel::axisymmetric)
        c_normal_ = s.dashpot_uses_p_wave_speed ? std::sqrt(E * (1.0 - nu) / (rho * (1.0 + nu) * (1.0 - 2.0 * nu)))
                                                : c0;
      else
        c_normal_ = c0;
      make_mesh();
      assemble();
      build_face(0);
      build_face(1);
    }

    template <int dim>
    double MeshedBar<dim>::radial_factor(double r) const
    {
      return settings_.model == BarModel::axisymmetric ? 2.0 * M_PI * r : thickness;
    }

    template <int dim>
    void MeshedBar<dim>::make_mesh()
    {
      const BarSettings &s = settings_;
      const BarCellCount count = bar_cell_count(s);
      const auto nx = unsigned(count.along);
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
          const auto ny = unsigned(count.across);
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
      local_component_.resize(fe_->n_dofs_per_cell());
      for (unsigned i = 0; i < local_component_.size(); ++i)
        local_component_[i] = fe_->system_to_component_index(i).first;
    }

    // The operator's structure, the mass vector and the dofs' support points.
    template <int dim>
    void MeshedBar<dim>::allocate()
    {
      const unsigned n = dof_handler_.n_dofs();
      if (stiffness_operator == StiffnessOperator::matrix_free)
        {
          std::vector<bool> axial(local_component_.size());
          for (unsigned i = 0; i < axial.size(); ++i)
            axial[i] = local_component_[i] == 0;
          cell_K.reinit(n, axial);
        }
      else
        {
          DynamicSparsityPattern dsp(n, n);
          DoFTools::make_sparsity_pattern(dof_handler_, dsp);
          sparsity.copy_from(dsp);
          K.reinit(sparsity);
        }
      mass.reinit(n);
      constrained.assign(n, false);
      std::vector<Point<dim>> support(n);
      DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
      points.resize(n);
      component.assign(n, 0);
      for (unsigned i = 0; i < n; ++i)
        points[i] = {{support[i][0], dim > 1 ? support[i][dim - 1] : 0.0}};
    }

    // The mesh is uniform along x, so that all cells of a row (for fem1d and
    // fem2d, all cells) share one element matrix and one set of nodal
    // masses, computed on the row's first cell. Each row takes a fresh
    // FEValues: a reused one copies the previous cell's Jacobian when the
    // cell is a translation of it (deal.II's CellSimilarity), but only when
    // deal.II runs on one thread, so that the rounding of the masses and the
    // stiffness, and every result, would change with the thread count.
    template <int dim>
    void MeshedBar<dim>::assemble()
    {
      allocate();
      const bool matrix_free = stiffness_operator == StiffnessOperator::matrix_free;
      const unsigned nd = fe_->n_dofs_per_cell();
      std::vector<types::global_dof_index> dofs(nd);
      std::vector<unsigned> cell_dofs(nd);
      std::map<long, RowElement> rows;

      total_mass = 0.0;
      for (const auto &cell : dof_handler_.active_cell_iterators())
        {
          cell->get_dof_indices(dofs);
          for (unsigned i = 0; i < nd; ++i)
            component[dofs[i]] = local_component_[i];
          auto row = rows.find(row_of(cell));
          if (row == rows.end())
            {
              row = rows.emplace(row_of(cell), row_element(cell)).first;
              if (matrix_free)
                row->second.cell_matrix = cell_K.add_element_matrix(row->second.ke);
            }
          const RowElement &element = row->second;
          if (matrix_free)
            {
              std::copy(dofs.begin(), dofs.end(), cell_dofs.begin());
              cell_K.add_cell(cell_dofs, element.cell_matrix);
            }
          else
            for (unsigned i = 0; i < nd; ++i)
              for (unsigned j = 0; j < nd; ++j)
                K.add(dofs[i], dofs[j], element.ke(i, j));
          total_mass += element.cell_mass;
          for (unsigned i = 0; i < nd; ++i)
            mass[dofs[i]] += element.mass[i];
        }
      constrain();
    }

    // Rows differ only in the axisymmetric bar, whose weight 2πr changes with r.
    template <int dim>
    long MeshedBar<dim>::row_of(const typename DoFHandler<dim>::active_cell_iterator &cell) const
    {
      return settings_.model == BarModel::axisymmetric ? std::lround(cell->center()[dim - 1] / h[1] - 0.5) : 0;
    }

    template <int dim>
    typename MeshedBar<dim>::RowElement
    MeshedBar<dim>::row_element(const typename DoFHandler<dim>::active_cell_iterator &cell) const
    {
      const unsigned nd = fe_->n_dofs_per_cell();
      RowElement row;
      row.ke.reinit(nd, nd);
      FEValues<dim> fv(mapping_, *fe_, QGauss<dim>(settings_.degree + 1),
                       update_values | update_quadrature_points | update_JxW_values | update_gradients);
      fv.reinit(cell);
      element_stiffness(fv, elastic_matrix(settings_), row.ke);
      element_masses(cell, row);
      return row;
    }

    // Gauss quadrature of Bᵀ D B (fem1d: E A N' N'), weight t or 2πr in 2D.
    template <int dim>
    void MeshedBar<dim>::element_stiffness(const FEValues<dim> &fv, const ElasticMatrix &D,
                                           FullMatrix<double> &ke) const
    {
      const unsigned nd = ke.m();
      const bool axi = settings_.model == BarModel::axisymmetric;
      ke = 0.0;
      std::vector<std::array<double, 4>> B(nd);
      for (unsigned q = 0; q < fv.n_quadrature_points; ++q)
        {
          if constexpr (dim == 1)
            {
              const double w = settings_.youngs_modulus * area * fv.JxW(q);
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
                  if (local_component_[i] == 0)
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
                  for (int a = 0; a < ns; ++a)
                    for (int b = 0; b < ns; ++b)
                      DB[a] += D[a][b] * B[i][b];
                  for (unsigned j = 0; j < nd; ++j)
                    {
                      double sum = 0.0;
                      for (int a = 0; a < ns; ++a)
                        sum += DB[a] * B[j][a];
                      ke(i, j) += w * sum;
                    }
                }
            }
        }
    }

    // Diagonal mass: Gauss-Lobatto nodal quadrature, where the diagonal of
    // the consistent matrix is the lumped mass itself; on the axis (r = 0
    // carries no GL weight) the diagonal of the exact consistent mass,
    // scaled to the element's mass (HRZ lumping).
    template <int dim>
    void MeshedBar<dim>::element_masses(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                        RowElement &row) const
    {
      const bool on_axis = settings_.model == BarModel::axisymmetric && cell->center()[dim - 1] < 1.0001 * h[1];
      const unsigned p = settings_.degree;
      const UpdateFlags flags = update_values | update_quadrature_points | update_JxW_values;
      FEValues<dim> fmv(mapping_, *fe_, on_axis ? Quadrature<dim>(QGauss<dim>(p + 2)) : QGaussLobatto<dim>(p + 1),
                        flags);
      fmv.reinit(cell);
      const unsigned nd = fe_->n_dofs_per_cell();
      std::vector<double> me(nd, 0.0);
      double cell_mass = 0.0;
      for (unsigned q = 0; q < fmv.n_quadrature_points; ++q)
        {
          const double w = settings_.density * fmv.JxW(q) *
                           (dim == 1 ? area : radial_factor(fmv.quadrature_point(q)[dim - 1]));
          cell_mass += w;
          for (unsigned i = 0; i < nd; ++i)
            me[i] += w * fmv.shape_value(i, q) * fmv.shape_value(i, q);
        }
      row.cell_mass = cell_mass;
      row.mass.assign(nd, 0.0);
      for (unsigned c = 0; c < unsigned(dim); ++c)
        {
          double sum = 0.0;
          for (unsigned i = 0; i < nd; ++i)
            if (local_component_[i] == c)
              sum += me[i];
          for (unsigned i = 0; i < nd; ++i)
            if (local_component_[i] == c)
              row.mass[i] = me[i] * cell_mass / sum;
        }
    }

    // u_r = 0 on the axis, u_x = 0 at fixed ends.
    template <int dim>
    void MeshedBar<dim>::constrain()
    {
      const BarSettings &s = settings_;
      const double tol = 1e-9 * s.length;
      for (unsigned i = 0; i < points.size(); ++i)
        {
          if (s.model == BarModel::axisymmetric && component[i] == 1 && std::abs(points[i][1]) < tol)
            constrained[i] = true;
          for (unsigned e = 0; e < 2; ++e)
            if (s.end_condition[e] == EndCondition::fixed && component[i] == 0 &&
                std::abs(points[i][0] - (e == 0 ? 0.0 : s.length)) < tol)
              constrained[i] = true;
        }
      if (stiffness_operator == StiffnessOperator::matrix_free)
        cell_K.set_constrained(constrained);
      else
        for (auto it = K.begin(); it != K.end(); ++it)
          if (constrained[it->row()] || constrained[it->column()])
            it->value() = 0.0;
    }

    // The face's nodes by lateral coordinate, their areas and edges (the
    // trace), and the dashpots on them.
    template <int dim>
    void MeshedBar<dim>::build_face(unsigned e)
    {
      const double tol = 1e-9 * settings_.length;
      const double x = e == 0 ? 0.0 : settings_.length;
      std::vector<std::pair<double, unsigned>> ax, lat;
      for (unsigned i = 0; i < points.size(); ++i)
        if (std::abs(points[i][0] - x) < tol)
          (component[i] == 0 ? ax : lat).push_back({points[i][1], i});
      std::sort(ax.begin(), ax.end());
      std::sort(lat.begin(), lat.end());
      std::vector<FaceTrace::Node> nodes(ax.size());
      std::map<unsigned, unsigned> node_of_dof;
      for (unsigned k = 0; k < ax.size(); ++k)
        {
          nodes[k].axial_dof = ax[k].second;
          nodes[k].lateral_dof = dim == 1 ? numbers::invalid_unsigned_int : lat[k].second;
          nodes[k].lateral = ax[k].first;
          node_of_dof[ax[k].second] = k;
        }
      std::vector<std::vector<unsigned>> edges;
      if constexpr (dim == 1)
        {
          nodes[0].area = area;
          edges.push_back({0});
        }
      else
        integrate_face(nodes.data(), node_of_dof, x, edges);
      Dashpots &d = dashpots[e];
      for (const FaceTrace::Node &n : nodes)
        {
          d.axial.push_back(settings_.density * c_normal_ * n.area);
          d.lateral.push_back(dim == 1 ? 0.0 : settings_.density * c_shear_ * n.area);
        }
      faces[e] = FaceTrace(x, std::move(nodes), std::move(edges), area);
    }

    // Exact face integrals of the shape functions (weight t or 2πr) into the
    // nodes' areas, and each boundary cell face's nodes as an edge of the trace.
    template <int dim>
    void MeshedBar<dim>::integrate_face(FaceTrace::Node *nodes, const std::map<unsigned, unsigned> &node_of_dof,
                                        double x, std::vector<std::vector<unsigned>> &edges) const
    {
      if constexpr (dim > 1)
        {
          const double tol = 1e-9 * settings_.length;
          const QGauss<dim - 1> qf(settings_.degree + 2);
          FEFaceValues<dim> ffv(mapping_, *fe_, qf, update_values | update_quadrature_points | update_JxW_values);
          std::vector<types::global_dof_index> dofs(fe_->n_dofs_per_cell());
          for (const auto &cell : dof_handler_.active_cell_iterators())
            for (unsigned fi = 0; fi < cell->n_faces(); ++fi)
              {
                if (!cell->face(fi)->at_boundary() || std::abs(cell->face(fi)->center()[0] - x) > tol)
                  continue;
                ffv.reinit(cell, fi);
                cell->get_dof_indices(dofs);
                std::vector<std::pair<double, unsigned>> edge_nodes;
                for (unsigned i = 0; i < dofs.size(); ++i)
                  {
                    const auto it = node_of_dof.find(dofs[i]);
                    if (it == node_of_dof.end())
                      continue;
                    edge_nodes.push_back({points[dofs[i]][1], it->second});
                    double integral = 0.0;
                    for (unsigned q = 0; q < qf.size(); ++q)
                      integral += ffv.shape_value(i, q) * ffv.JxW(q) * radial_factor(ffv.quadrature_point(q)[1]);
                    nodes[it->second].area += integral;
                  }
                std::sort(edge_nodes.begin(), edge_nodes.end());
                std::vector<unsigned> edge;
                for (const auto &[lateral, k] : edge_nodes)
                  edge.push_back(k);
                edges.push_back(edge);
              }
          std::sort(edges.begin(), edges.end(), [nodes](const std::vector<unsigned> &a, const std::vector<unsigned> &b) {
            return nodes[a.front()].lateral < nodes[b.front()].lateral;
          });
        }
      else
        (void)nodes, (void)node_of_dof, (void)x, (void)edges;
    }

    template <int dim>
    BarDiscretisation::Stencil MeshedBar<dim>::locate(double x, double lateral) const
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
        if (local_component_[i] == 0)
          {
            st.dofs.push_back(dofs[i]);
            st.value.push_back(fv.shape_value(i, 0));
            st.dx.push_back(fv.shape_grad(i, 0)[0]);
          }
      return st;
    }

    template <int dim>
    std::vector<double> MeshedBar<dim>::nodal_axial_strain(const Vector<double> &u) const
    {
      // The gradient is continuous inside a cell and jumps across cells: a
      // node's value averages the cells it belongs to.
      const Quadrature<dim> nodes(fe_->get_unit_support_points());
      FEValues<dim> fv(mapping_, *fe_, nodes, update_gradients);
      const unsigned n_local = fe_->n_dofs_per_cell();
      std::vector<types::global_dof_index> dofs(n_local);
      std::vector<double> sum(u.size(), 0.0), cells(u.size(), 0.0);
      for (const auto &cell : dof_handler_.active_cell_iterators())
        {
          fv.reinit(cell);
          cell->get_dof_indices(dofs);
          for (unsigned q = 0; q < n_local; ++q)
            {
              if (local_component_[q] != 0)
                continue;
              double gradient = 0.0;
              for (unsigned j = 0; j < n_local; ++j)
                if (local_component_[j] == 0)
                  gradient += u[dofs[j]] * fv.shape_grad_component(j, q, 0)[0];
              sum[dofs[q]] += gradient;
              cells[dofs[q]] += 1.0;
            }
        }
      for (std::size_t i = 0; i < sum.size(); ++i)
        if (cells[i] > 0)
          sum[i] /= cells[i];
      return sum;
    }
  } // namespace

  std::unique_ptr<BarDiscretisation> discretise(const BarSettings &settings)
  {
    if (settings.model == BarModel::fem1d)
      return std::make_unique<MeshedBar<1>>(settings);
    return std::make_unique<MeshedBar<2>>(settings);
  }
} // namespace kolsky::fem
