#pragma once

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace kolsky::fem
{
  /// The matrix-free stiffness of a bar: K u as a sum over cells of Ke u_e,
  /// with no global matrix. The bars' meshes are uniform, so few cells differ
  /// in their element matrix (one for fem1d and fem2d, one a row of cells for
  /// the axisymmetric bar, whose weight 2πr varies across the radius only);
  /// each distinct matrix is stored once and stays in cache while the cells
  /// stream through their dof indices.
  ///
  /// Constrained dofs behave as in the assembled matrix with their rows and
  /// columns zeroed: they neither feed nor receive forces.
  ///
  /// A bar in flight carries a rigid axial displacement far larger than its
  /// deformation, and Ke annihilates it only up to round-off in every entry;
  /// so each cell subtracts the displacement of its first axial dof from its
  /// axial dofs before the product (exactly a null vector of Ke, in every
  /// model). The forces then keep the round-off of the deformation, not of
  /// the flight, and momentum stays conserved to round-off.
  class CellStiffness
  {
  public:
    /// Empties the operator for n_dofs global dofs and cells of dofs_per_cell;
    /// axial[i]: local dof i is an axial displacement.
    void reinit(unsigned n_dofs, const std::vector<bool> &axial);
    /// Stores an element matrix (dofs_per_cell square); returns its index.
    unsigned add_element_matrix(const dealii::FullMatrix<double> &ke);
    /// A cell with its global dof indices (local order of the element
    /// matrices) and the index of its element matrix.
    void add_cell(const std::vector<unsigned> &dofs, unsigned element_matrix);
    void set_constrained(const std::vector<bool> &constrained);

    unsigned n_element_matrices() const { return matrices_.size() / (nd_ * nd_); }
    /// dst = K src.
    void vmult(dealii::Vector<double> &dst, const dealii::Vector<double> &src) const;

  private:
    template <unsigned nd>
    void apply(dealii::Vector<double> &dst, const dealii::Vector<double> &src) const;

    unsigned n_ = 0, nd_ = 0, first_axial_ = 0;
    std::vector<double> axial_; // 1 for the local axial dofs, else 0
    std::vector<double> matrices_;      // column-major, nd × nd each
    std::vector<unsigned> cell_dofs_;   // nd a cell
    std::vector<unsigned> cell_matrix_; // element matrix of each cell
    std::vector<unsigned> constrained_;
    mutable dealii::Vector<double> masked_; // src with the constrained entries zeroed
  };
} // namespace kolsky::fem
