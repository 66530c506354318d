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

    struct IncidentFront
    {
      double time = 0;    ///< the foot of the front at gauge A [s]
      double peak = 0;    ///< |incident strain| at its peak
    };

    /// The incident front: the first sample above the threshold. Before the
    /// front can have come back from the specimen only the incident wave is
    /// at gauge A, so its peak is sought there.
    IncidentFront find_incident_front(const GaugeRecord &record, const ThreeWaveSetup &setup, double travel_a)
    {
      const std::size_t n = record.time.size();
      const double t0 = record.time.front();
      double peak_in = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (record.time[i] - t0 < 2 * travel_a)
          peak_in = std::max(peak_in, std::abs(record.incident[i]));
      const std::size_t quiet = std::max<std::size_t>(2, n / 50);
      double mean = 0, var = 0;
      for (std::size_t i = 0; i < quiet; ++i)
        mean += record.incident[i] / double(quiet);
      for (std::size_t i = 0; i < quiet; ++i)
        var += (record.incident[i] - mean) * (record.incident[i] - mean) / double(quiet);
      const double threshold = std::max(setup.start_fraction * peak_in, 5 * std::sqrt(var));
      std::size_t front = n;
      for (std::size_t i = 0; i < n; ++i)
        if (std::abs(record.incident[i]) > threshold)
          {
            front = i;
            break;
          }
      if (front == n || peak_in == 0)
        throw std::invalid_argument("no incident pulse found at gauge A: the record is flat");
      // Step back to the foot of the front: the last sample at or below the
      // noise level before the crossing.
      while (front > 0 && std::abs(record.incident[front - 1] - mean) > 5 * std::sqrt(var) + 1e-9 * peak_in)
        --front;
      return {record.time[front > 0 ? front - 1 : 0], peak_in};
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
      const double specimen = M_PI * setup.specimen_diameter * setup.specimen_thickness;
      for (double tau = 0; tau <= end; tau += dt)
        {
          const double in = tau < separation ? sample(record.incident, t0, dt, t_front + tau) : 0.0;
          const double re = sample(record.incident, t0, dt, t_front + separation + tau);
          const double tr = sample(record.transmitted, t0, dt, t_front + travel_a + travel_b + tau);
          const double p1 = setup.incident_bar.force(in, re);
          const double p2 = setup.transmitted_bar.force(tr);
          r.time.push_back(tau);
          r.incident.push_back(in);
          r.reflected.push_back(re);
          r.transmitted.push_back(tr);
          r.force_incident_face.push_back(p1);
          r.force_transmitted_face.push_back(p2);
          r.tensile_stress.push_back(2 * 0.5 * (p1 + p2) / specimen);
          const double sum = p1 + p2;
          r.eta.push_back(sum != 0 ? 2 * (p1 - p2) / sum : std::nan(""));
          r.xi.push_back(r.eta.back() / 4);
        }
      r.waves_overlap = std::abs(sample(record.incident, t0, dt, t_front + separation - dt)) > 0.02 * front.peak;
      if (r.waves_overlap)
        r.warning = "the incident wave has not ended when its reflection reaches gauge A: the waves overlap, so the "
                    "reflected wave, P1 and the stress made from them are wrong by the overlap; use a longer bar or "
                    "a shorter pulse";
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
      r.strain_rate = r.stress_rate_fit / setup.static_modulus;
      r.strain_rate_secant = r.stress_rate_secant / setup.static_modulus;
      const auto one_wave = std::max_element(r.force_transmitted_face.begin(), r.force_transmitted_face.end());
      r.one_wave_strength = 2 * *one_wave / (M_PI * setup.specimen_diameter * setup.specimen_thickness);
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
  } // namespace

  ThreeWaveResult analyse_three_waves(const GaugeRecord &record, const ThreeWaveSetup &setup)
  {
    const double dt = uniform_interval(record);
    const double travel_a = setup.gauge_a_to_specimen / setup.incident_bar.wave_speed();
    const IncidentFront front = find_incident_front(record, setup, travel_a);
    ThreeWaveResult r;
    r.gauge_a_front_time = front.time;
    r.incident_impedance = setup.incident_bar.impedance();
    r.transmitted_impedance = setup.transmitted_bar.impedance();
    shift_waves_to_the_faces(record, setup, dt, front, r);
    const std::size_t ip = measure_peak_and_rates(setup, r);
    find_equilibrium_windows(setup, ip, r);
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
