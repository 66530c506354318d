#include <kolsky/core/cell_grid.h>

#include <gtest/gtest.h>

#include <random>
#include <utility>

using kolsky::core::CellGrid;

TEST(CellGrid, CellsAreClampedToTheRectangle)
{
  const CellGrid g(0.0, -1.0, 0.5, 4, 2); // [0, 2] x [-1, 0]
  EXPECT_EQ(g.cells(), 8u);
  EXPECT_EQ(g.column(0.74), 1);
  EXPECT_EQ(g.column(-3.0), 0);
  EXPECT_EQ(g.column(99.0), 3);
  EXPECT_EQ(g.row(-0.2), 1);
  EXPECT_EQ(g.cell_of(1.9, -0.9), 3u);
  const CellGrid s = CellGrid::square(1.0, 0.3); // ceil(2 / 0.3) = 7 cells a side
  EXPECT_EQ(s.nx(), 7);
  EXPECT_EQ(s.column(-1.0), 0);
}

TEST(CellGrid, NeighbourSearchFindsEveryPointWithinOneCell)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::pair<double, double>> p(500);
  for (auto &q : p)
    q = {u(rng), u(rng)};
  const double reach = 0.15;
  auto grid = CellGrid::square(1.0, reach);
  grid.build(p.size(), [&](std::size_t i) { return p[i]; });
  // CSR: every point once, cells in increasing index order.
  ASSERT_EQ(grid.items().size(), p.size());
  ASSERT_EQ(grid.cell_start().back(), p.size());
  for (std::size_t c = 0; c < grid.cells(); ++c)
    for (auto k = grid.cell_start()[c]; k + 1 < grid.cell_start()[c + 1]; ++k)
      EXPECT_LT(grid.items()[k], grid.items()[k + 1]);
  for (std::size_t i = 0; i < p.size(); ++i)
    {
      std::vector<std::uint32_t> found, brute;
      grid.for_each_near(p[i].first, p[i].second, [&](std::uint32_t j) {
        if (std::hypot(p[j].first - p[i].first, p[j].second - p[i].second) < reach)
          found.push_back(j);
      });
      for (std::uint32_t j = 0; j < p.size(); ++j)
        if (std::hypot(p[j].first - p[i].first, p[j].second - p[i].second) < reach)
          brute.push_back(j);
      std::sort(found.begin(), found.end());
      EXPECT_EQ(found, brute);
    }
}

TEST(CellGrid, InsertedPointsFollowTheBuiltOnesInOrder)
{
  auto grid = CellGrid::square(1.0, 1.0); // 2 x 2 cells
  const std::vector<std::pair<double, double>> built{{0.5, 0.5}, {-0.5, -0.5}, {0.6, 0.4}};
  grid.build(built.size(), [&](std::size_t i) { return built[i]; });
  grid.insert(7, 0.2, 0.9);
  grid.insert(5, 0.9, 0.1);
  std::vector<std::uint32_t> in_cell;
  grid.for_each_in_cell(grid.cell_of(0.5, 0.5), [&](std::uint32_t j) { in_cell.push_back(j); });
  EXPECT_EQ(in_cell, (std::vector<std::uint32_t>{0, 2, 7, 5}));
  // A rebuild drops the inserted points and keeps the geometry.
  grid.build(1, [&](std::size_t) { return std::pair(0.5, 0.5); });
  in_cell.clear();
  grid.for_each_near(0.5, 0.5, [&](std::uint32_t j) { in_cell.push_back(j); });
  EXPECT_EQ(in_cell, (std::vector<std::uint32_t>{0}));
}
