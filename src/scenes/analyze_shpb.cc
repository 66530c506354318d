#include <kolsky/analysis/lab_record.h>
#include <kolsky/analysis/three_wave_io.h>
#include <kolsky/core/csv_table.h>
#include <kolsky/core/input_error.h>
#include <kolsky/scenes/analyze_shpb.h>
#if KOLSKY_HAVE_DISPERSION_CORRECTION
#include <kolsky/fem/dispersion.h>
#endif

#include <cmath>
#include <iostream>
#include <memory>

namespace kolsky::scenes
{
  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;

    /// The calibration of one recorder channel, declared once for each of
    /// the subsections "Incident channel", "Transmitted channel" and
    /// "Specimen gauge channel".
    void declare_channel(core::ParameterSet &prm)
    {
      prm.declare("Signal units", "strain", Selection("strain|volts"),
                  "strain: engineering strain. volts: bridge output, turned into strain with the entries below.");
      prm.declare("Gauge factor", "2.0", Double(0), "Strain-gauge factor GF.");
      prm.declare("Bridge excitation", "10", Double(0), "Bridge excitation voltage V_ex, V.");
      prm.declare("Amplifier gain", "1", Double(0), "Amplifier gain G between bridge and recorder.");
      prm.declare("Bridge arms", "quarter", Selection("quarter|half|full"),
                  "Active axial gauges N in the Wheatstone bridge: quarter 1, half 2, full 4; "
                  "eps = 4 V / (N GF V_ex G).");
      prm.declare("Compression sign", "negative", Selection("negative|positive"),
                  "Sign of a compressive wave in this channel's record (its polarity); 'positive' flips it.");
    }

    analysis::ChannelCalibration parse_channel(const core::ParameterSet &prm)
    {
      analysis::ChannelCalibration c;
      c.volts = prm.get("Signal units") == "volts";
      c.gauge_factor = prm.get_positive("Gauge factor");
      c.excitation_volts = prm.get_positive("Bridge excitation");
      c.gain = prm.get_positive("Amplifier gain");
      const std::string arms = prm.get("Bridge arms");
      c.active_arms = arms == "quarter" ? 1 : arms == "half" ? 2 : 4;
      c.compression_sign = prm.get("Compression sign") == "positive" ? 1.0 : -1.0;
      return c;
    }

    /// The properties of one bar, declared once for "Incident bar" and
    /// "Transmitted bar". The gauge distance has no default: the paper's
    /// bars are not anyone else's.
    void declare_bar(core::ParameterSet &prm, const std::string &gauge)
    {
      prm.declare("Young's modulus", "210e9", Double(0), "E of the bar, Pa.");
      prm.declare("Density", "7800", Double(0), "Density of the bar, kg/m^3 (unused when Wave speed is set).");
      prm.declare("Wave speed", "0", Double(0),
                  "Measured bar wave speed c0, m/s (from a pulse's round trip); 0: c0 = sqrt(E / density). When "
                  "set, the density is E / c0^2, so that the impedance is E A / c0.");
      prm.declare("Diameter", "0.05", Double(0), "Bar diameter, m.");
      prm.declare("Area", "0", Double(0),
                  "Bar cross-section area, m^2; 0: from the diameter and the cross section.");
      prm.declare("Cross section", "round", Selection("round|strip"),
                  "round: A = pi d^2/4 (a lab bar); strip: A = d t with t the specimen thickness (a 2D model).");
      prm.declare("Poisson's ratio", "0.29", Double(0, 0.5),
                  "Poisson's ratio of the bar, for its Pochhammer-Chree dispersion (Record/Dispersion correction).");
      prm.declare("Gauge distance", "", Anything(),
                  "Distance from " + gauge + ", m. Required: measure it on the bar.");
    }

    struct BarInput
    {
      analysis::BarProperties bar;
      double gauge_distance = 0;
      double diameter = 0, poisson = 0;
    };

    BarInput parse_bar(const core::ParameterSet &prm, double specimen_thickness)
    {
      BarInput b;
      b.bar.youngs_modulus = prm.get_positive("Young's modulus");
      const double c0 = prm.get_double("Wave speed");
      b.bar.density = c0 > 0 ? b.bar.youngs_modulus / (c0 * c0) : prm.get_positive("Density");
      const double d = prm.get_positive("Diameter");
      const double area = prm.get_double("Area");
      b.bar.area = area > 0 ? area : prm.get("Cross section") == "round" ? M_PI * d * d / 4 : d * specimen_thickness;
      const std::string distance = prm.get("Gauge distance");
      double value = 0;
      std::size_t used = 0;
      try
        {
          value = std::stod(distance, &used);
        }
      catch (const std::exception &)
        {
          used = 0;
        }
      prm.require(!distance.empty() && used == distance.size() && value > 0 && std::isfinite(value),
                  "Gauge distance", "expected the distance from the gauge to the specimen face in m, measured on this bar "
                                    "(it has no default)");
      b.gauge_distance = value;
      b.diameter = d;
      b.poisson = prm.get_double("Poisson's ratio");
      return b;
    }

    class AnalyzeShpbScene : public Scene
    {
    public:
      void declare_parameters(core::ParameterSet &prm) const override
      {
        {
          auto record = prm.subsection("Record");
          prm.declare("File", "", Anything(),
                      "CSV file of the gauge record: a time column and the signals of the gauges on the incident "
                      "bar (incident + reflected waves) and on the transmitted bar. Relative to this file's folder.");
          prm.declare("Time column", "1", Anything(), "Column of the time: a 1-based number or a header name.");
          prm.declare("Incident column", "2", Anything(),
                      "Column of the incident bar's gauge; two columns (comma-separated), of two gauges on "
                      "opposite sides of the bar, are averaged, which cancels the bar's bending.");
          prm.declare("Transmitted column", "3", Anything(), "Column(s) of the transmitted bar's gauge, as above.");
          prm.declare("Time scale", "1", Double(0), "Factor that turns the time column into seconds (1e-6 for us).");
          prm.declare("Specimen gauge columns", "", Anything(),
                      "Columns of the specimen gauges SG1, SG2, ... glued across the loading axis (numbers or "
                      "header names, comma-separated; empty for none), on the record's clock, read through the "
                      "Specimen gauge channel, tension positive.");
          prm.declare("Baseline", "pre-trigger", Selection("pre-trigger|none"),
                      "pre-trigger: subtract each channel's mean before the incident pulse's foot (a bridge's "
                      "offset); none: analyse the record as it is.");
          prm.declare("Smoothing", "0", Double(0),
                      "Width of a zero-phase smoothing of every channel, s: a centred moving average of that many "
                      "seconds run twice (a triangle, so no front moves); 0: none.");
          prm.declare("Dispersion correction", "none", Selection("none|pochhammer-chree"),
                      "pochhammer-chree: each wave is moved from its gauge to the specimen face by the phase "
                      "velocity of the first longitudinal mode of a round bar (each bar's diameter, E, density and "
                      "Poisson's ratio), beyond the shift by c0; the summary gives the uncorrected analysis beside "
                      "it (dispersion.*). none: the shift by c0 alone.");
          prm.declare("Radial factors", "false", dealii::Patterns::Bool(),
                      "With the Pochhammer-Chree correction: true turns each gauge's surface strain into the mean "
                      "strain of its bar's section, which carries the force, by the first mode's ratio of the two "
                      "at each frequency (frequencies where the surface reads less than half the mean are "
                      "dropped); false: the surface strain is taken for the mean.");
          prm.declare("Window end", "pulse", Selection("pulse|record"),
                      "pulse: the analysis ends when the last of the three waves is back at its baseline; record: "
                      "it runs until the record ends (into the bars' later reflections).");
          for (const char *channel : {"Incident channel", "Transmitted channel", "Specimen gauge channel"})
            {
              auto sub = prm.subsection(channel);
              declare_channel(prm);
            }
        }
        {
          auto bar = prm.subsection("Incident bar");
          declare_bar(prm, "the incident bar's gauge to its specimen face");
        }
        {
          auto bar = prm.subsection("Transmitted bar");
          declare_bar(prm, "the transmitted bar's specimen face to its gauge");
        }
        {
          auto specimen = prm.subsection("Specimen");
          prm.declare("Shape", "disc", Selection("disc|flattened disc|cylinder"),
                      "disc: a Brazilian disc, the tensile stress 2 P / (pi D t) at its centre; flattened disc: one "
                      "with flats over the loading angle Flattening, Hondros' centre stress; cylinder: a cylinder "
                      "in compression, its 1-, 2- and 3-wave strain rate, strain and stress.");
          prm.declare("Diameter", "0.05", Double(0), "Disc or cylinder diameter D, m.");
          prm.declare("Thickness", "0.015", Double(0), "Disc thickness t, m (a disc's only).");
          prm.declare("Length", "0", Double(0),
                      "Cylinder length L along the bars' axis, m (a cylinder's only, and required for it).");
          prm.declare("Flattening", "20", Double(0, 90),
                      "Loading angle 2 alpha of a flattened disc's flats, degrees (a flattened disc's only).");
          prm.declare("Static modulus", "42.3e9", Double(0),
                      "Static Young's modulus E_s of a disc, for its strain rate sigma_dot / E_s, Pa.");
          prm.declare("Gauge positions", "0, 0.0125, -0.0125", dealii::Patterns::List(Double()),
                      "x of the specimen gauges SG1, SG2, ... on the loading axis (disc centre at 0), m; one per "
                      "specimen gauge column.");
        }
        analysis::ThreeWaveParameters::declare(prm);
        analysis::GaugeRuptureParameters::declare(prm);
      }

      void parse_parameters(const core::ParameterSet &prm) override
      {
        {
          auto record = prm.subsection("Record");
          file_ = prm.get_input_file("File");
          table_ = prm.read_referenced("File", [&] { return core::read_csv_table(file_, 3); });
          time_ = table_.column_index(prm.get("Time column"), file_);
          incident_ = columns(prm, "Incident column");
          transmitted_ = columns(prm, "Transmitted column");
          time_scale_ = prm.get_positive("Time scale");
          specimen_gauges_.clear();
          if (!prm.get("Specimen gauge columns").empty())
            for (const std::string &column : prm.get_list("Specimen gauge columns"))
              specimen_gauges_.push_back(table_.column_index(column, file_));
          table_.uniform_interval(time_, file_);
          if (table_.rows() < analysis::minimum_record_samples)
            throw core::InputError(file_ + ": the record holds " + std::to_string(table_.rows()) +
                                   " samples: the three-wave analysis needs at least " +
                                   std::to_string(analysis::minimum_record_samples));
          setup_.remove_baseline = prm.get("Baseline") == "pre-trigger";
          smoothing_ = prm.get_double("Smoothing");
          setup_.end_with_pulse = prm.get("Window end") == "pulse";
          correct_dispersion_ = prm.get("Dispersion correction") == "pochhammer-chree";
          radial_factors_ = prm.get_bool("Radial factors");
          prm.require(!radial_factors_ || correct_dispersion_, "Radial factors",
                      "expected false unless Dispersion correction = pochhammer-chree, whose mode shape the "
                      "factors come from");
#if !KOLSKY_HAVE_DISPERSION_CORRECTION
          prm.require(!correct_dispersion_, "Dispersion correction",
                      "expected none: this build has no fem module, whose Pochhammer-Chree curve the correction uses");
#endif
          {
            auto sub = prm.subsection("Incident channel");
            incident_channel_ = parse_channel(prm);
          }
          {
            auto sub = prm.subsection("Transmitted channel");
            transmitted_channel_ = parse_channel(prm);
          }
          {
            auto sub = prm.subsection("Specimen gauge channel");
            specimen_channel_ = parse_channel(prm);
          }
        }
        {
          auto specimen = prm.subsection("Specimen");
          setup_.specimen_diameter = prm.get_positive("Diameter");
          setup_.specimen_thickness = prm.get_positive("Thickness");
          setup_.static_modulus = prm.get_positive("Static modulus");
          const std::string shape = prm.get("Shape");
          setup_.specimen = shape == "cylinder"         ? analysis::SpecimenShape::cylinder
                            : shape == "flattened disc" ? analysis::SpecimenShape::flattened_disc
                                                        : analysis::SpecimenShape::disc;
          setup_.specimen_length = prm.get_double("Length");
          if (setup_.specimen == analysis::SpecimenShape::cylinder)
            prm.require(setup_.specimen_length > 0, "Length",
                        "expected the cylinder's length along the bars' axis in m (a cylinder has no default length)");
          setup_.flattening_deg = prm.get_double("Flattening");
          if (setup_.specimen == analysis::SpecimenShape::flattened_disc)
            prm.require(setup_.flattening_deg > 0, "Flattening", "expected a loading angle above 0 degrees for a flattened "
                                                                 "disc (a plain disc is Shape = disc)");
          shape_ = shape;
          gauge_positions_ = prm.get_double_list("Gauge positions");
          if (!specimen_gauges_.empty())
            prm.require(gauge_positions_.size() == specimen_gauges_.size(), "Gauge positions",
                        "expected one position for each of the " + std::to_string(specimen_gauges_.size()) +
                          " Record/Specimen gauge columns");
        }
        {
          auto bar = prm.subsection("Incident bar");
          bars_[0] = parse_bar(prm, setup_.specimen_thickness);
          setup_.incident_bar = bars_[0].bar;
          setup_.gauge_a_to_specimen = bars_[0].gauge_distance;
        }
        {
          auto bar = prm.subsection("Transmitted bar");
          bars_[1] = parse_bar(prm, setup_.specimen_thickness);
          setup_.transmitted_bar = bars_[1].bar;
          setup_.gauge_b_to_specimen = bars_[1].gauge_distance;
        }
        if (setup_.specimen == analysis::SpecimenShape::cylinder)
          {
            auto record = prm.subsection("Record");
            prm.require(specimen_gauges_.empty(), "Specimen gauge columns",
                        "expected none for a cylinder: the rupture of gauges across the loading axis is a disc's");
          }
        analysis::ThreeWaveParameters::parse(prm, setup_);
        rupture_ = analysis::GaugeRuptureParameters::parse(prm);
      }

      void run(RunContext &context) override
      {
        const analysis::GaugeRecord record = read_record();
        analysis::ThreeWaveResult result;
        try
          {
            result = analysis::analyse_three_waves(record, setup_);
          }
        catch (const std::invalid_argument &e)
          {
            throw core::InputError(file_ + ": " + e.what());
          }
        analysis::write_three_wave(result, context.results, context.summary);
        if (correct_dispersion_)
          compare_uncorrected(record, result, context.summary);
        if (!specimen_gauges_.empty())
          write_specimen_gauges(record, result, context);
        auto &S = context.summary;
        S.set("record.file", file_);
        S.set("record.samples", record.time.size());
        S.set("record.sample_interval_s", dt_);
        S.set("record.incident_channel", incident_channel_.describe() + gauges_note(incident_));
        S.set("record.transmitted_channel", transmitted_channel_.describe() + gauges_note(transmitted_));
        S.set("record.baseline", setup_.remove_baseline ? "pre-trigger mean of each channel subtracted" : "none");
        S.set("record.smoothing", smoothing_samples_ > 1
                                    ? "zero phase: centred moving average of " + std::to_string(smoothing_samples_) +
                                        " samples, run twice"
                                    : std::string("none"));
        S.set("record.window_end", setup_.end_with_pulse ? "with the pulse" : "with the record");
        S.set("specimen.shape", shape_);
        std::cout << "incident front at gauge A " << result.gauge_a_front_time * 1e6 << " us ("
                  << result.pretrigger_samples << " pre-trigger samples); P1 " << result.peak_force_incident_face
                  << " N, P2 " << result.peak_force_transmitted_face << " N at their peaks" << std::endl;
        if (setup_.specimen == analysis::SpecimenShape::cylinder)
          {
            const auto &c = result.compression;
            std::cout << "peak stress " << c.peak_stress[2] / 1e6 << " MPa (3-wave; 1-wave "
                      << c.peak_stress[0] / 1e6 << ", 2-wave " << c.peak_stress[1] / 1e6 << ") at "
                      << result.time_of_peak * 1e6 << " us; strain rate " << c.mean_strain_rate[2]
                      << " /s (3-wave; 1-wave " << c.mean_strain_rate[0] << ", 2-wave " << c.mean_strain_rate[1]
                      << "); final strain " << c.final_strain[2] << std::endl;
          }
        else
          std::cout << "peak tensile stress " << result.dynamic_tensile_strength / 1e6 << " MPa at "
                    << result.time_of_peak * 1e6 << " us; stress rate " << result.stress_rate_fit / 1e9
                    << " GPa/s and strain rate " << result.strain_rate << " /s by the 10-90 % fit, "
                    << result.stress_rate_secant / 1e9 << " GPa/s and " << result.strain_rate_secant
                    << " /s as peak over time of peak" << std::endl;
        if (!result.warning.empty())
          std::cout << "warning: " << result.warning << std::endl;
      }

      std::vector<std::string> series_names() const override { return {"three_wave"}; }

    private:
      /// One or two columns of one bar's gauges.
      std::vector<std::size_t> columns(const core::ParameterSet &prm, const std::string &entry) const
      {
        std::vector<std::size_t> c;
        for (const std::string &column : prm.get_list(entry))
          c.push_back(table_.column_index(column, file_));
        prm.require(c.size() == 1 || c.size() == 2, entry,
                    "expected one column, or two (comma-separated) of two gauges on the same bar");
        return c;
      }

      std::string gauges_note(const std::vector<std::size_t> &gauges) const
      {
        return gauges.size() > 1 ? "; the mean of two gauges (columns " + std::to_string(gauges[0] + 1) + " and " +
                                     std::to_string(gauges[1] + 1) + ")"
                                 : "";
      }

      std::vector<double> channel(const std::vector<std::size_t> &gauges,
                                  const analysis::ChannelCalibration &calibration) const
      {
        std::vector<const std::vector<double> *> g;
        for (const std::size_t c : gauges)
          g.push_back(&table_.columns[c]);
        return analysis::smooth_zero_phase(analysis::channel_strain(g, calibration), smoothing_samples_);
      }

      /// The record in strain, tension positive, on the exact grid of the
      /// time column's mean step: the column is uniform within printed
      /// round-off (checked when it was read, so no row is missing), and the
      /// grid keeps the round-off from counting as non-uniform sampling.
      /// The Pochhammer-Chree correction of each wave, each bar its own
      /// curve; the analysis without it, beside it in the summary.
      void install_dispersion_correction()
      {
#if KOLSKY_HAVE_DISPERSION_CORRECTION
        std::vector<std::shared_ptr<fem::DispersionCurve>> curves;
        for (const BarInput &b : bars_)
          curves.push_back(std::make_shared<fem::DispersionCurve>(fem::DispersionRelation::pochhammer_chree,
                                                                  b.bar.youngs_modulus, b.bar.density, b.poisson,
                                                                  0.5 * b.diameter));
        const bool radial = radial_factors_;
        setup_.dispersion = [curves, radial](const std::vector<double> &wave, double dt, double distance,
                                             bool incident) {
          const fem::DispersionCurve &curve = *curves[incident ? 0 : 1];
          const auto shifted = fem::dispersive_shift(wave, dt, distance, curve);
          return radial ? fem::surface_to_mean(shifted, dt, curve) : shifted;
        };
#endif
      }

      void compare_uncorrected(const analysis::GaugeRecord &record, const analysis::ThreeWaveResult &corrected,
                               io::Summary &S) const
      {
        analysis::ThreeWaveSetup plain = setup_;
        plain.dispersion = nullptr;
        const auto r = analysis::analyse_three_waves(record, plain);
        const bool cylinder = setup_.specimen == analysis::SpecimenShape::cylinder;
        const auto stress = [&](const analysis::ThreeWaveResult &w) {
          return cylinder ? w.compression.peak_stress[2] : w.dynamic_tensile_strength;
        };
        S.set("dispersion.correction", radial_factors_ ? "Pochhammer-Chree phase velocity of each bar, gauge to "
                                                         "specimen face, and the surface strain turned into the "
                                                         "section's mean by the mode shape"
                                                       : "Pochhammer-Chree phase velocity of each bar, gauge to "
                                                         "specimen face");
        S.set("dispersion.uncorrected.peak_stress_Pa", stress(r));
        S.set("dispersion.uncorrected.peak_force_incident_face_N", r.peak_force_incident_face);
        S.set("dispersion.uncorrected.peak_force_transmitted_face_N", r.peak_force_transmitted_face);
        S.set("dispersion.uncorrected.time_of_peak_s", r.time_of_peak);
        S.set("dispersion.uncorrected.equilibrium_window_s", std::vector<double>{r.eta_window_start, r.eta_window_end});
        S.set("dispersion.peak_stress_change", (stress(corrected) - stress(r)) / stress(r));
        if (cylinder)
          S.set("dispersion.uncorrected.strain_rate_per_s", r.compression.mean_strain_rate[2]);
      }

      analysis::GaugeRecord read_record()
      {
        if (correct_dispersion_ && !setup_.dispersion)
          install_dispersion_correction();
        const auto &t = table_.columns[time_];
        const double step = (t.back() - t.front()) / double(t.size() - 1);
        dt_ = step * time_scale_;
        smoothing_samples_ = smoothing_ > 0 ? std::size_t(std::lround(smoothing_ / dt_)) | 1u : 0;
        analysis::GaugeRecord record;
        for (std::size_t i = 0; i < t.size(); ++i)
          record.time.push_back((t.front() + double(i) * step) * time_scale_);
        record.incident = channel(incident_, incident_channel_);
        record.transmitted = channel(transmitted_, transmitted_channel_);
        return record;
      }

      /// The specimen gauges on the faces' clock: a sample taken at record
      /// time t belongs to face time t - t_front - L_A / c, when the stress
      /// the three-wave analysis gives acted on the disc.
      void write_specimen_gauges(const analysis::GaugeRecord &record, const analysis::ThreeWaveResult &waves,
                                 RunContext &context) const
      {
        const double shift = waves.gauge_a_front_time +
                             setup_.gauge_a_to_specimen / setup_.incident_bar.wave_speed();
        const double dt = waves.time.size() > 1 ? waves.time[1] - waves.time[0] : 0;
        std::vector<std::vector<double>> gauge;
        for (const std::size_t c : specimen_gauges_)
          gauge.push_back(channel({c}, specimen_channel_));
        std::vector<double> time, stress;
        std::vector<std::vector<double>> strain(specimen_gauges_.size());
        for (std::size_t i = 0; i < record.time.size(); ++i)
          {
            const double tau = record.time[i] - shift;
            if (tau < 0 || dt <= 0 || tau > waves.time.back())
              continue;
            const std::size_t k = std::min(std::size_t(tau / dt), waves.time.size() - 2);
            const double w = (tau - waves.time[k]) / dt;
            time.push_back(tau);
            stress.push_back((1 - w) * waves.tensile_stress[k] + w * waves.tensile_stress[k + 1]);
            for (std::size_t g = 0; g < specimen_gauges_.size(); ++g)
              strain[g].push_back(gauge[g][i]);
          }
        const auto rupture = analysis::write_specimen_gauge_ruptures(context.summary, gauge_positions_, time, strain,
                                                                     stress, rupture_);
        std::cout << "specimen gauges: ruptured at";
        for (std::size_t g = 0; g < rupture.size(); ++g)
          std::cout << (g ? ", " : " ") << "SG" << g + 1 << " " << rupture[g] * 1e6 << " us";
        std::cout << " after the front reached the face" << std::endl;
      }

      bool correct_dispersion_ = false, radial_factors_ = false;
      BarInput bars_[2];
      std::string file_, shape_;
      core::CsvTable table_;
      std::size_t time_ = 0;
      std::vector<std::size_t> incident_, transmitted_, specimen_gauges_;
      double time_scale_ = 1, smoothing_ = 0, dt_ = 0;
      std::size_t smoothing_samples_ = 0;
      analysis::ChannelCalibration incident_channel_, transmitted_channel_, specimen_channel_;
      analysis::ThreeWaveSetup setup_;
      std::vector<double> gauge_positions_;
      analysis::GaugeRuptureSettings rupture_;
    };
  } // namespace

  std::unique_ptr<Scene> make_analyze_shpb_scene()
  {
    return std::make_unique<AnalyzeShpbScene>();
  }
} // namespace kolsky::scenes
