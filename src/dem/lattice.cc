#include <kolsky/core/interrupt.h>
#include <kolsky/dem/lattice.h>

#include <cmath>

namespace kolsky::dem
{
  namespace
  {
    LatticeLayout add_lattice(Model &model, std::size_t columns, std::size_t rows, double radius,
                              double density, double x0, double y0, std::uint8_t mineral,
                              std::int32_t grain, bool hex)
    {
      LatticeLayout l;
      l.columns   = columns;
      l.rows      = rows;
      l.first     = model.particles().size();
      l.spacing   = 2 * radius;
      l.row_pitch = hex ? std::sqrt(3.0) * radius : 2 * radius;
      l.x_min = x0;
      l.y_min = y0;
      l.x_max = x0;
      l.y_max = y0;
      for (std::size_t k = 0; k < rows; ++k)
        {
          core::throw_if_stop_requested("building the lattice");
          for (std::size_t i = 0; i < columns; ++i)
            {
              const double x = x0 + radius + 2 * radius * double(i) + (hex && (k % 2) ? radius : 0.0);
              const double y = y0 + radius + l.row_pitch * double(k);
              const std::size_t p = model.add_particle(x, y, radius, density, mineral, grain);
              l.x_max = std::max(l.x_max, x + radius);
              l.y_max = std::max(l.y_max, y + radius);
              if (k == 0)
                l.bottom_row.push_back(p);
              if (k + 1 == rows)
                l.top_row.push_back(p);
              if (i == 0)
                l.left_column.push_back(p);
              if (i + 1 == columns)
                l.right_column.push_back(p);
            }
        }
      return l;
    }
  } // namespace

  LatticeLayout add_hexagonal_lattice(Model &model, std::size_t columns, std::size_t rows, double radius,
                                      double density, double x0, double y0, std::uint8_t mineral,
                                      std::int32_t grain)
  {
    return add_lattice(model, columns, rows, radius, density, x0, y0, mineral, grain, true);
  }

  LatticeLayout add_square_lattice(Model &model, std::size_t columns, std::size_t rows, double radius,
                                   double density, double x0, double y0, std::uint8_t mineral,
                                   std::int32_t grain)
  {
    return add_lattice(model, columns, rows, radius, density, x0, y0, mineral, grain, false);
  }
} // namespace kolsky::dem
