#include <kolsky/analysis/fragments.h>
#include <kolsky/analysis/particle_damage.h>

#include <gtest/gtest.h>

using namespace kolsky::analysis;

// A chain 0-1-2-3 with a spur 1-4, and particle 5 that never had a bond:
// breaking 1-2 leaves 0 with all of its one bond, 1 with 1 of 3 broken, 2
// with 1 of 2, and splits the chain into {0, 1, 4} and {2, 3}.
TEST(ParticleDamage, CountsTheShareOfEachParticlesBondsBroken)
{
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> intact{{0, 1}, {2, 3}, {1, 4}}, broken{{1, 2}};
  const ParticleDamage d = particle_damage(6, intact, broken);
  const std::vector<double> broken_count{0, 1, 1, 0, 0, 0}, share{0, 1.0 / 3.0, 0.5, 0, 0, 0};
  for (std::size_t p = 0; p < 6; ++p)
    {
      EXPECT_EQ(d.broken[p], broken_count[p]) << "particle " << p;
      EXPECT_DOUBLE_EQ(d.share[p], share[p]) << "particle " << p;
    }
  const Fragments f = find_fragments(std::vector<double>(6, 1.0), intact);
  EXPECT_EQ(f.fragment_of[0], f.fragment_of[1]);
  EXPECT_EQ(f.fragment_of[1], f.fragment_of[4]);
  EXPECT_EQ(f.fragment_of[2], f.fragment_of[3]);
  EXPECT_NE(f.fragment_of[0], f.fragment_of[2]);
  EXPECT_EQ(f.fragment_of[0], 0u) << "the largest fragment is number 0";
}

TEST(ParticleDamage, AllBrokenIsOne)
{
  const ParticleDamage d = particle_damage(3, {}, {{0, 1}, {1, 2}});
  EXPECT_EQ(d.share, (std::vector<double>{1, 1, 1}));
  EXPECT_EQ(d.broken, (std::vector<double>{1, 2, 1}));
}
