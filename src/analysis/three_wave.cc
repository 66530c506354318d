#include <kolsky/analysis/disc_elasticity.h>
#include <kolsky/analysis/three_wave.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace kolsky::analysis
{
  double BarProperties::wave_speed() const
  {
    return std::sqrt(youngs_modulus / density);
  }

  double BarProperties::impedance() const
  {
    return density * wave_speed() * area;
  }

  double BarProperties::force(double strain_1, double strain_2) const
  {
    if (!bimodular())
      return -youngs_modulus * area * (strain_1 + strain_2);
    auto one = [this](double e) { return -(e > 0.0 ? tensile_youngs_modulus : youngs_modulus) * area * e; };
    return one(strain_1) + one(strain_2);
  }

  double bridge_voltage_to_strain(double volts, double gauge_factor, double excitation_volts, double gain,
                                  unsigned active_arms)
  {
    return 4.0 * volts / (double(active_arms) * gauge_factor * excitation_volts * gain);
  }

  LineFit fit_line(const std::vector<double> &x, const std::vector<double> &y, std::size_t first, std::size_t last)
  {
    if (last <= first + 1)
      throw std::invalid_argument("a line fit needs at least two points");
    const double n = double(last - first);
    double mx = 0, my = 0;
    for (std::size_t i = first; i < last; ++i)
      mx += x[i], my += y[i];
    mx /= n, my /= n;
    double sxx = 0, sxy = 0;
    for (std::size_t i = first; i < last; ++i)
      sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
    LineFit fit;
    fit.slope = sxy / sxx;
    fit.intercept = my - fit.slope * mx;
    return fit;
  }

  std::pair<double, double> longest_window(const std::vector<double> &time, const std::vector<double> &values,
                                           const std::vector<bool> &mask, double limit)
  {
    std::size_t best_first = 0, best_length = 0, run_first = 0, run_length = 0;
    for (std::size_t i = 0; i < values.size(); ++i)
      {
        if (mask[i] && std::abs(values[i]) <= limit)
          {
            if (run_length == 0)
              run_first = i;
            if (++run_length > best_length)
              best_first = run_first, best_length = run_length;
          }
        else
          run_length = 0;
      }
    if (best_length == 0)
      return {std::nan(""), std::nan("")};
    return {time[best_first], time[best_first + best_length - 1]};
  }

  std::pair<double, double> window_around(const std::vector<double> &time, const std::vector<double> &values,
                                          const std::vector<bool> &mask, double limit, std::size_t index)
  {
    const auto inside = [&](std::size_t i) { return mask[i] && std::abs(values[i]) <= limit; };
    if (index >= values.size() || !inside(index))
      return {std::nan(""), std::nan("")};
    std::size_t first = index, last = index;
    while (first > 0 && inside(first - 1))
      --first;
    while (last + 1 < values.size() && inside(last + 1))
      ++last;
    return {time[first], time[last]};
  }

  namespace
  {
    /// The specimen's stress of the force P (N): a disc's centre tension, a
    /// cylinder's axial compression.
    double specimen_stress(const ThreeWaveSetup &setup, double force)
    {
      const double d = setup.specimen_diameter;
      switch (setup.specimen)
        {
          case SpecimenShape::cylinder:
            return force / (M_PI * d * d / 4);
          case SpecimenShape::flattened_disc:
            return 2 * force / (M_PI * d * setup.specimen_thickness) *
                   disc_stress(0, 0, d, 0.5 * setup.flattening_deg * M_PI / 180)[1];
          case SpecimenShape::disc:
          default:
            return 2 * force / (M_PI * d * setup.specimen_thickness);
        }
    }

    /// Linear interpolation of a uniformly sampled signal at time t; 0 outside.
    double sample(const std::vector<double> &signal, double t0, double dt, double t)
    {
      const double s = (t - t0) / dt;
      if (s < 0 || s > double(signal.size() - 1))
        return 0.0;
      const auto i = std::min<std::size_t>(std::size_t(s), signal.size() - 2);
      const double w = s - double(i);
      return (1 - w) * signal[i] + w * signal[i + 1];
    }
  } // namespace

  namespace
  {
    /// The record's sample interval; throws unless it is uniform.
    double uniform_interval(const GaugeRecord &record)
    {
      const std::size_t n = record.time.size();
      if (n < minimum_record_samples || record.incident.size() != n || record.transmitted.size() != n)
        throw std::invalid_argument("the gauge record needs time, incident and transmitted columns of equal length "
                                    "(at least " + std::to_string(minimum_record_samples) + " samples)");
      const double dt = (record.time.back() - record.time.front()) / double(n - 1);
      for (std::size_t i = 1; i < n; ++i)
        if (std::abs(record.time[i] - record.time[i - 1] - dt) > 1e-3 * dt)
          throw std::invalid_argument("the gauge record is not uniformly sampled (sample " + std::to_string(i) +
                                      "): resample it first");
      return dt;
    }

    double median(std::vector<double> v)
    {
      if (v.empty())
        return 0.0;
      const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
      std::nth_element(v.begin(), mid, v.end());
      return *mid;
    }

    struct Noise
    {
      double baseline = 0, sigma = 0;
    };

    /// The baseline and noise of the first `count` samples: the deviation
    /// 1.4826 MAD (a normal noise's standard deviation, which spikes do not
    /// move), the baseline the mean of the samples within five of those
    /// deviations of the median.
    Noise pretrigger_noise(const std::vector<double> &x, std::size_t count)
    {
      const std::vector<double> pre(x.begin(), x.begin() + std::ptrdiff_t(count));
      const double m = median(pre);
      std::vector<double> spread;
      for (const double v : pre)
        spread.push_back(std::abs(v - m));
      Noise n;
      n.sigma = 1.4826 * median(spread);
      double sum = 0;
      std::size_t kept = 0;
      for (const double v : pre)
        if (std::abs(v - m) <= 5 * n.sigma)
          sum += v, ++kept;
      n.baseline = kept ? sum / double(kept) : m;
      return n;
    }

    /// The record's median as baseline and 1.4826 MAD / sqrt 2 of the
    /// sample-to-sample differences as noise deviation: a smooth pulse barely
    /// moves either, however much of the record it fills, and no pre-trigger
    /// is needed.
    Noise robust_noise(const std::vector<double> &x)
    {
      std::vector<double> d;
      for (std::size_t i = 1; i < x.size(); ++i)
        d.push_back(x[i] - x[i - 1]);
      const double m = median(d);
      for (double &v : d)
        v = std::abs(v - m);
      return {median(x), 1.4826 * median(d) / std::sqrt(2.0)};
    }

    /// The first sample in [from, to) from which |x - baseline| stays above
    /// level for `hold` samples; to when there is none.
    std::size_t first_held_crossing(const std::vector<double> &x, double baseline, double level, std::size_t hold,
                                    std::size_t from, std::size_t to)
    {
      std::size_t run = 0;
      for (std::size_t i = from; i < to; ++i)
        {
          run = std::abs(x[i] - baseline) > level ? run + 1 : 0;
          if (run >= hold)
            return i + 1 - hold;
        }
      return to;
    }

    /// The largest level |x - baseline| holds for `hold` samples in a row in
    /// [from, to): a spike shorter than that does not count.
    double held_peak(const std::vector<double> &x, double baseline, std::size_t hold, std::size_t from,
                     std::size_t to)
    {
      double best = 0;
      for (std::size_t i = from; i + hold <= to; ++i)
        {
          double low = INFINITY;
          for (std::size_t j = i; j < i + hold; ++j)
            low = std::min(low, std::abs(x[j] - baseline));
          best = std::max(best, low);
        }
      return best;
    }

    /// The foot of a front: from the held crossing, back to the last sample
    /// within two noise deviations of the baseline (the pulse's toe rises
    /// from there).
    std::size_t foot_of(const std::vector<double> &x, const Noise &noise, std::size_t crossing, double peak)
    {
      std::size_t i = crossing;
      while (i > 0 && std::abs(x[i - 1] - noise.baseline) > 2 * noise.sigma + 1e-9 * peak)
        --i;
      return i > 0 ? i - 1 : 0;
    }

    /// The first sample after `from` from which |x - baseline| stays within
    /// level for `hold` samples (the pulse is over); `to` when it never does.
    std::size_t end_of_pulse(const std::vector<double> &x, double baseline, double level, std::size_t hold,
                             std::size_t from, std::size_t to)
    {
      std::size_t run = 0;
      for (std::size_t i = from; i < to; ++i)
        {
          run = std::abs(x[i] - baseline) <= level ? run + 1 : 0;
          if (run >= hold)
            return i + 1 - hold;
        }
      return to;
    }

    struct IncidentFront
    {
      double time = 0;    ///< the foot of the front at gauge A [s]
      double peak = 0;    ///< |incident strain| at its peak, baseline removed
      double baseline = 0;
    };

    /// The fronts of both channels. Noise spikes and a pre-trigger of any
    /// length do not move them: the pulse is first located as the first
    /// crossing, held for front_hold samples, of a tenth of the record's
    /// largest held level; the samples before its foot are the pre-trigger
    /// that gives baseline and noise; the front is then the first held
    /// crossing of the start fraction of the incident peak (or of
    /// noise_multiple deviations), stepped back to the foot. Before the front
    /// can have come back from the specimen only the incident wave is at
    /// gauge A, so its peak is sought there.
    IncidentFront detect_fronts(const GaugeRecord &record, const ThreeWaveSetup &setup, double travel_a,
                                double travel_b, double dt, ThreeWaveResult &r)
    {
      const auto &x = record.incident;
      const std::size_t n = x.size();
      const std::size_t hold = std::max<std::size_t>(1, std::min<std::size_t>(setup.front_hold, n / 4));
      const double k = setup.noise_multiple;
      const Noise rough = robust_noise(x);
      const double record_peak = held_peak(x, rough.baseline, hold, 0, n);
      if (!(record_peak > k * rough.sigma) || record_peak == 0)
        throw std::invalid_argument("no incident pulse found at gauge A: the record is flat, or its largest level "
                                    "is within " + std::to_string(int(k)) + " noise deviations");
      const std::size_t coarse =
        first_held_crossing(x, rough.baseline, std::max(0.1 * record_peak, k * rough.sigma), hold, 0, n);
      std::size_t rough_foot = coarse;
      while (rough_foot > 0 && std::abs(x[rough_foot - 1] - rough.baseline) > 0.02 * record_peak + 2 * rough.sigma)
        --rough_foot;
      // Leave out the toe below the rough foot: as many samples again as the
      // rise from there to the coarse crossing.
      const std::size_t guard = std::max(hold, coarse - rough_foot);
      const std::size_t pre = rough_foot > guard ? rough_foot - guard : 0;
      Noise noise_a, noise_b;
      std::ostringstream method;
      if (pre >= minimum_pretrigger_samples)
        {
          noise_a = pretrigger_noise(x, pre);
          noise_b = pretrigger_noise(record.transmitted, pre);
          method << "baseline and noise from the pre-trigger (" << pre << " samples)";
        }
      else
        {
          noise_a = rough;
          noise_b = robust_noise(record.transmitted);
          method << "baseline and noise from the whole record (median, MAD of differences): the pre-trigger holds "
                 << pre << " samples";
        }
      const std::size_t window = std::min(n, rough_foot + std::size_t(std::ceil(2 * travel_a / dt)));
      double peak_in = 0, signed_peak = 0;
      for (std::size_t i = rough_foot; i < window; ++i)
        if (std::abs(x[i] - noise_a.baseline) > peak_in)
          peak_in = std::abs(x[i] - noise_a.baseline), signed_peak = x[i] - noise_a.baseline;
      if (signed_peak > 0)
        throw std::invalid_argument("the incident pulse at gauge A is tensile (peak strain " +
                                    std::to_string(signed_peak) +
                                    ", tension positive): a compressive pulse is expected; check the incident "
                                    "channel's polarity");
      const double threshold = std::max(setup.start_fraction * peak_in, k * noise_a.sigma);
      const std::size_t crossing = first_held_crossing(x, noise_a.baseline, threshold, hold, 0, n);
      if (crossing == n)
        throw std::invalid_argument("no incident pulse found at gauge A: the record is flat");
      const std::size_t foot = foot_of(x, noise_a, crossing, peak_in);
      method << "; front: first crossing of max(" << setup.start_fraction << " x peak, " << k
             << " noise deviations) held for " << hold << " samples, stepped back to the last sample within 2 "
             << "deviations of the baseline";

      const std::size_t separation = std::min(n, foot + std::size_t(std::ceil(2 * travel_a / dt)));
      std::size_t at_peak = foot;
      for (std::size_t i = foot; i < separation; ++i)
        if (std::abs(x[i] - noise_a.baseline) >= peak_in)
          {
            at_peak = i;
            break;
          }
      const std::size_t pulse_end = end_of_pulse(x, noise_a.baseline, threshold, hold, at_peak, separation);

      const auto &y = record.transmitted;
      const std::size_t arrival = std::min(n, foot + std::size_t(std::floor((travel_a + travel_b) / dt)));
      const double peak_tr = held_peak(y, noise_b.baseline, hold, arrival, n);
      const double threshold_b = std::max(setup.start_fraction * peak_tr, k * noise_b.sigma);
      const std::size_t crossing_b = peak_tr > k * noise_b.sigma
                                       ? first_held_crossing(y, noise_b.baseline, threshold_b, hold, pre, n)
                                       : n;
      if (crossing_b < n && y[crossing_b] - noise_b.baseline > 0)
        throw std::invalid_argument("the transmitted pulse at gauge B is tensile (tension positive): a compressive "
                                    "pulse is expected; check the transmitted channel's polarity");

      r.front_method = method.str();
      r.pretrigger_samples = pre >= minimum_pretrigger_samples ? pre : 0;
      r.incident_baseline = noise_a.baseline;
      r.transmitted_baseline = noise_b.baseline;
      r.incident_noise = noise_a.sigma;
      r.transmitted_noise = noise_b.sigma;
      r.front_threshold = threshold;
      r.incident_peak = peak_in;
      r.incident_duration = record.time[std::min(pulse_end, n - 1)] - record.time[foot];
      r.gauge_b_front_time = crossing_b < n ? record.time[foot_of(y, noise_b, crossing_b, peak_tr)] : std::nan("");
      // No wave reaches gauge B before (L_A + L_B) / c0 after the incident
      // front: an earlier transmitted front means the distances or speeds
      // are wrong (the margin allows for the toes' detection).
      const double expected_b = record.time[foot] + travel_a + travel_b;
      const double margin = std::max(0.02 * (travel_a + travel_b), 3.0 * double(hold) * dt);
      if (r.gauge_b_front_time < expected_b - margin)
        {
          std::ostringstream early;
          early.precision(4);
          early << "the transmitted front reaches gauge B " << (expected_b - r.gauge_b_front_time) * 1e6
                << " us before (L_A + L_B) / c0 after the incident front allows: check the gauge distances and "
                   "the bars' wave speeds";
          r.warning = early.str();
        }
      return {record.time[foot], peak_in, noise_a.baseline};
    }

    /// The three waves shifted to the specimen's faces, the faces' forces,
    /// the stress and the equilibrium ratios, from the front on.
    void shift_waves_to_the_faces(const GaugeRecord &record, const ThreeWaveSetup &setup, double dt,
                                  const IncidentFront &front, ThreeWaveResult &r)
    {
      const double t0 = record.time.front(), t_front = front.time;
      const double ca = setup.incident_bar.wave_speed(), cb = setup.transmitted_bar.wave_speed();
      const double travel_a = setup.gauge_a_to_specimen / ca, travel_b = setup.gauge_b_to_specimen / cb;
      const double separation = 2 * travel_a; // incident and reflected parts at gauge A split here
      const double end = std::min({record.time.back() - t_front - separation, record.time.back() - t_front - travel_a - travel_b,
                                   setup.specimen_present_until - t_front - travel_a});
      if (end <= 0)
        {
          std::ostringstream m;
          m.precision(4);
          m << "the record ends " << (record.time.back() - t_front) * 1e6
            << " us after the incident front at gauge A, but the reflected wave reaches gauge A "
            << separation * 1e6 << " us and the transmitted wave gauge B " << (travel_a + travel_b) * 1e6
            << " us after it (gauge distances over c0): a longer record, or check the gauge distances";
          throw std::invalid_argument(m.str());
        }
      // Each wave is alone at its gauge, so that its strain's sign gives its
      // modulus in a bimodular bar.
      for (double tau = 0; tau <= end; tau += dt)
        {
          r.time.push_back(tau);
          r.incident.push_back(tau < separation ? sample(record.incident, t0, dt, t_front + tau) : 0.0);
          r.reflected.push_back(sample(record.incident, t0, dt, t_front + separation + tau));
          r.transmitted.push_back(sample(record.transmitted, t0, dt, t_front + travel_a + travel_b + tau));
        }
      if (setup.dispersion)
        {
          // A phase correction moves content across the window's start (the
          // dispersed waves' early parts, and what back-propagation
          // advances): each wave is corrected from a lead before it, a tenth
          // of the round trip, as far as the record reaches back, and the
          // lead is then dropped.
          const std::size_t lead = std::size_t(std::min(0.1 * separation, t_front - t0) / dt);
          auto corrected = [&](auto &&wave_at, double distance, bool incident_bar) {
            std::vector<double> w;
            for (std::size_t i = 0; i < lead + r.time.size(); ++i)
              w.push_back(wave_at((double(i) - double(lead)) * dt));
            w = setup.dispersion(w, dt, distance, incident_bar);
            return std::vector<double>(w.begin() + std::ptrdiff_t(lead), w.end());
          };
          r.incident = corrected(
            [&](double tau) { return tau < separation ? sample(record.incident, t0, dt, t_front + tau) : 0.0; },
            setup.gauge_a_to_specimen, true);
          r.reflected = corrected([&](double tau) { return sample(record.incident, t0, dt, t_front + separation + tau); },
                                  -setup.gauge_a_to_specimen, true);
          r.transmitted =
            corrected([&](double tau) { return sample(record.transmitted, t0, dt, t_front + travel_a + travel_b + tau); },
                      -setup.gauge_b_to_specimen, false);
        }
      for (std::size_t i = 0; i < r.time.size(); ++i)
        {
          const double p1 = setup.incident_bar.force(r.incident[i], r.reflected[i]);
          const double p2 = setup.transmitted_bar.force(r.transmitted[i]);
          r.force_incident_face.push_back(p1);
          r.force_transmitted_face.push_back(p2);
          r.tensile_stress.push_back(specimen_stress(setup, 0.5 * (p1 + p2)));
          const double sum = p1 + p2;
          r.eta.push_back(sum != 0 ? 2 * (p1 - p2) / sum : std::nan(""));
          r.xi.push_back(r.eta.back() / 4);
        }
      // Only an incident wave that has not come back within its threshold
      // before the reflection's window overlaps it: what else sits there is
      // the reflected wave's own early part (a round bar's dispersion spreads
      // it ahead of the c0 arrival), which the window's lead takes in.
      const bool incident_ended = r.incident_duration < separation - 0.5 * dt;
      r.waves_overlap = !incident_ended && std::abs(sample(record.incident, t0, dt, t_front + separation - dt) -
                                                    front.baseline) > 0.02 * front.peak;
      if (r.waves_overlap)
        {
          const std::string overlap =
            "the incident wave has not ended when its reflection reaches gauge A: the waves overlap, so the "
            "reflected wave, P1 and the stress made from them are wrong by the overlap; use a longer bar or a "
            "shorter pulse";
          r.warning = r.warning.empty() ? overlap : r.warning + "; " + overlap;
        }
    }

    /// Cuts the faces' series where the last of the three waves is back
    /// within its channel's threshold for front_hold samples: the pulse is
    /// over and what follows is the bars' next reflections.
    void end_with_the_pulse(const ThreeWaveSetup &setup, ThreeWaveResult &r)
    {
      const std::size_t n = r.time.size();
      const std::size_t hold = std::max<std::size_t>(1, std::min<std::size_t>(setup.front_hold, n / 4));
      const double threshold_b =
        std::max(setup.start_fraction * r.incident_peak, setup.noise_multiple * r.transmitted_noise);
      auto end_of = [&](const std::vector<double> &w, double level) {
        std::size_t at_peak = 0;
        for (std::size_t i = 0; i < n; ++i)
          if (std::abs(w[i]) > std::abs(w[at_peak]))
            at_peak = i;
        return end_of_pulse(w, 0.0, level, hold, at_peak, n);
      };
      const std::size_t last = std::max({end_of(r.incident, r.front_threshold), end_of(r.reflected, r.front_threshold),
                                         end_of(r.transmitted, threshold_b)}) + hold;
      if (last >= n)
        return;
      for (auto *v : {&r.time, &r.incident, &r.reflected, &r.transmitted, &r.force_incident_face,
                      &r.force_transmitted_face, &r.tensile_stress, &r.eta, &r.xi})
        v->resize(last);
    }

    /// The peak stress, its time and the loading rates; returns the peak's
    /// sample.
    std::size_t measure_peak_and_rates(const ThreeWaveSetup &setup, ThreeWaveResult &r)
    {
      const auto peak = std::max_element(r.tensile_stress.begin(), r.tensile_stress.end());
      const std::size_t ip = std::size_t(peak - r.tensile_stress.begin());
      r.dynamic_tensile_strength = *peak;
      r.time_of_peak = r.time[ip];
      std::size_t i10 = ip, i90 = ip;
      while (i10 > 0 && r.tensile_stress[i10 - 1] >= 0.1 * *peak)
        --i10;
      while (i90 > i10 && r.tensile_stress[i90 - 1] >= 0.9 * *peak)
        --i90;
      if (i90 < i10 + 2)
        i90 = std::min(ip + 1, i10 + 2);
      r.stress_rate_fit = fit_line(r.time, r.tensile_stress, i10, i90 + 1).slope;
      r.stress_rate_secant = r.time_of_peak > 0 ? *peak / r.time_of_peak : std::nan("");
      // A disc's strain rate is its stress rate over its static modulus (the
      // paper's eq. 5); a cylinder's is measured (compression_response).
      const bool disc = setup.specimen != SpecimenShape::cylinder;
      r.strain_rate = disc ? r.stress_rate_fit / setup.static_modulus : std::nan("");
      r.strain_rate_secant = disc ? r.stress_rate_secant / setup.static_modulus : std::nan("");
      const auto one_wave = std::max_element(r.force_transmitted_face.begin(), r.force_transmitted_face.end());
      r.one_wave_strength = specimen_stress(setup, *one_wave);
      r.one_wave_time_of_peak = r.time[std::size_t(one_wave - r.force_transmitted_face.begin())];
      // A maximum in the last 2 % of the record is where the record stops, not
      // where the specimen failed: the strength is then only a lower bound.
      if (ip + 1 >= r.time.size() || r.time[ip] >= 0.98 * r.time.back())
        {
          std::ostringstream rising;
          rising << "the stress still rises at the end of the analysed record (" << r.time.back() * 1e6
                 << " us after the front): the peak is a lower bound of the strength; lengthen the record (for a "
                    "simulation, Integration/Specimen time)";
          r.warning = r.warning.empty() ? rising.str() : r.warning + "; " + rising.str();
        }
      return ip;
    }

    /// Equilibrium is judged only where the specimen is loaded: near zero
    /// force the ratio is noise.
    void find_equilibrium_windows(const ThreeWaveSetup &setup, std::size_t ip, ThreeWaveResult &r)
    {
      const double loaded = 0.05 * 0.5 * (r.force_incident_face[ip] + r.force_transmitted_face[ip]);
      std::vector<bool> mask(r.time.size());
      for (std::size_t i = 0; i < mask.size(); ++i)
        mask[i] = 0.5 * (r.force_incident_face[i] + r.force_transmitted_face[i]) > loaded;
      const double tol = setup.equilibrium_tolerance;
      std::tie(r.eta_window_start, r.eta_window_end) = window_around(r.time, r.eta, mask, tol, ip);
      std::tie(r.xi_window_start, r.xi_window_end) = window_around(r.time, r.xi, mask, tol, ip);
      std::tie(r.eta_longest_start, r.eta_longest_end) = longest_window(r.time, r.eta, mask, tol);
      std::tie(r.xi_longest_start, r.xi_longest_end) = longest_window(r.time, r.xi, mask, tol);
    }
    /// The cylinder's strain rates, strains and stresses by the 1-, 2- and
    /// 3-wave relations, and their summaries.
    void compression_response(const ThreeWaveSetup &setup, std::size_t ip, ThreeWaveResult &r)
    {
      const auto &A = setup.incident_bar, &B = setup.transmitted_bar;
      const double ca = A.wave_speed(), cb = B.wave_speed(), L = setup.specimen_length;
      const double area = M_PI * setup.specimen_diameter * setup.specimen_diameter / 4;
      const double ratio = B.youngs_modulus * B.area / (A.youngs_modulus * A.area); // P2 = P1: eps_r of eps_t
      auto &c = r.compression;
      const std::size_t n = r.time.size();
      for (auto *v : {c.strain_rate, c.strain, c.stress})
        for (int k = 0; k < 3; ++k)
          v[k].assign(n, 0.0);
      for (std::size_t i = 0; i < n; ++i)
        {
          const double ei = r.incident[i], er = r.reflected[i], et = r.transmitted[i];
          const double er_2 = ratio * et - ei; // the reflected wave that equal forces imply
          c.strain_rate[0][i] = 2 * ca * er / L;
          c.strain_rate[1][i] = (ca * (er_2 - ei) + cb * et) / L;
          c.strain_rate[2][i] = (ca * (er - ei) + cb * et) / L;
          c.stress[0][i] = r.force_transmitted_face[i] / area;
          c.stress[1][i] = r.force_incident_face[i] / area;
          c.stress[2][i] = r.tensile_stress[i];
        }
      const double dt = n > 1 ? r.time[1] - r.time[0] : 0;
      for (int k = 0; k < 3; ++k)
        {
          for (std::size_t i = 1; i < n; ++i)
            c.strain[k][i] = c.strain[k][i - 1] + 0.5 * dt * (c.strain_rate[k][i - 1] + c.strain_rate[k][i]);
          const auto peak = std::max_element(c.stress[k].begin(), c.stress[k].end());
          c.peak_stress[k] = *peak;
          c.strain_at_peak[k] = c.strain[k][std::size_t(peak - c.stress[k].begin())];
          c.final_strain[k] = n ? c.strain[k].back() : 0.0;
        }
      // The mean rates over the plateau of the rate history: the loaded
      // samples (the 3-wave stress at least half its peak, within the
      // equilibrium window around the peak when there is one) whose 3-wave
      // rate is within 10 % of its median over them. The rise, where an
      // elastic specimen's rate overshoots, and the incident's tail, where
      // the rate falls while the specimen still flows, are left out.
      const bool window = std::isfinite(r.eta_window_start);
      std::vector<std::size_t> loaded;
      for (std::size_t i = 0; i < n; ++i)
        if (c.stress[2][i] >= 0.5 * c.peak_stress[2] &&
            (!window || (r.time[i] >= r.eta_window_start && r.time[i] <= r.eta_window_end)))
          loaded.push_back(i);
      std::vector<double> rates;
      for (const std::size_t i : loaded)
        rates.push_back(c.strain_rate[2][i]);
      const double m = median(rates);
      std::vector<std::size_t> plateau;
      for (const std::size_t i : loaded)
        if (std::abs(c.strain_rate[2][i] - m) <= 0.1 * std::abs(m))
          plateau.push_back(i);
      c.rate_window = std::string("the rate plateau: samples where the 3-wave stress is at least half its peak") +
                      (window ? " within the equilibrium window" : " (no equilibrium window at the peak)") +
                      " and the 3-wave rate within 10 % of its median there";
      c.rate_window_start = plateau.empty() ? std::nan("") : r.time[plateau.front()];
      c.rate_window_end = plateau.empty() ? std::nan("") : r.time[plateau.back()];
      for (int k = 0; k < 3; ++k)
        {
          double sum = 0, stress = 0;
          for (const std::size_t i : plateau)
            sum += c.strain_rate[k][i], stress += c.stress[k][i];
          c.mean_strain_rate[k] = plateau.empty() ? std::nan("") : sum / double(plateau.size());
          c.plateau_stress[k] = plateau.empty() ? std::nan("") : stress / double(plateau.size());
        }
      std::size_t i10 = 0;
      while (i10 < ip && c.stress[2][i10] < 0.1 * c.peak_stress[2])
        ++i10;
      std::size_t i50 = i10;
      while (i50 < ip && c.stress[2][i50] < 0.5 * c.peak_stress[2])
        ++i50;
      c.modulus_fit = i50 >= i10 + 3 ? fit_line(c.strain[2], c.stress[2], i10, i50).slope : std::nan("");
    }
  } // namespace

  ThreeWaveResult analyse_three_waves(const GaugeRecord &input, const ThreeWaveSetup &setup)
  {
    const double dt = uniform_interval(input);
    const double travel_a = setup.gauge_a_to_specimen / setup.incident_bar.wave_speed();
    const double travel_b = setup.gauge_b_to_specimen / setup.transmitted_bar.wave_speed();
    ThreeWaveResult r;
    IncidentFront front = detect_fronts(input, setup, travel_a, travel_b, dt, r);
    GaugeRecord record = input;
    if (setup.remove_baseline)
      {
        for (double &v : record.incident)
          v -= r.incident_baseline;
        for (double &v : record.transmitted)
          v -= r.transmitted_baseline;
        front.baseline = 0;
      }
    r.gauge_a_front_time = front.time;
    r.incident_impedance = setup.incident_bar.impedance();
    r.transmitted_impedance = setup.transmitted_bar.impedance();
    shift_waves_to_the_faces(record, setup, dt, front, r);
    if (setup.end_with_pulse)
      end_with_the_pulse(setup, r);
    // (A simulation's window ends with its specimen phase by design.)
    if (std::isinf(setup.specimen_present_until) && r.time.back() + double(setup.front_hold) * dt < r.incident_duration)
      {
        std::ostringstream cut;
        cut.precision(4);
        cut << "the analysed window ends " << r.time.back() * 1e6 << " us after the front, before the incident pulse "
            << "(" << r.incident_duration * 1e6 << " us) is over: the record ends before the reflected or "
            << "transmitted wave does; a longer record";
        r.warning = r.warning.empty() ? cut.str() : r.warning + "; " + cut.str();
      }
    const std::size_t ip = measure_peak_and_rates(setup, r);
    find_equilibrium_windows(setup, ip, r);
    r.peak_force_incident_face = *std::max_element(r.force_incident_face.begin(), r.force_incident_face.end());
    r.peak_force_transmitted_face =
      *std::max_element(r.force_transmitted_face.begin(), r.force_transmitted_face.end());
    for (std::size_t i = 0; i < r.time.size(); ++i)
      r.peak_force_mean = std::max(r.peak_force_mean, 0.5 * (r.force_incident_face[i] + r.force_transmitted_face[i]));
    r.eta_at_peak = r.eta[ip];
    r.specimen = setup.specimen;
    if (setup.specimen == SpecimenShape::cylinder)
      {
        if (!(setup.specimen_length > 0))
          throw std::invalid_argument("a cylinder needs its length along the bars' axis");
        compression_response(setup, ip, r);
      }
    if (setup.incident_bar.bimodular())
      {
        const std::string bimodular =
          "the incident bar is stiffer in compression than in tension: its tensile reflected wave is slowed and "
          "reshaped where it leaves the compressed incident wave, so that P1 and the stress made from it are "
          "approximate; the one-wave stress (transmitted bar) does not use it";
        r.warning = r.warning.empty() ? bimodular : r.warning + "; " + bimodular;
      }
    return r;
  }

  double first_crossing(const std::vector<double> &time, const std::vector<double> &signal, double level)
  {
    for (std::size_t i = 0; i < signal.size() && i < time.size(); ++i)
      if (signal[i] > level)
        {
          if (i == 0)
            return time[0];
          const double s0 = signal[i - 1], s1 = signal[i];
          return time[i - 1] + (level - s0) / (s1 - s0) * (time[i] - time[i - 1]);
        }
    return std::nan("");
  }
} // namespace kolsky::analysis
