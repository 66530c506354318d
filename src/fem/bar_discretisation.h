#pragma once

// The parts of fem::Bar behind its header: the discretisation the mesh and
// assembly build (bar_assembly.cc) and the state the time loop advances
// (bar_stepping.cc). Only the fem sources include this file.

#include <kolsky/fem/bar.h>
#include <kolsky/fem/cell_stiffness.h>
#include <kolsky/fem/face_trace.h>

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace kolsky::fem
{
  /// Everything the time loop needs of the mesh, free of the mesh dimension;
  /// the dimension-dependent part (bar_assembly.cc) builds it and locates
  /// points in the mesh. Fixed once built.
  class BarDiscretisation
  {
  public:
    virtual ~BarDiscretisation() = default;

    /// The axial component's shape functions of the cell holding a point.
    struct Stencil
    {
      std::vector<unsigned> dofs;
      std::vector<double> value, dx; // shape value and x-derivative of the axial component
    };
    virtual Stencil locate(double x, double lateral) const = 0;

    /// du_x/dx of the displacement `u` at every axial dof's node, the mean of
    /// the cells that share the node (0 at lateral dofs).
    virtual std::vector<double> nodal_axial_strain(const dealii::Vector<double> &u) const = 0;

    /// dst = K src with the operator in use.
    void apply_stiffness(const dealii::Vector<double> &src, dealii::Vector<double> &dst) const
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
    dealii::Vector<double> mass;
    std::vector<bool> constrained;
    std::vector<std::array<double, 2>> points;
    std::vector<unsigned> component;
    unsigned n_cells = 0;
    std::array<double, 2> h{{0.0, 0.0}};
    double area = 0.0, thickness = 0.0, total_mass = 0.0;

    FaceTrace faces[2];
    /// Dashpot coefficients of each face node, N s/m: axial (ρ c A_k) and lateral (ρ c_S A_k).
    struct Dashpots
    {
      std::vector<double> axial, lateral;
    };
    Dashpots dashpots[2];
  };

  /// Meshes and assembles the bar the settings describe (settings checked by Bar).
  std::unique_ptr<BarDiscretisation> discretise(const BarSettings &settings);

  /// What the time loop advances: the nodal vectors, the loads and energy
  /// bookkeeping of each end face, and the gauges.
  struct BarState
  {
    dealii::Vector<double> u, v, a, f, ku;

    struct FaceLoad
    {
      std::shared_ptr<const Pulse> pulse;
      std::vector<double> pending; // axial external force per face node for the next compute_forces, N
      double applied_total = 0.0;
      // energy bookkeeping: per face node, the last step's displacement
      // increments, external force and dashpot forces (axial, lateral)
      std::vector<double> du_axial, du_lateral, fext_prev, fd_axial_prev, fd_lateral_prev;
    };
    FaceLoad faces[2];
    bool forces_fresh = false;
    double dashpot_work = 0.0, external_work = 0.0;

    std::vector<BarDiscretisation::Stencil> gauges;

    BarState(unsigned n_dofs, const FaceTrace (&traces)[2]);
  };
} // namespace kolsky::fem
