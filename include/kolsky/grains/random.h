#pragma once

#include <cmath>
#include <cstdint>

namespace kolsky::grains
{
  /// SplitMix64 with Box-Muller normals: the same numbers on every platform
  /// and standard library, so that a seed names one specimen everywhere.
  class SplitMix
  {
  public:
    explicit SplitMix(std::uint64_t seed) : state_(seed ^ 0x9e3779b97f4a7c15ULL) {}
    std::uint64_t next()
    {
      std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      return z ^ (z >> 31);
    }
    /// Uniform in [0, 1).
    double uniform() { return double(next() >> 11) * 0x1.0p-53; }
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    double normal()
    {
      if (has_spare_)
        {
          has_spare_ = false;
          return spare_;
        }
      double u = 0;
      while (u <= 0)
        u = uniform();
      const double v = uniform();
      const double m = std::sqrt(-2 * std::log(u));
      spare_     = m * std::sin(2 * M_PI * v);
      has_spare_ = true;
      return m * std::cos(2 * M_PI * v);
    }

  private:
    std::uint64_t state_;
    double spare_   = 0;
    bool has_spare_ = false;
  };
} // namespace kolsky::grains
