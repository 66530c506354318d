#include <kolsky/fem/cell_stiffness.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace kolsky::fem
{
  void CellStiffness::reinit(unsigned n_dofs, const std::vector<bool> &axial)
  {
    n_ = n_dofs;
    nd_ = axial.size();
    axial_.assign(axial.begin(), axial.end());
    first_axial_ = std::find(axial.begin(), axial.end(), true) - axial.begin();
    if (first_axial_ == nd_)
      throw std::logic_error("CellStiffness: a cell without axial dofs");
    matrices_.clear();
    cell_dofs_.clear();
    cell_matrix_.clear();
    constrained_.clear();
  }

  unsigned CellStiffness::add_element_matrix(const dealii::FullMatrix<double> &ke)
  {
    if (ke.m() != nd_ || ke.n() != nd_)
      throw std::logic_error("CellStiffness: element matrix of the wrong size");
    for (unsigned j = 0; j < nd_; ++j)
      for (unsigned i = 0; i < nd_; ++i)
        matrices_.push_back(ke(i, j));
    return n_element_matrices() - 1;
  }

  void CellStiffness::add_cell(const std::vector<unsigned> &dofs, unsigned element_matrix)
  {
    cell_dofs_.insert(cell_dofs_.end(), dofs.begin(), dofs.end());
    cell_matrix_.push_back(element_matrix);
  }

  void CellStiffness::set_constrained(const std::vector<bool> &constrained)
  {
    constrained_.clear();
    for (unsigned i = 0; i < constrained.size(); ++i)
      if (constrained[i])
        constrained_.push_back(i);
    masked_.reinit(constrained_.empty() ? 0 : n_);
  }

  // The cell size is a template argument so that the element product unrolls
  // and vectorises; column-major storage makes it a sequence of axpys, which
  // the compiler vectorises without reassociating sums.
  template <unsigned nd>
  void CellStiffness::apply(dealii::Vector<double> &dst, const dealii::Vector<double> &src) const
  {
    const unsigned n_cells = cell_matrix_.size();
    const unsigned *dofs = cell_dofs_.data();
    for (unsigned c = 0; c < n_cells; ++c, dofs += nd)
    {
      const double *ke = matrices_.data() + std::size_t(cell_matrix_[c]) * nd * nd;
      std::array<double, nd> x, y{};
      const double shift = src[dofs[first_axial_]];
      for (unsigned j = 0; j < nd; ++j)
        x[j] = src[dofs[j]] - axial_[j] * shift;
      for (unsigned j = 0; j < nd; ++j)
        for (unsigned i = 0; i < nd; ++i)
          y[i] += ke[j * nd + i] * x[j];
      for (unsigned i = 0; i < nd; ++i)
        dst[dofs[i]] += y[i];
    }
  }

  void CellStiffness::vmult(dealii::Vector<double> &dst, const dealii::Vector<double> &src) const
  {
    const dealii::Vector<double> *in = &src;
    if (!constrained_.empty())
    {
      masked_ = src;
      for (unsigned i : constrained_)
        masked_[i] = 0.0;
      in = &masked_;
    }
    dst.reinit(n_);
    // FE_Q of order 1..4: (p + 1) dofs a 1D cell, 2 (p + 1)² a 2D one
    switch (nd_)
    {
      case 2: apply<2>(dst, *in); break;
      case 3: apply<3>(dst, *in); break;
      case 4: apply<4>(dst, *in); break;
      case 5: apply<5>(dst, *in); break;
      case 8: apply<8>(dst, *in); break;
      case 18: apply<18>(dst, *in); break;
      case 32: apply<32>(dst, *in); break;
      case 50: apply<50>(dst, *in); break;
      default: throw std::logic_error("CellStiffness: no kernel for " + std::to_string(nd_) + " dofs a cell");
    }
    for (unsigned i : constrained_)
      dst[i] = 0.0;
  }
} // namespace kolsky::fem
