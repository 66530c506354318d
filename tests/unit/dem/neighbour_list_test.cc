// The neighbour list: binning, candidate pairs against all pairs, the
// history-keeping merge, and the CSR gather.
#include <kolsky/dem/neighbour_list.h>

#include <gtest/gtest.h>

#include <random>
#include <set>

using namespace kolsky::dem;

namespace
{
  Particles random_particles(std::size_t n, std::uint64_t seed)
  {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Particles p;
    for (std::size_t q = 0; q < n; ++q)
      p.add(u(rng) * 2e-3, u(rng) * 1e-3, 2e-5 + 4e-5 * u(rng), 2650, 1e-4, 0, std::int32_t(q % 7));
    return p;
  }
} // namespace

TEST(DemNeighbourList, BinsHoldEveryParticleOnceInItsCell)
{
  const Particles p    = random_particles(500, 1);
  const kolsky::core::CellGrid grid = bin_particles(p, 1.5e-4);
  ASSERT_GE(grid.cell_size(), 1.5e-4);
  const auto &items = grid.items(), &start = grid.cell_start();
  ASSERT_EQ(items.size(), p.size());
  std::set<std::uint32_t> seen(items.begin(), items.end());
  EXPECT_EQ(seen.size(), p.size());
  double x0 = p.x[0], y0 = p.y[0];
  for (std::size_t q = 0; q < p.size(); ++q)
    x0 = std::min(x0, p.x[q]), y0 = std::min(y0, p.y[q]);
  for (std::size_t c = 0; c + 1 < start.size(); ++c)
    for (std::uint32_t k = start[c]; k < start[c + 1]; ++k)
      {
        const std::uint32_t q = items[k];
        const long cx = std::min<long>(grid.nx() - 1, long((p.x[q] - x0) / grid.cell_size()));
        const long cy = std::min<long>(grid.ny() - 1, long((p.y[q] - y0) / grid.cell_size()));
        EXPECT_EQ(std::size_t(cy * grid.nx() + cx), c);
      }
}

TEST(DemNeighbourList, CandidatePairsAreAllPairsWithinReach)
{
  const Particles p   = random_particles(400, 2);
  const double reach  = 1e-5;
  const auto keys     = candidate_pairs(p, reach);
  std::vector<std::uint64_t> brute;
  for (std::uint32_t a = 0; a < p.size(); ++a)
    for (std::uint32_t b = a + 1; b < p.size(); ++b)
      {
        const double dx = p.x[b] - p.x[a], dy = p.y[b] - p.y[a], r = p.radius[a] + p.radius[b] + reach;
        if (dx * dx + dy * dy < r * r)
          brute.push_back(pair_key(a, b));
      }
  EXPECT_EQ(keys, brute);
}

TEST(DemNeighbourList, MergeKeepsHistoryAndBondsOutOfReach)
{
  Particles p = random_particles(4, 3);
  Contacts old;
  old.resize(3);
  old.make_fresh(0, 0, 1, 0);
  old.make_fresh(1, 0, 2, 0);
  old.make_fresh(2, 1, 3, 0);
  old.fs_linear[0] = 1.5;               // stays listed: keeps its shear force
  old.state[1]     = contact_bonded;    // out of reach, but bonded: stays
  old.fs_bond[1]   = 2.5;
  old.fs_linear[2] = 3.5;               // out of reach, unbonded: goes
  const std::vector<std::uint64_t> keys{pair_key(0, 1), pair_key(2, 3)};
  const Contacts m = merge_contacts(old, keys, p);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m.i[0], 0u);
  EXPECT_EQ(m.j[0], 1u);
  EXPECT_EQ(m.fs_linear[0], 1.5);
  EXPECT_EQ(m.i[1], 0u);
  EXPECT_EQ(m.j[1], 2u);
  EXPECT_EQ(m.fs_bond[1], 2.5);
  EXPECT_EQ(m.state[1], contact_bonded);
  EXPECT_EQ(m.i[2], 2u);
  EXPECT_EQ(m.j[2], 3u);
  EXPECT_EQ(m.state[2], 0);
  EXPECT_EQ(m.fs_linear[2], 0.0);
  EXPECT_EQ(m.klass[2], contact_class_of(p, 2, 3));
}

TEST(DemNeighbourList, GatherSumsEachParticlesContacts)
{
  Particles p = random_particles(300, 4);
  Contacts c;
  NeighbourList list;
  list.rebuild(c, p, 0.0, 0.0);
  ASSERT_GT(c.size(), 10u);
  EXPECT_TRUE(list.valid());
  EXPECT_FALSE(list.needs_rebuild(0.0));
  std::vector<double> fx(p.size(), 0.0), fy(p.size(), 0.0), mo(p.size(), 0.0);
  for (std::size_t k = 0; k < c.size(); ++k)
    {
      c.fx[k] = double(k % 13) - 6, c.fy[k] = double(k % 5), c.mi[k] = 0.25 * double(k % 3), c.mj[k] = -1.0;
      fx[c.i[k]] += c.fx[k], fx[c.j[k]] -= c.fx[k];
      fy[c.i[k]] += c.fy[k], fy[c.j[k]] -= c.fy[k];
      mo[c.i[k]] += c.mi[k], mo[c.j[k]] += c.mj[k];
    }
  list.gather(c, p, 0, p.size());
  for (std::size_t q = 0; q < p.size(); ++q)
    {
      EXPECT_DOUBLE_EQ(p.fx[q], fx[q]);
      EXPECT_DOUBLE_EQ(p.fy[q], fy[q]);
      EXPECT_DOUBLE_EQ(p.moment[q], mo[q]);
    }
  // moving more than half the skin asks for a rebuild
  list.add_travel(0.51 * list.skin());
  EXPECT_TRUE(list.needs_rebuild(0.0));
}
