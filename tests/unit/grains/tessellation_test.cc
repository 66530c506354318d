#include <kolsky/grains/grains.h>

#include <gtest/gtest.h>

#include <chrono>
#include <iostream>

using namespace kolsky::grains;

// Paper Table 3 fractions and mean sizes, Table 1 spreads (Table 3 for "others").
TEST(Tessellation, PaperDiscMeetsFractions)
{
  PackingParameters P;
  const Packing packing = build_packing(P);
  TessellationParameters T;
  T.minerals = {{"quartz", 0.279, 1.43e-3, 3.2},
                {"feldspar", 0.498, 2.42e-3, 5.4},
                {"biotite", 0.196, 0.98e-3, 2.6},
                {"others", 0.027, 1.17e-3, 3.7}};
  T.seed = 3;
  TessellationReport rep;
  const auto t0    = std::chrono::steady_clock::now();
  const GrainMap g = synthetic_grains(packing, T, &rep);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(g.particle_grain.size(), packing.size());
  for (const auto id : g.particle_grain)
    ASSERT_LT(id, g.grains());
  const auto s = grain_statistics(packing, g);
  std::cout << "tessellation.iterations = " << rep.iterations << "\ntessellation.time = " << sec << " s\n"
            << "grains.count = " << s.grains << "\ngrains.mean_size = " << s.mean_size * 1e3 << " mm\n"
            << "grains.particles_per_grain = " << s.particles_per_grain << " (" << s.min_particles << " .. "
            << s.max_particles << ")\n";
  for (std::size_t m = 0; m < T.minerals.size(); ++m)
    {
      const auto &M = s.minerals[m];
      std::cout << "grains." << M.name << ": fraction = " << M.fraction << " (target " << T.minerals[m].fraction
                << "), grains = " << M.grains << ", mean = " << M.mean_size * 1e3 << " mm (target "
                << T.minerals[m].mean_size * 1e3 << "), max = " << M.max_size * 1e3 << " mm, particles a grain = " << M.particles_per_grain << "\n";
      EXPECT_NEAR(M.fraction, T.minerals[m].fraction, 0.01) << M.name;
      // Cells are sized to their drawn targets; boundary cells are cut, so the
      // mean lands a little below. 10 % is well inside the mineral contrasts.
      EXPECT_NEAR(M.mean_size, T.minerals[m].mean_size, 0.10 * T.minerals[m].mean_size) << M.name;
    }
  EXPECT_EQ(s.grains, g.grains());
}

TEST(Tessellation, ConsistentGrainStatistics)
{
  // Two grains of known particle areas on a square.
  Packing p;
  p.shape.kind  = SpecimenShape::Kind::rectangle;
  p.shape.width = p.shape.height = 1;
  p.centres = {{-0.25, 0}, {0.25, 0.25}, {0.25, -0.25}};
  p.radii   = {0.2, 0.1, 0.1};
  GrainMap g;
  g.minerals       = {"a", "b"};
  g.particle_grain = {0, 1, 1};
  g.grain_mineral  = {0, 1};
  const auto s     = grain_statistics(p, g);
  EXPECT_NEAR(s.minerals[0].fraction, 0.04 / 0.06, 1e-12);
  const double phi = M_PI * 0.06;
  EXPECT_NEAR(s.minerals[0].mean_size, 2 * std::sqrt(M_PI * 0.04 / phi / M_PI), 1e-12);
  EXPECT_EQ(s.min_particles, 1u);
  EXPECT_EQ(s.max_particles, 2u);
}
