#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace kolsky::core
{
  /// A uniform grid of square cells over a rectangle, for finding points near
  /// a point: with cells at least as wide as the largest interaction distance,
  /// the 3x3 block of cells around a point holds every point within that
  /// distance of it.
  ///
  /// Points go in by a counting sort into compressed rows (`cell_start`,
  /// `items`: the points of cell c are items[cell_start[c] .. cell_start[c+1]),
  /// in increasing index), or one at a time by `insert` after the build, for
  /// a set that grows while it is searched (an advancing front). A cell's points
  /// are visited in the built order, then in the order of insertion, so the
  /// order of a search never depends on how the grid stores them. Storage is
  /// contiguous and kept from one build to the next: a rebuild of the same size
  /// allocates nothing, and queries never do.
  ///
  /// Points outside the rectangle fall into its border cells (clamped), so
  /// every point has a cell; only the grid's efficiency, not its answers,
  /// depends on the rectangle covering the points.
  class CellGrid
  {
  public:
    static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

    CellGrid() = default;
    /// nx by ny cells of side `cell` with the lower left corner at (x0, y0).
    CellGrid(double x0, double y0, double cell, int nx, int ny) { reset(x0, y0, cell, nx, ny); }
    /// The square [-half_width, half_width]^2 in ceil(2 half_width / cell)
    /// cells a side (at least one), each `cell` wide.
    static CellGrid square(double half_width, double cell)
    {
      const int n = std::max(1, int(std::ceil(2 * half_width / cell)));
      return CellGrid(-half_width, -half_width, cell, n, n);
    }

    /// New geometry; empties the grid, keeps the storage.
    void reset(double x0, double y0, double cell, int nx, int ny)
    {
      x0_ = x0, y0_ = y0, cell_ = cell, nx_ = std::max(1, nx), ny_ = std::max(1, ny);
      cell_start_.assign(cells() + 1, 0);
      items_.clear();
      head_.assign(cells(), none);
      tail_.assign(cells(), none);
      chain_.clear();
      chain_next_.clear();
    }

    int nx() const { return nx_; }
    int ny() const { return ny_; }
    std::size_t cells() const { return std::size_t(nx_) * std::size_t(ny_); }
    double cell_size() const { return cell_; }

    /// Column and row of a coordinate, clamped to the grid.
    int column(double x) const { return clamped((x - x0_) / cell_, nx_); }
    int row(double y) const { return clamped((y - y0_) / cell_, ny_); }
    /// The cell of column i and row j.
    std::size_t cell_index(int i, int j) const { return std::size_t(j) * std::size_t(nx_) + std::size_t(i); }
    std::size_t cell_of(double x, double y) const { return cell_index(column(x), row(y)); }

    /// Sorts points 0 .. n-1 into their cells; `position(i)` gives point i
    /// as {x, y} (a std::pair, or anything a structured binding splits in two).
    /// Drops points inserted before.
    template <typename Position>
    void build(std::size_t n, const Position &position)
    {
      std::fill(cell_start_.begin(), cell_start_.end(), 0u);
      item_cell_.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        {
          const auto [x, y] = position(i);
          item_cell_[i]     = std::uint32_t(cell_of(x, y));
          ++cell_start_[item_cell_[i] + 1];
        }
      for (std::size_t c = 0; c < cells(); ++c)
        cell_start_[c + 1] += cell_start_[c];
      fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
      items_.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        items_[fill_[item_cell_[i]]++] = std::uint32_t(i);
      if (!chain_.empty()) // the chains are all empty unless points were inserted
        {
          std::fill(head_.begin(), head_.end(), none);
          std::fill(tail_.begin(), tail_.end(), none);
          chain_.clear();
          chain_next_.clear();
        }
    }

    /// Adds point `id` at (x, y) after those of the last build.
    void insert(std::uint32_t id, double x, double y)
    {
      const std::size_t c   = cell_of(x, y);
      const auto link       = std::uint32_t(chain_.size());
      chain_.push_back(id);
      chain_next_.push_back(none);
      (tail_[c] == none ? head_[c] : chain_next_[tail_[c]]) = link;
      tail_[c] = link;
    }

    /// The built points, cell by cell (see the class comment).
    const std::vector<std::uint32_t> &cell_start() const { return cell_start_; }
    const std::vector<std::uint32_t> &items() const { return items_; }

    /// f(id) for every point of cell c: the built ones, then the inserted ones.
    template <typename F>
    void for_each_in_cell(std::size_t c, F &&f) const
    {
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
        f(items_[k]);
      for (std::uint32_t k = head_[c]; k != none; k = chain_next_[k])
        f(chain_[k]);
    }

    /// f(id) for every point in the 3x3 block of cells around the cell of
    /// (x, y), rows from the bottom, cells from the left.
    template <typename F>
    void for_each_near(double x, double y, F &&f) const
    {
      const int cx = column(x), cy = row(y);
      for (int r = std::max(0, cy - 1); r <= std::min(ny_ - 1, cy + 1); ++r)
        for (int c = std::max(0, cx - 1); c <= std::min(nx_ - 1, cx + 1); ++c)
          for_each_in_cell(cell_index(c, r), f);
    }

  private:
    /// int(t) clamped to [0, n - 1]; NaN to 0.
    static int clamped(double t, int n)
    {
      if (!(t > 0))
        return 0;
      return t >= double(n - 1) ? n - 1 : int(t);
    }

    double x0_ = 0, y0_ = 0, cell_ = 1;
    int nx_ = 1, ny_ = 1;
    std::vector<std::uint32_t> cell_start_{0, 0}, items_;
    std::vector<std::uint32_t> item_cell_, fill_; // scratch of build, kept for the next one
    // Points inserted after the build: a chain per cell in insertion order.
    std::vector<std::uint32_t> head_{none}, tail_{none}, chain_, chain_next_;
  };
} // namespace kolsky::core
