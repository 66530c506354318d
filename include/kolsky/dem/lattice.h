#pragma once

#include <kolsky/dem/model.h>

#include <cstddef>
#include <vector>

namespace kolsky::dem
{
  /// Where a regular packing put its particles.
  struct LatticeLayout
  {
    std::size_t columns = 0, rows = 0;
    std::size_t first = 0;             ///< index of the first particle added
    double spacing = 0;                ///< centre distance 2R [m]
    double row_pitch = 0;              ///< distance between rows [m]
    std::vector<std::size_t> bottom_row, top_row, left_column, right_column;
    double x_min = 0, x_max = 0, y_min = 0, y_max = 0; ///< extent of the disks [m]
  };

  /// A hexagonal (triangular) packing of equal disks touching along rows:
  /// row k has its centres at x0 + R + 2R i (+R on odd rows), y0 + R + sqrt(3) R k.
  LatticeLayout add_hexagonal_lattice(Model &model, std::size_t columns, std::size_t rows, double radius,
                                      double density, double x0 = 0.0, double y0 = 0.0,
                                      std::uint8_t mineral = 0, std::int32_t grain = 0);
  /// A square packing: centres at x0 + R + 2R i, y0 + R + 2R k.
  LatticeLayout add_square_lattice(Model &model, std::size_t columns, std::size_t rows, double radius,
                                   double density, double x0 = 0.0, double y0 = 0.0,
                                   std::uint8_t mineral = 0, std::int32_t grain = 0);
} // namespace kolsky::dem
