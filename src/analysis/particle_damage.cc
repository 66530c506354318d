#include <kolsky/analysis/particle_damage.h>

namespace kolsky::analysis
{
  ParticleDamage particle_damage(std::size_t particles,
                                 const std::vector<std::pair<std::uint32_t, std::uint32_t>> &intact,
                                 const std::vector<std::pair<std::uint32_t, std::uint32_t>> &broken)
  {
    ParticleDamage d;
    d.broken.assign(particles, 0.0);
    d.share.assign(particles, 0.0);
    std::vector<double> initial(particles, 0.0);
    for (const auto &[i, j] : intact)
      initial[i] += 1, initial[j] += 1;
    for (const auto &[i, j] : broken)
      {
        d.broken[i] += 1, d.broken[j] += 1;
        initial[i] += 1, initial[j] += 1;
      }
    for (std::size_t p = 0; p < particles; ++p)
      d.share[p] = initial[p] > 0 ? d.broken[p] / initial[p] : 0.0;
    return d;
  }
} // namespace kolsky::analysis
