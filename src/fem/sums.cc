#include <kolsky/fem/sums.h>

#include <deal.II/lac/vector_operations_internal.h>

#include <cmath>
#include <stdexcept>

namespace kolsky::fem
{
  // deal.II's own serial summation (what Vector::operator* does on one
  // thread): pairwise over blocks fixed by the length, vectorised, so that
  // a run on one thread keeps the bits it has always had.
  double dot(const dealii::Vector<double> &a, const dealii::Vector<double> &b)
  {
    if (a.size() != b.size())
      throw std::logic_error("fem::dot: vectors of different lengths");
    double sum = 0.0;
    if (a.size() == 0)
      return sum;
    const dealii::internal::VectorOperations::Dot<double, double> op(a.begin(), b.begin());
    dealii::internal::VectorOperations::accumulate_recursive(op, 0, a.size(), sum);
    return sum;
  }

  double l2_norm(const dealii::Vector<double> &a)
  {
    double sum = 0.0;
    if (a.size() == 0)
      return sum;
    const dealii::internal::VectorOperations::Norm2<double, double> op(a.begin());
    dealii::internal::VectorOperations::accumulate_recursive(op, 0, a.size(), sum);
    return std::sqrt(sum);
  }
} // namespace kolsky::fem
