#pragma once

#include <deal.II/lac/vector.h>

#include <utility>
#include <vector>

namespace kolsky::fem
{
  /// The trace of a bar's finite-element space on one end face: the face's
  /// nodes ordered by lateral coordinate (y for fem2d, r for axisymmetric, one
  /// node at 0 for fem1d), the share of the face area each node carries, and
  /// the face's shape functions. FE_Q on Gauss-Lobatto nodes restricted to an
  /// element edge of the face is the 1-D Lagrange basis on that edge's p + 1
  /// nodes, so the trace needs only the nodes' lateral coordinates.
  ///
  /// Whatever pushes on a face (a pulse, a striker, the DEM wall of the
  /// coupling) spreads its force with shape_values() and reads the face's
  /// motion back with the same values, so that the work through the face is
  /// one product seen from both sides.
  class FaceTrace
  {
  public:
    struct Node
    {
      unsigned axial_dof = 0;
      unsigned lateral_dof = 0; ///< dealii::numbers::invalid_unsigned_int for fem1d
      double lateral = 0.0;     ///< y or r of the node, m (0 for fem1d)
      double area = 0.0;        ///< ∫ N_k dA over the face (weight t or 2πr), m²
    };

    FaceTrace() = default;
    /// `edges` lists, for each element edge of the face in ascending lateral
    /// order, its face-node indices in ascending lateral order; `area` is the
    /// cross-section A the node areas sum to (up to round-off).
    FaceTrace(double x, std::vector<Node> nodes, std::vector<std::vector<unsigned>> edges, double area);

    double x() const { return x_; } ///< axial coordinate of the undeformed face, m
    unsigned n_nodes() const { return nodes_.size(); }
    const Node &node(unsigned k) const { return nodes_.at(k); }

    /// (face node, shape function value) of the element edge holding
    /// `lateral`, which is clamped to the face. Sums to 1.
    std::vector<std::pair<unsigned, double>> shape_values(double lateral) const;
    /// Area-weighted mean of the axial component of a dof vector over the face.
    double mean(const dealii::Vector<double> &dofs) const;

  private:
    double x_ = 0.0;
    std::vector<Node> nodes_;
    std::vector<std::vector<unsigned>> edges_;
    double area_ = 0.0;
  };
} // namespace kolsky::fem
