#pragma once

// A fixed number of doubles computed together, lane by lane: the value
// type that shows the contact kernels of contact_law.h give on SIMD lanes
// what they give on one double. Every operation is the IEEE operation of
// each lane, so a kernel on Lanes<N> and the same kernel on double agree
// bit for bit.

#include <array>
#include <cmath>
#include <cstddef>

namespace kolsky::dem
{
  template <std::size_t N>
  struct LaneMask
  {
    std::array<bool, N> v{};

    friend LaneMask either(const LaneMask &a, const LaneMask &b)
    {
      LaneMask r;
      for (std::size_t k = 0; k < N; ++k)
        r.v[k] = a.v[k] || b.v[k];
      return r;
    }
  };

  template <std::size_t N>
  struct Lanes
  {
    std::array<double, N> v{};

    Lanes() = default;
    /// Every lane the same value (so that constants mix with lanes).
    Lanes(double a) { v.fill(a); } // NOLINT: implicit on purpose

    template <class F>
    static Lanes map(F f)
    {
      Lanes r;
      for (std::size_t k = 0; k < N; ++k)
        r.v[k] = f(k);
      return r;
    }
    template <class F>
    static LaneMask<N> test(F f)
    {
      LaneMask<N> r;
      for (std::size_t k = 0; k < N; ++k)
        r.v[k] = f(k);
      return r;
    }

    friend Lanes operator+(const Lanes &a, const Lanes &b) { return map([&](std::size_t k) { return a.v[k] + b.v[k]; }); }
    friend Lanes operator-(const Lanes &a, const Lanes &b) { return map([&](std::size_t k) { return a.v[k] - b.v[k]; }); }
    friend Lanes operator*(const Lanes &a, const Lanes &b) { return map([&](std::size_t k) { return a.v[k] * b.v[k]; }); }
    friend Lanes operator/(const Lanes &a, const Lanes &b) { return map([&](std::size_t k) { return a.v[k] / b.v[k]; }); }
    friend Lanes operator-(const Lanes &a) { return map([&](std::size_t k) { return -a.v[k]; }); }
    Lanes &operator+=(const Lanes &b) { return *this = *this + b; }
    Lanes &operator-=(const Lanes &b) { return *this = *this - b; }

    friend LaneMask<N> operator<(const Lanes &a, const Lanes &b) { return test([&](std::size_t k) { return a.v[k] < b.v[k]; }); }
    friend LaneMask<N> operator<=(const Lanes &a, const Lanes &b) { return test([&](std::size_t k) { return a.v[k] <= b.v[k]; }); }
    friend LaneMask<N> operator>(const Lanes &a, const Lanes &b) { return test([&](std::size_t k) { return a.v[k] > b.v[k]; }); }
    friend LaneMask<N> operator>=(const Lanes &a, const Lanes &b) { return test([&](std::size_t k) { return a.v[k] >= b.v[k]; }); }
    friend LaneMask<N> operator!=(const Lanes &a, const Lanes &b) { return test([&](std::size_t k) { return a.v[k] != b.v[k]; }); }

    friend Lanes select(const LaneMask<N> &c, const Lanes &a, const Lanes &b)
    {
      return map([&](std::size_t k) { return c.v[k] ? a.v[k] : b.v[k]; });
    }
    friend Lanes min_of(const Lanes &a, const Lanes &b) { return map([&](std::size_t k) { return b.v[k] < a.v[k] ? b.v[k] : a.v[k]; }); }
    friend Lanes max_of(const Lanes &a, const Lanes &b) { return map([&](std::size_t k) { return a.v[k] < b.v[k] ? b.v[k] : a.v[k]; }); }
    friend Lanes abs_of(const Lanes &a) { return map([&](std::size_t k) { return std::fabs(a.v[k]); }); }
    friend Lanes sqrt_of(const Lanes &a) { return map([&](std::size_t k) { return std::sqrt(a.v[k]); }); }
  };
} // namespace kolsky::dem
