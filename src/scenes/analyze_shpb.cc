#include <kolsky/analysis/three_wave_io.h>
#include <kolsky/core/csv_table.h>
#include <kolsky/core/input_error.h>
#include <kolsky/scenes/analyze_shpb.h>

#include <cmath>
#include <iostream>

namespace kolsky::scenes
{
  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;

    class AnalyzeShpbScene : public Scene
    {
    public:
      void declare_parameters(core::ParameterSet &prm) const override
      {
        {
          auto record = prm.subsection("Record");
          prm.declare("File", "", Anything(),
                      "CSV file of the gauge record: a time column and the strains (or bridge voltages) of gauge A "
                      "on the incident bar and gauge B on the transmitted bar. Relative to this file's folder.");
          prm.declare("Time column", "1", Anything(), "Column of the time: a 1-based number or a header name.");
          prm.declare("Incident column", "2", Anything(), "Column of gauge A (incident + reflected waves).");
          prm.declare("Transmitted column", "3", Anything(), "Column of gauge B (transmitted wave).");
          prm.declare("Time scale", "1", Double(0), "Factor that turns the time column into seconds (1e-6 for us).");
          prm.declare("Signal units", "strain", Selection("strain|volts"),
                      "strain: engineering strain, tension positive. volts: bridge output, converted with the "
                      "bridge entries below.");
          prm.declare("Gauge factor", "2.0", Double(0), "Strain-gauge factor GF.");
          prm.declare("Bridge excitation", "10", Double(0), "Bridge excitation voltage V_ex, V.");
          prm.declare("Amplifier gain", "1", Double(0), "Amplifier gain G between bridge and recorder.");
          prm.declare("Active arms", "1", Selection("1|2|4"),
                      "Active gauges in the Wheatstone bridge: 1 quarter, 2 half, 4 full; eps = 4 V / (N GF V_ex G).");
          prm.declare("Compression sign", "negative", Selection("negative|positive"),
                      "Sign of a compressive wave in the record; 'positive' flips every signal.");
          prm.declare("Specimen gauge columns", "", Anything(),
                      "Columns of the specimen gauges SG1, SG2, ... glued across the loading axis (numbers or "
                      "header names, comma-separated; empty for none), on the record's clock and in its units "
                      "and bridge conversion, tension positive.");
        }
        {
          auto bars = prm.subsection("Bars");
          prm.declare("Young's modulus", "210e9", Double(0), "E of both bars, Pa.");
          prm.declare("Density", "7800", Double(0), "Density of both bars, kg/m^3.");
          prm.declare("Diameter", "0.05", Double(0), "Bar diameter, m.");
          prm.declare("Cross section", "round", Selection("round|strip"),
                      "round: A = pi d^2/4 (a lab bar); strip: A = d t with t the specimen thickness (a 2D model).");
          prm.declare("Gauge A to specimen", "0.75", Double(0), "Distance from gauge A to the incident bar's specimen face, m.");
          prm.declare("Gauge B to specimen", "0.375", Double(0), "Distance from the transmitted bar's specimen face to gauge B, m.");
        }
        {
          auto specimen = prm.subsection("Specimen");
          prm.declare("Diameter", "0.05", Double(0), "Disc diameter D, m.");
          prm.declare("Thickness", "0.015", Double(0), "Disc thickness t, m.");
          prm.declare("Static modulus", "42.3e9", Double(0), "Static Young's modulus E_s for the strain rate, Pa.");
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
          incident_ = table_.column_index(prm.get("Incident column"), file_);
          transmitted_ = table_.column_index(prm.get("Transmitted column"), file_);
          time_scale_ = prm.get_positive("Time scale");
          volts_ = prm.get("Signal units") == "volts";
          gauge_factor_ = prm.get_positive("Gauge factor");
          excitation_ = prm.get_positive("Bridge excitation");
          gain_ = prm.get_positive("Amplifier gain");
          arms_ = unsigned(prm.get_integer("Active arms"));
          sign_ = prm.get("Compression sign") == "positive" ? -1.0 : 1.0;
          specimen_gauges_.clear();
          if (!prm.get("Specimen gauge columns").empty())
            for (const std::string &column : prm.get_list("Specimen gauge columns"))
              specimen_gauges_.push_back(table_.column_index(column, file_));
          const auto &t = table_.columns[time_];
          table_.uniform_interval(time_, file_);
          if (t.size() < analysis::minimum_record_samples)
            throw core::InputError(file_ + ": the record holds " + std::to_string(t.size()) +
                                   " samples: the three-wave analysis needs at least " +
                                   std::to_string(analysis::minimum_record_samples));
        }
        {
          auto specimen = prm.subsection("Specimen");
          setup_.specimen_diameter = prm.get_positive("Diameter");
          setup_.specimen_thickness = prm.get_positive("Thickness");
          setup_.static_modulus = prm.get_positive("Static modulus");
          gauge_positions_ = prm.get_double_list("Gauge positions");
          if (!specimen_gauges_.empty())
            prm.require(gauge_positions_.size() == specimen_gauges_.size(), "Gauge positions",
                        "expected one position for each of the " + std::to_string(specimen_gauges_.size()) +
                          " Record/Specimen gauge columns");
        }
        {
          auto bars = prm.subsection("Bars");
          const double d = prm.get_positive("Diameter");
          for (auto *bar : {&setup_.incident_bar, &setup_.transmitted_bar})
            {
              bar->youngs_modulus = prm.get_positive("Young's modulus");
              bar->density = prm.get_positive("Density");
              bar->area = prm.get("Cross section") == "round" ? M_PI * d * d / 4 : d * setup_.specimen_thickness;
            }
          setup_.gauge_a_to_specimen = prm.get_positive("Gauge A to specimen");
          setup_.gauge_b_to_specimen = prm.get_positive("Gauge B to specimen");
        }
        analysis::ThreeWaveParameters::parse(prm, setup_);
        rupture_ = analysis::GaugeRuptureParameters::parse(prm);
      }

      void run(RunContext &context) override
      {
        analysis::GaugeRecord record;
        const auto &t = table_.columns[time_];
        // The time column is uniform within printed round-off (checked when
        // it was read, so no row is missing): the exact grid of its mean step
        // keeps the round-off from counting as non-uniform sampling.
        const double dt = (t.back() - t.front()) / double(t.size() - 1);
        const double scale =
          volts_ ? analysis::bridge_voltage_to_strain(1.0, gauge_factor_, excitation_, gain_, arms_) : 1.0;
        for (std::size_t i = 0; i < t.size(); ++i)
          {
            record.time.push_back((t.front() + double(i) * dt) * time_scale_);
            record.incident.push_back(sign_ * scale * table_.columns[incident_][i]);
            record.transmitted.push_back(sign_ * scale * table_.columns[transmitted_][i]);
          }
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
        if (!specimen_gauges_.empty())
          write_specimen_gauges(record, result, scale, context);
        context.summary.set("record.file", file_);
        context.summary.set("record.samples", record.time.size());
        context.summary.set("record.sample_interval_s", dt * time_scale_);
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
      /// The specimen gauges on the faces' clock: a sample taken at record
      /// time t belongs to face time t - t_front - L_A / c, when the stress
      /// the three-wave analysis gives acted on the disc.
      void write_specimen_gauges(const analysis::GaugeRecord &record, const analysis::ThreeWaveResult &waves,
                                 double scale, RunContext &context) const
      {
        const double shift = waves.gauge_a_front_time +
                             setup_.gauge_a_to_specimen / setup_.incident_bar.wave_speed();
        const double dt = waves.time.size() > 1 ? waves.time[1] - waves.time[0] : 0;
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
              strain[g].push_back(sign_ * scale * table_.columns[specimen_gauges_[g]][i]);
          }
        const auto rupture = analysis::write_specimen_gauge_ruptures(context.summary, gauge_positions_, time, strain,
                                                                     stress, rupture_);
        std::cout << "specimen gauges: ruptured at";
        for (std::size_t g = 0; g < rupture.size(); ++g)
          std::cout << (g ? ", " : " ") << "SG" << g + 1 << " " << rupture[g] * 1e6 << " us";
        std::cout << " after the front reached the face" << std::endl;
      }

      std::string file_;
      core::CsvTable table_;
      std::size_t time_ = 0, incident_ = 1, transmitted_ = 2;
      double time_scale_ = 1, gauge_factor_ = 2, excitation_ = 10, gain_ = 1, sign_ = 1;
      unsigned arms_ = 1;
      bool volts_ = false;
      analysis::ThreeWaveSetup setup_;
      std::vector<std::size_t> specimen_gauges_;
      std::vector<double> gauge_positions_;
      analysis::GaugeRuptureSettings rupture_;
    };
  } // namespace

  std::unique_ptr<Scene> make_analyze_shpb_scene()
  {
    return std::make_unique<AnalyzeShpbScene>();
  }
} // namespace kolsky::scenes
