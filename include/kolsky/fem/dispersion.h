#pragma once

#include <complex>
#include <functional>
#include <string>
#include <vector>

namespace kolsky::fem
{
  /// Which frequency equation governs the first longitudinal mode of a bar.
  enum class DispersionRelation
  {
    none,                      ///< elementary rod: c_p = c0 at all frequencies
    pochhammer_chree,          ///< solid round bar of radius a (Pochhammer 1876, Chree 1889)
    rayleigh_lamb_plane_stress ///< symmetric mode of a plane-stress strip of half-width a
  };

  /// The left side of the Pochhammer frequency equation for longitudinal
  /// modes of a solid cylinder, divided by β so that only even functions of
  /// α and β remain (real for every c, ω; α or β imaginary turns J into I):
  ///   (2/a)(β²+k²) αJ1(αa) J1(βa)/β − (β²−k²)² J0(αa) J1(βa)/β − 4k² αJ1(αa) J0(βa),
  /// k = ω/c, α² = ω²/c_L² − k², β² = ω²/c_T² − k².
  double pochhammer_function(double c, double omega, double a, double c_L, double c_T);
  /// The Rayleigh-Lamb symmetric-mode equation of a strip of half-width b in
  /// plane stress (c_L = sqrt(E / (ρ (1 − ν²)))), divided by β:
  ///   (k²−β²)² cos(αb) sin(βb)/β + 4k² α sin(αb) cos(βb).
  double rayleigh_lamb_function(double c, double omega, double b, double c_L, double c_T);

  /// The first-mode phase velocity c_p(f), found by following the branch from
  /// c_p(0) = c0 upward in frequency (bisection on a sign change of the
  /// frequency function near the previous root) on a fine grid, then
  /// interpolated. Above the grid the last value is held (the branch is then
  /// within a fraction of a percent of its Rayleigh-wave limit).
  class DispersionCurve
  {
  public:
    /// `a`: bar radius (Pochhammer) or strip half-width (Rayleigh-Lamb), m.
    /// The grid reaches f a / c0 = max_normalised_frequency.
    DispersionCurve(DispersionRelation relation, double youngs_modulus, double density,
                    double poisson_ratio, double a, double max_normalised_frequency = 2.0);
    DispersionRelation relation() const { return relation_; }
    double c0() const { return c0_; }
    double radius() const { return a_; }
    /// c_p at frequency f (Hz), m/s.
    double phase_velocity(double frequency) const;
    /// The root of the frequency equation at f, found afresh by bisection in
    /// [lo, hi] (m/s); for checks against tables.
    double solve(double frequency, double c_lo, double c_hi) const;
    double frequency_function(double c, double omega) const;
    /// The first mode's axial strain on the surface over its mean across
    /// the section at f (Hz), from the Pochhammer-Chree mode shape
    /// (potentials J0(αr), J1(βr), the shear traction free at r = a):
    ///   [J0(αa) + 2 αJ1(αa) βJ0(βa)/J1(βa) / (k²−β²)] /
    ///   [2 J1(αa)/(αa) + 4 αJ1(αa) / ((k²−β²) a)],
    /// 1 at f = 0, falling with f (0.97 at f a/c0 = 0.1, zero near 0.3 for
    /// ν = 0.29). 1 for the other relations.
    double surface_to_mean_ratio(double frequency) const;

  private:
    DispersionRelation relation_;
    double c0_, cL_, cT_, a_;
    double dF_ = 0.0;
    std::vector<double> ratio_; // c_p / c0 on F = j dF_
  };

  std::string to_string(DispersionRelation r);

  /// In-place radix-2 FFT (size a power of two); inverse includes 1/N.
  void fft(std::vector<std::complex<double>> &data, bool inverse);

  /// The signal s(t) at x = 0 (samples every dt from t = 0) carried a distance
  /// x down the bar: s_x = IFFT[FFT[s] e^{−iωx/c_p(ω)}], zero-padded so that
  /// nothing wraps around within the returned samples (as many as the input).
  std::vector<double> propagate(const std::vector<double> &signal, double dt, double distance,
                                const DispersionCurve &curve);
  /// The dispersive part of propagate: the signal carried a distance x
  /// (negative: back towards where it came from) relative to a wave at c0,
  /// s_x = IFFT[FFT[s] e^{-i omega x (1/c_p(omega) - 1/c0)}]. A three-wave
  /// analysis shifts each wave by its distance over c0 already; this moves
  /// each frequency by what its slower phase velocity adds, so that a wave
  /// recorded at a gauge becomes the wave at the specimen face (x forward for
  /// the incident wave, backward for the reflected and transmitted ones).
  std::vector<double> dispersive_shift(const std::vector<double> &signal, double dt, double distance,
                                       const DispersionCurve &curve);
  /// A round bar's surface strain (what a gauge reads) turned into the mean
  /// strain of its section (what carries the force): IFFT[FFT[s] / R(f)],
  /// R = curve.surface_to_mean_ratio. Where R falls below `floor` the
  /// surface holds too little of the section's strain to recover it, and
  /// those frequencies are dropped.
  std::vector<double> surface_to_mean(const std::vector<double> &surface, double dt, const DispersionCurve &curve,
                                      double floor = 0.5);
  /// The same for any phase velocity c_p(f) (f in Hz, c_p in m/s).
  std::vector<double> propagate(const std::vector<double> &signal, double dt, double distance,
                                const std::function<double(double)> &phase_velocity);
} // namespace kolsky::fem
