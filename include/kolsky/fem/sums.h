#pragma once

#include <deal.II/lac/vector.h>

namespace kolsky::fem
{
  /// Sums over the nodal vectors of a bar whose bits do not depend on the
  /// thread count. deal.II's Vector::operator* and l2_norm() split a long
  /// vector into 4 × (threads) chunks and add the chunk sums, so that their
  /// rounding, and every step size and energy computed from them, changes
  /// with the number of threads. These sum on one thread, pairwise over
  /// blocks fixed by the length alone: the bits Vector::operator* gives on
  /// one thread.
  double dot(const dealii::Vector<double> &a, const dealii::Vector<double> &b);
  /// sqrt(dot(a, a)).
  double l2_norm(const dealii::Vector<double> &a);
} // namespace kolsky::fem
