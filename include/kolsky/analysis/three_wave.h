#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace kolsky::analysis
{
  /// A bar of the SHPB as the 1-D wave analysis sees it.
  struct BarProperties
  {
    double youngs_modulus = 210e9; // Pa (in compression, when the bar is bimodular)
    double density = 7800;         // kg/m^3
    double area = 0;               // m^2, the cross-section convention of the run
    /// Pa; NaN: the same as in compression. A bar of bonded disks whose
    /// contacts bear only in compression (the paper's particle bars) is
    /// stiffer in compression than in tension.
    double tensile_youngs_modulus = std::nan("");
    double wave_speed() const;     // sqrt(E/rho) in compression, m/s
    double impedance() const;      // rho c A, kg/s
    bool bimodular() const { return std::isfinite(tensile_youngs_modulus); }
    /// The axial force of two waves' strains, each alone in an unstrained
    /// bar when it was measured, compression positive: -E A (eps_1 + eps_2),
    /// with E the modulus of each strain's sign, N.
    double force(double strain_1, double strain_2 = 0.0) const;
  };

  /// Gauge records of one test, simulated or measured. Strains are engineering
  /// strains with tension positive, so the incident compressive pulse is
  /// negative, as a bridge on a lab bar reads it. Sampling must be uniform.
  struct GaugeRecord
  {
    std::vector<double> time;       // s
    std::vector<double> incident;   // strain at gauge A on the incident bar (incident + reflected)
    std::vector<double> transmitted; // strain at gauge B on the transmitted bar
  };

  /// The specimen between the bars: what the faces' forces and velocities
  /// measure of it.
  enum class SpecimenShape
  {
    disc,           ///< Brazilian disc: sigma = 2 P / (pi D t) at the centre
    flattened_disc, ///< a disc with flats over the loading angle 2 alpha: Hondros' centre stress
    cylinder        ///< a cylinder in compression: strain rate, strain and stress along its axis
  };

  struct ThreeWaveSetup
  {
    SpecimenShape specimen = SpecimenShape::disc;
    double flattening_deg = 0;   // loading angle 2 alpha of a flattened disc's flats, degrees
    double specimen_length = 0;  // m, a cylinder's length along the bars' axis
    BarProperties incident_bar, transmitted_bar;
    double gauge_a_to_specimen = 0.75; // m, from gauge A to the incident bar's specimen face
    double gauge_b_to_specimen = 0.375; // m, from the transmitted bar's specimen face to gauge B
    double specimen_diameter = 0.05;    // m
    double specimen_thickness = 0.015;  // m (out-of-plane thickness t)
    double static_modulus = 42.3e9;     // Pa, E_s for the strain rate
    /// The incident front is where |strain - baseline| first exceeds this
    /// fraction of the incident peak, or noise_multiple deviations of the
    /// pre-trigger noise, whichever is larger, for front_hold samples in a
    /// row (a spike is shorter), stepped back to the pulse's foot.
    double start_fraction = 0.005;
    double noise_multiple = 5;
    unsigned front_hold = 5;
    /// Subtract each channel's pre-trigger mean (a bridge's offset) before
    /// the analysis.
    bool remove_baseline = false;
    /// End the analysed window when the last of the three waves has returned
    /// to its baseline, so that statistics do not run into the reflections
    /// that follow the pulse (false: until the record or the specimen ends).
    bool end_with_pulse = false;
    double equilibrium_tolerance = 0.05; // |eta| and |xi| limits of the windows
    /// Record time until which the specimen sits between the bars, s (in a
    /// simulation, the end of the specimen phase; infinite for a lab record).
    /// Waves that left the faces later are not analysed.
    double specimen_present_until = INFINITY;
    /// Optional dispersion correction: a wave on the face's clock (already
    /// shifted by its distance over c0) moved by the dispersion of `distance`
    /// of bar (positive forward): the incident wave is carried +L_A to the
    /// face, the reflected one -L_A and the transmitted one -L_B back to it.
    /// Empty: the waves are shifted by c0 alone.
    std::function<std::vector<double>(const std::vector<double> &wave, double dt, double distance,
                                      bool incident_bar)>
      dispersion;
  };

  /// The three-wave analysis of doc/model.md 4: waves shifted to the specimen
  /// faces, end forces, Brazilian tensile stress, rates and equilibrium.
  /// Forces are positive in compression. Time 0 is the arrival of the
  /// incident front at the specimen face.
  struct ThreeWaveResult
  {
    std::vector<double> time; // s, at the specimen faces
    std::vector<double> incident, reflected, transmitted; // strains at the faces
    std::vector<double> force_incident_face;    // P1 = -E A (eps_in + eps_re), N
    std::vector<double> force_transmitted_face; // P2 = -E A eps_tr, N
    /// The specimen's stress from P = (P1+P2)/2: a disc's tensile stress at
    /// the centre (2P/(pi D t), times Hondros' factor when flattened), a
    /// cylinder's compressive stress P / (pi D^2 / 4), Pa.
    std::vector<double> tensile_stress;
    std::vector<double> eta;                    // 2 (P1-P2)/(P1+P2)
    std::vector<double> xi;                     // (1/2)(s1-s2)/(s1+s2) = eta/4

    double gauge_a_front_time = 0;   // s, incident front at gauge A (record time)
    /// How the fronts were found (FrontDetection of three_wave.cc): the
    /// baselines and noise deviations of the two channels, from the
    /// pre-trigger (the samples before the incident pulse's foot) or, when
    /// there are fewer than minimum_pretrigger_samples of it, robustly from
    /// the whole record (median, and the MAD of the sample-to-sample
    /// differences over sqrt 2).
    std::string front_method;
    std::size_t pretrigger_samples = 0;
    double incident_baseline = 0, transmitted_baseline = 0; // strain, subtracted when remove_baseline
    double incident_noise = 0, transmitted_noise = 0;       // strain, one standard deviation
    double front_threshold = 0;                             // strain above the baseline
    double incident_peak = 0;        // |strain| of the incident pulse at gauge A, baseline removed
    double incident_duration = 0;    // s, from the foot until it is back within the threshold
    /// s, record time at gauge B where the transmitted wave first holds above
    /// its own threshold (NaN when it never does): later than the incident
    /// front plus (L_A + L_B) / c0 by the specimen's transit.
    double gauge_b_front_time = 0;
    double incident_impedance = 0, transmitted_impedance = 0; // rho c A of the bars, kg/s
    double dynamic_tensile_strength = 0; // Pa, peak of sigma
    double time_of_peak = 0;         // s
    double stress_rate_fit = 0;      // Pa/s, linear fit of sigma between 10 % and 90 % of the peak
    /// Pa/s, peak / time_of_peak: the paper's loading rate (its eq. 4), which
    /// depends on where time 0 is and so on the pulse's toe; the fit does not.
    double stress_rate_secant = 0;
    double strain_rate = 0;          // 1/s, stress_rate_fit / E_s
    double strain_rate_secant = 0;   // 1/s, stress_rate_secant / E_s (the paper's eq. 5)
    /// The transmitted wave alone (the one-wave analysis): the peak of
    /// 2 P2 / (pi D t) and its time. It needs no reflected wave, so it holds
    /// where the incident face's force cannot be trusted (overlapping waves,
    /// a bimodular incident bar), if the disc is in equilibrium.
    double one_wave_strength = 0;     // Pa
    double one_wave_time_of_peak = 0; // s
    /// The equilibrium windows that hold the peak: the run of samples around
    /// it with |eta| (|xi|) within the tolerance, as the paper reads its
    /// 50-106 us off the stress curve. Both ends NaN when the faces disagree
    /// at the peak, so that the strength was not measured in equilibrium.
    double eta_window_start = 0, eta_window_end = 0; // s
    double xi_window_start = 0, xi_window_end = 0;   // s
    /// The longest runs anywhere while the disc is loaded (they can lie after
    /// the failure, in the unloading).
    double eta_longest_start = 0, eta_longest_end = 0; // s
    double xi_longest_start = 0, xi_longest_end = 0;   // s
    /// A cylinder's response, compression positive; index 0, 1, 2 for the
    /// 1-wave (the reflected wave alone: rate 2 c_A eps_r / L, identical bars
    /// in equilibrium; stress P2 / A_s), 2-wave (incident and transmitted, the
    /// reflected wave from force equilibrium; stress P1 / A_s) and 3-wave
    /// ((c_A (eps_r - eps_i) + c_B eps_t) / L; stress (P1 + P2) / (2 A_s))
    /// analyses. Empty for a disc.
    struct Compression
    {
      std::vector<double> strain_rate[3]; // 1/s
      std::vector<double> strain[3];      // engineering strain, the time integral of the rate
      std::vector<double> stress[3];      // Pa
      double peak_stress[3] = {0, 0, 0};
      double mean_strain_rate[3] = {0, 0, 0}; // over rate_window
      /// The mean stress over rate_window, Pa: a flowing specimen's flow
      /// stress, which noise does not raise as it raises the peak.
      double plateau_stress[3] = {0, 0, 0};
      double strain_at_peak[3] = {0, 0, 0};   // of each form's own stress peak
      double final_strain[3] = {0, 0, 0};     // at the end of the analysed window
      double rate_window_start = 0, rate_window_end = 0; // s
      std::string rate_window; // where the mean rates come from
      /// Slope of the 3-wave stress over strain while it loads from 10 % to
      /// 50 % of its peak, Pa (NaN with fewer than three samples there).
      double modulus_fit = 0;
    } compression;
    SpecimenShape specimen = SpecimenShape::disc;
    double peak_force_incident_face = 0, peak_force_transmitted_face = 0, peak_force_mean = 0; // N
    double eta_at_peak = 0; // eta at the stress peak
    /// Non-empty when the incident and reflected waves overlap at gauge A (the
    /// separation by windows is then only approximate) or the stress still
    /// rises at the end of the record.
    std::string warning;
    /// The incident wave had not ended when its reflection reached gauge A:
    /// the reflected wave, P1 and everything made from it are then wrong by
    /// the overlap, however the numbers look.
    bool waves_overlap = false;
  };

  /// The fewest samples a record may hold.
  constexpr std::size_t minimum_record_samples = 8;
  /// The fewest pre-trigger samples whose mean and deviation are taken as the
  /// baseline and noise; a shorter pre-trigger gives the robust estimates.
  constexpr std::size_t minimum_pretrigger_samples = 16;

  /// Throws std::invalid_argument with a sentence when the record cannot be
  /// analysed (sizes differ, non-uniform sampling, no pulse found).
  ThreeWaveResult analyse_three_waves(const GaugeRecord &record, const ThreeWaveSetup &setup);

  /// Linear least squares y = slope x + intercept over [first, last).
  struct LineFit
  {
    double slope = 0, intercept = 0;
  };
  LineFit fit_line(const std::vector<double> &x, const std::vector<double> &y, std::size_t first, std::size_t last);

  /// The longest contiguous run of samples where |values| <= limit and
  /// mask is true; returns [start, end] times, both equal to NaN when none.
  std::pair<double, double> longest_window(const std::vector<double> &time, const std::vector<double> &values,
                                           const std::vector<bool> &mask, double limit);

  /// The contiguous run of samples around index where |values| <= limit and
  /// mask is true; [start, end] times, both NaN when index itself is outside.
  std::pair<double, double> window_around(const std::vector<double> &time, const std::vector<double> &values,
                                          const std::vector<bool> &mask, double limit, std::size_t index);

  /// The first time a sampled signal exceeds level, linear between the two
  /// samples either side of the crossing (a sample time alone would quantise
  /// it to the sampling interval); NaN when it never does.
  double first_crossing(const std::vector<double> &time, const std::vector<double> &signal, double level);

  /// Bridge output voltage to strain for a Wheatstone bridge with N active
  /// arms (1 quarter, 2 half, 4 full), gauge factor GF, excitation V_ex and
  /// amplifier gain G: eps = 4 V / (N GF V_ex G), the small-strain form lab
  /// SHPB software uses.
  double bridge_voltage_to_strain(double volts, double gauge_factor, double excitation_volts, double gain,
                                  unsigned active_arms = 1);
} // namespace kolsky::analysis
