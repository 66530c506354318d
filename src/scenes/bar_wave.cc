// One FEM bar, a pulse and gauges, checked against the theory of its model.
#include <kolsky/core/input_error.h>
#include <kolsky/fem/bar.h>
#include <kolsky/fem/bar_input.h>
#include <kolsky/fem/dispersion.h>
#include <kolsky/fem/pulse.h>
#include <kolsky/fem/striker.h>
#include <kolsky/scenes/bar_wave.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace kolsky::scenes
{
  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::List;

    struct SignalErrors
    {
      double rel_l2 = 0.0, peak = 0.0, arrival = 0.0;
    };

    // First time |s| reaches half of its peak, interpolated between samples.
    double arrival_time(const std::vector<double> &t, const std::vector<double> &s)
    {
      double peak = 0.0;
      for (double v : s)
        peak = std::max(peak, std::abs(v));
      for (std::size_t i = 1; i < s.size(); ++i)
        if (std::abs(s[i]) >= 0.5 * peak)
        {
          const double a = std::abs(s[i - 1]), b = std::abs(s[i]);
          return t[i - 1] + (t[i] - t[i - 1]) * (0.5 * peak - a) / (b - a);
        }
      return t.empty() ? 0.0 : t.back();
    }

    SignalErrors compare(const std::vector<double> &t, const std::vector<double> &fe,
                         const std::vector<double> &theory)
    {
      SignalErrors e;
      double d2 = 0.0, r2 = 0.0, pf = 0.0, pt = 0.0;
      for (std::size_t i = 0; i < fe.size(); ++i)
      {
        d2 += (fe[i] - theory[i]) * (fe[i] - theory[i]);
        r2 += theory[i] * theory[i];
        pf = std::max(pf, std::abs(fe[i]));
        pt = std::max(pt, std::abs(theory[i]));
      }
      e.rel_l2 = r2 > 0.0 ? std::sqrt(d2 / r2) : 0.0;
      e.peak = pt > 0.0 ? (pf - pt) / pt : 0.0;
      e.arrival = arrival_time(t, fe) - arrival_time(t, theory);
      return e;
    }

    class BarWaveScene : public Scene
    {
    public:
      void declare_parameters(core::ParameterSet &prm) const override
      {
        fem::BarSettings defaults;
        defaults.length = 1.5;
        defaults.degree = 2;
        fem::BarInput::declare(prm, "Bar", defaults, {});
        fem::PulseInput::declare(prm);
        {
          auto s = prm.subsection("Gauges");
          prm.declare("Names", "A", List(Anything()), "Gauge names, comma separated.");
          prm.declare("Axial positions", "0.75", List(Double(0)), "x of each gauge from the loaded end, m.");
          prm.declare("Lateral positions", "", List(Double()),
                      "y (fem2d, -d/2..d/2) or r (axisymmetric, 0..d/2) of each gauge, m; empty: on the axis. "
                      "Lab gauges sit on the surface (d/2).");
        }
        {
          auto s = prm.subsection("Run");
          prm.declare("End time", "0", Double(0),
                      "Simulated time, s; 0: until the pulse (and a far-end reflection) has passed every gauge.");
          prm.declare("Time step", "0", Double(0), "dt, s; 0 takes the stable step. A larger one than stable is refused.");
          prm.declare("Sample every", "1", Integer(1), "Record the gauges every this many steps.");
        }
      }

      void parse_parameters(const core::ParameterSet &prm) override
      {
        bar_ = fem::BarInput::parse(prm, "Bar", "bar", {});
        const fem::PulseInput pulse = fem::PulseInput::parse(prm);
        shape_ = pulse.shape;
        pulse_ = pulse.pulse;
        if (pulse.striker())
          {
            striker_length_ = pulse.striker_length;
            striker_velocity_ = pulse.striker_velocity;
            contact_stiffness_ = pulse.contact_stiffness;
            // 1D theory of equal bars: a rectangular pulse rho c0 v / 2 for 2 L_s / c0
            const double c0 = std::sqrt(bar_.youngs_modulus / bar_.density);
            const double T = 2.0 * striker_length_ / c0;
            pulse_ = fem::make_table({0.0, 1e-12 * T, T, T * (1 + 1e-12)},
                                     std::vector<double>(4, 0.5 * bar_.density * c0 * striker_velocity_), 0.0,
                                     "striker theory");
          }
        {
          auto s = prm.subsection("Gauges");
          gauge_names_ = prm.get_list("Names");
          gauge_x_ = prm.get_double_list("Axial positions");
          gauge_lateral_ = prm.get_double_list("Lateral positions");
          prm.require(!gauge_names_.empty(), "Names", "at least one gauge");
          prm.require(gauge_x_.size() == gauge_names_.size(), "Axial positions",
                      "one position a gauge (" + std::to_string(gauge_names_.size()) + " names)");
          if (gauge_lateral_.empty())
            gauge_lateral_.assign(gauge_names_.size(), 0.0);
          prm.require(gauge_lateral_.size() == gauge_names_.size(), "Lateral positions",
                      "empty or one position a gauge");
          for (double x : gauge_x_)
            prm.require(x >= 0.0 && x <= bar_.length, "Axial positions",
                        "positions within the bar length " + std::to_string(bar_.length) + " m");
          const double half = 0.5 * bar_.diameter;
          for (double y : gauge_lateral_)
            prm.require(bar_.model != fem::BarModel::fem1d ? (y <= half + 1e-12 &&
                                                              y >= (bar_.model == fem::BarModel::fem2d ? -half : 0.0) - 1e-12)
                                                           : y == 0.0,
                        "Lateral positions", "positions inside the cross-section (fem1d: 0)");
        }
        {
          auto s = prm.subsection("Run");
          end_time_ = prm.get_double("End time");
          time_step_ = prm.get_double("Time step");
          sample_every_ = unsigned(prm.get_integer("Sample every"));
          time_step_location_ = prm.location("Time step");
        }
      }

      void run(RunContext &context) override
      {
        const auto wall_start = std::chrono::steady_clock::now();
        fem::Bar bar(bar_);
        const double c0 = bar.c0(), E = bar_.youngs_modulus;
        const bool striker = shape_ == "striker";
        std::unique_ptr<fem::Bar> striker_bar;
        std::unique_ptr<fem::StrikerImpact> impact;
        if (striker)
        {
          fem::BarSettings ss = bar_;
          ss.name = "striker";
          ss.model = fem::BarModel::fem1d;
          ss.cross_section = fem::CrossSection::strip;
          ss.thickness = bar.area() / bar_.diameter; // same area as the bar
          ss.length = striker_length_;
          ss.element_size = bar.cell_size()[0];
          ss.end_condition[0] = ss.end_condition[1] = fem::EndCondition::free;
          striker_bar = std::make_unique<fem::Bar>(ss);
          impact = std::make_unique<fem::StrikerImpact>(*striker_bar, bar, striker_velocity_, contact_stiffness_);
        }
        else
          bar.set_pulse(0, pulse_);

        for (std::size_t g = 0; g < gauge_names_.size(); ++g)
          bar.add_gauge(gauge_names_[g], gauge_x_[g], gauge_lateral_[g]);

        const double stable = striker ? bar_.safety_factor * impact->critical_time_step() : bar.stable_time_step();
        const double dt = time_step_ > 0.0 ? time_step_ : stable;
        try
        {
          if (striker)
            impact->set_time_step(dt);
          else
            bar.set_time_step(dt);
        }
        catch (const core::InputError &e)
        {
          throw core::InputError(time_step_location_ + ": " + e.what());
        }
        const double x_max = *std::max_element(gauge_x_.begin(), gauge_x_.end());
        const bool reflecting = bar_.end_condition[1] != fem::EndCondition::dashpot;
        const double t_pulse = pulse_->end_time();
        const double t_end =
          end_time_ > 0.0 ? end_time_
                          : t_pulse + (reflecting ? 2.0 * bar_.length - std::min(x_max, bar_.length) : x_max) / c0 +
                              0.25 * t_pulse + 20e-6;
        if (striker)
          impact->initialize(0.0);
        else
          bar.initialize(0.0);

        const unsigned ng = bar.n_gauges();
        std::vector<double> times{0.0};
        std::vector<std::vector<double>> strain(ng), velocity(ng);
        for (unsigned g = 0; g < ng; ++g)
        {
          strain[g].push_back(bar.gauge_strain(g));
          velocity[g].push_back(bar.gauge_velocity(g));
        }
        io::TimeSeries &energy_series = context.results.create_series(
          "energy", {{"time", "s"}, {"kinetic", "J"}, {"strain", "J"}, {"dashpot_absorbed", "J"},
                     {"external_work", "J"}});
        unsigned long steps = 0;
        const unsigned long n_steps = (unsigned long)std::ceil(t_end / dt - 1e-9);
        double input_peak = 0.0;
        for (; steps < n_steps; ++steps)
        {
          if (striker)
            impact->step();
          else
            bar.step();
          if ((steps + 1) % sample_every_ == 0)
          {
            times.push_back(bar.time());
            for (unsigned g = 0; g < ng; ++g)
            {
              strain[g].push_back(bar.gauge_strain(g));
              velocity[g].push_back(bar.gauge_velocity(g));
            }
          }
          if (steps % 200 == 0)
          {
            RunContext::throw_if_stop_requested();
            const fem::BarEnergy e = bar.energy();
            energy_series.append({bar.time(), e.kinetic, e.strain, e.dashpot_absorbed, e.external_work});
            input_peak = std::max(input_peak, e.external_work + (striker ? 0.5 * striker_bar->total_mass() *
                                                                               striker_velocity_ * striker_velocity_
                                                                         : 0.0));
            if (!std::isfinite(e.total()) || e.total() > 10.0 * input_peak + 1e-30)
              throw core::RunAborted("bar_wave: the energy of the bar grew to " + std::to_string(e.total()) +
                                     " J at t = " + std::to_string(bar.time()) +
                                     " s, beyond ten times the work put in; the step is unstable");
            context.results.flush_if_due();
          }
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

        // theories: model dispersion and rod theory, with one far-end reflection
        fem::DispersionRelation rel = fem::DispersionRelation::none;
        if (bar_.model == fem::BarModel::axisymmetric)
          rel = fem::DispersionRelation::pochhammer_chree;
        else if (bar_.model == fem::BarModel::fem2d)
          rel = fem::DispersionRelation::rayleigh_lamb_plane_stress;
        const fem::DispersionCurve curve(rel, E, bar_.density, bar_.poisson_ratio, 0.5 * bar_.diameter);
        const double dts = dt * sample_every_;
        std::vector<double> source(times.size());
        for (std::size_t i = 0; i < times.size(); ++i)
          source[i] = -pulse_->value(times[i]) / E; // strain at x = 0
        const double reflect_sign = bar_.end_condition[1] == fem::EndCondition::free ? -1.0 : 1.0;

        context.summary.set("bar.model", fem::to_string(bar_.model));
        context.summary.set("bar.cross_section", bar.cross_section_description());
        context.summary.set("bar.area_m2", bar.area());
        context.summary.set("bar.length_m", bar_.length);
        context.summary.set("bar.diameter_m", bar_.diameter);
        context.summary.set("bar.element_order", int(bar_.degree));
        context.summary.set("bar.element_size_m", bar.cell_size()[0]);
        context.summary.set("bar.cells", int(bar.n_cells()));
        context.summary.set("bar.stiffness_operator", fem::to_string(bar.stiffness_operator()));
        context.summary.set("bar.far_end", fem::to_string(bar_.end_condition[1]));
        context.summary.set("bar.c0_m_per_s", c0);
        context.summary.set("pulse", striker ? "striker " + std::to_string(striker_length_) + " m at " +
                                                 std::to_string(striker_velocity_) + " m/s; theory: " +
                                                 pulse_->describe()
                                           : pulse_->describe());
        context.summary.set("theory.model", fem::to_string(rel));
        context.summary.set("dofs", int(bar.n_dofs()));
        context.summary.set("dt_s", dt);
        context.summary.set("stable_dt_s", stable);
        context.summary.set("steps", std::int64_t(steps));
        context.summary.set("end_time_s", bar.time());
        context.summary.set("wall_seconds", wall);

        for (unsigned g = 0; g < ng; ++g)
        {
          const double x = gauge_x_[g];
          std::vector<double> rod(times.size()), model;
          for (std::size_t i = 0; i < times.size(); ++i)
          {
            rod[i] = -pulse_->value(times[i] - x / c0) / E;
            if (reflecting)
              rod[i] += reflect_sign * -pulse_->value(times[i] - (2.0 * bar_.length - x) / c0) / E;
          }
          if (rel == fem::DispersionRelation::none)
            model = rod;
          else
          {
            model = fem::propagate(source, dts, x, curve);
            if (reflecting)
            {
              const auto r = fem::propagate(source, dts, 2.0 * bar_.length - x, curve);
              for (std::size_t i = 0; i < model.size(); ++i)
                model[i] += reflect_sign * r[i];
            }
          }
          const SignalErrors em = compare(times, strain[g], model), e1 = compare(times, strain[g], rod);
          io::TimeSeries &series = context.results.create_series(
            "gauge_" + gauge_names_[g], {{"time", "s"}, {"strain", "1"}, {"stress", "Pa"}, {"velocity", "m/s"},
                                          {"model_theory_strain", "1"}, {"rod_theory_strain", "1"}});
          double peak = 0.0;
          for (std::size_t i = 0; i < times.size(); ++i)
          {
            series.append({times[i], strain[g][i], E * strain[g][i], velocity[g][i], model[i], rod[i]});
            peak = std::max(peak, std::abs(strain[g][i]));
          }
          const std::string k = "gauge." + gauge_names_[g] + ".";
          context.summary.set(k + "x_m", x);
          context.summary.set(k + "lateral_m", gauge_lateral_[g]);
          context.summary.set(k + "peak_strain", peak);
          context.summary.set(k + "peak_stress_Pa", E * peak);
          context.summary.set(k + "rel_l2_error_vs_model_theory", em.rel_l2);
          context.summary.set(k + "rel_l2_error_vs_1d_theory", e1.rel_l2);
          context.summary.set(k + "peak_error_vs_model_theory", em.peak);
          context.summary.set(k + "peak_error_vs_1d_theory", e1.peak);
          context.summary.set(k + "arrival_time_error_s", em.arrival);
          context.summary.set(k + "arrival_time_error_vs_1d_theory_s", e1.arrival);
        }
        const fem::BarEnergy e = bar.energy();
        const double input = striker ? e.external_work : e.external_work;
        context.summary.set("energy.input_J", input);
        context.summary.set("energy.kinetic_J", e.kinetic);
        context.summary.set("energy.strain_J", e.strain);
        context.summary.set("energy.dashpot_absorbed_J", e.dashpot_absorbed);
        if (input > 0.0)
          context.summary.set("energy.balance_error",
                              std::abs(input - e.total() - e.dashpot_absorbed) / input);
        context.results.flush();
      }

    private:
      fem::BarSettings bar_;
      std::string shape_;
      std::shared_ptr<const fem::Pulse> pulse_;
      double striker_length_ = 0.0, striker_velocity_ = 0.0, contact_stiffness_ = 0.0;
      std::vector<std::string> gauge_names_;
      std::vector<double> gauge_x_, gauge_lateral_;
      double end_time_ = 0.0, time_step_ = 0.0;
      unsigned sample_every_ = 1;
      std::string time_step_location_;
    };
  } // namespace

  std::unique_ptr<Scene> make_bar_wave_scene() { return std::make_unique<BarWaveScene>(); }
} // namespace kolsky::scenes
