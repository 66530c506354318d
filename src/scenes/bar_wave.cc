// One FEM bar, a pulse and gauges, checked against the theory of its model.
#include <kolsky/core/input_error.h>
#include <kolsky/fem/bar.h>
#include <kolsky/fem/bar_input.h>
#include <kolsky/fem/dispersion.h>
#include <kolsky/fem/pulse.h>
#include <kolsky/fem/striker.h>
#include <kolsky/scenes/bar_wave.h>
#include <kolsky/scenes/parameter_blocks.h>
#include <kolsky/scenes/time_loop.h>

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
    using clock_type = std::chrono::steady_clock;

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

    class BarWaveRun;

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
          declare_time_step(prm);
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

      void run(RunContext &context) override;
      std::vector<std::string> series_names() const override
      {
        std::vector<std::string> names{"energy"};
        for (const auto &gauge : gauge_names_)
          names.push_back("gauge_" + gauge);
        return names;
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

      friend class BarWaveRun;
    };

    /// One run of the scene: the bar (and striker), the gauges' records, and
    /// their comparison with the theories of the bar's model.
    class BarWaveRun
    {
    public:
      BarWaveRun(const BarWaveScene &scene, RunContext &ctx)
        : s_(scene)
        , ctx_(ctx)
      {}

      void build();
      void choose_time_step();
      void propagate();
      void report_bar() const;
      void compare_gauges_with_theory();
      void report_energy();

    private:
      double step();
      void record_gauges();
      void guard_energy(double t);

      const BarWaveScene &s_;
      RunContext &ctx_;
      clock_type::time_point wall_start_ = clock_type::now();
      double wall_ = 0;
      std::unique_ptr<fem::Bar> bar_, striker_bar_;
      std::unique_ptr<fem::StrikerImpact> impact_;
      bool striker_ = false;
      double stable_ = 0, dt_ = 0, t_end_ = 0;
      io::TimeSeries *energy_series_ = nullptr;
      std::vector<double> times_;
      std::vector<std::vector<double>> strain_, velocity_;
      unsigned long steps_ = 0, n_steps_ = 0;
      double input_peak_ = 0;
    };

    void BarWaveScene::run(RunContext &context)
    {
      BarWaveRun run(*this, context);
      run.build();
      run.choose_time_step();
      run.propagate();
      run.report_bar();
      run.compare_gauges_with_theory();
      run.report_energy();
    }

    void BarWaveRun::build()
    {
      bar_ = std::make_unique<fem::Bar>(s_.bar_);
      striker_ = s_.shape_ == "striker";
      if (striker_)
        {
          fem::BarSettings ss = s_.bar_;
          ss.name = "striker";
          ss.model = fem::BarModel::fem1d;
          ss.cross_section = fem::CrossSection::strip;
          ss.thickness = bar_->area() / s_.bar_.diameter; // same area as the bar
          ss.length = s_.striker_length_;
          ss.element_size = bar_->cell_size()[0];
          ss.end_condition[0] = ss.end_condition[1] = fem::EndCondition::free;
          striker_bar_ = std::make_unique<fem::Bar>(ss);
          impact_ = std::make_unique<fem::StrikerImpact>(*striker_bar_, *bar_, s_.striker_velocity_,
                                                         s_.contact_stiffness_);
        }
      else
        bar_->set_pulse(0, s_.pulse_);
      for (std::size_t g = 0; g < s_.gauge_names_.size(); ++g)
        bar_->add_gauge(s_.gauge_names_[g], s_.gauge_x_[g], s_.gauge_lateral_[g]);
    }

    /// The step, and the end: until the pulse (and a far-end reflection) has
    /// passed every gauge, unless an end time is set.
    void BarWaveRun::choose_time_step()
    {
      stable_ = striker_ ? s_.bar_.safety_factor * impact_->critical_time_step() : bar_->stable_time_step();
      dt_ = s_.time_step_ > 0.0 ? s_.time_step_ : stable_;
      try
        {
          if (striker_)
            impact_->set_time_step(dt_);
          else
            bar_->set_time_step(dt_);
        }
      catch (const core::InputError &e)
        {
          throw core::InputError(s_.time_step_location_ + ": " + e.what());
        }
      const double x_max = *std::max_element(s_.gauge_x_.begin(), s_.gauge_x_.end());
      const bool reflecting = s_.bar_.end_condition[1] != fem::EndCondition::dashpot;
      const double t_pulse = s_.pulse_->end_time();
      const double length = s_.bar_.length;
      t_end_ = s_.end_time_ > 0.0
                 ? s_.end_time_
                 : t_pulse + (reflecting ? 2.0 * length - std::min(x_max, length) : x_max) / bar_->c0() +
                     0.25 * t_pulse + 20e-6;
      if (striker_)
        impact_->initialize(0.0);
      else
        bar_->initialize(0.0);
    }

    void BarWaveRun::propagate()
    {
      const unsigned ng = bar_->n_gauges();
      times_ = {0.0};
      strain_.resize(ng);
      velocity_.resize(ng);
      for (unsigned g = 0; g < ng; ++g)
        {
          strain_[g].push_back(bar_->gauge_strain(g));
          velocity_[g].push_back(bar_->gauge_velocity(g));
        }
      energy_series_ = &ctx_.results.create_series(
        "energy", {{"time", "s"}, {"kinetic", "J"}, {"strain", "J"}, {"dashpot_absorbed", "J"},
                   {"external_work", "J"}});
      n_steps_ = (unsigned long)std::ceil(t_end_ / dt_ - 1e-9);
      TimeLoop loop(ctx_, "bar_wave", t_end_);
      Phase phase;
      phase.name = striker_ ? "striker and bar" : "pulse in the bar";
      phase.goes_on = [this](double) { return steps_ < n_steps_; };
      phase.step = [this] { return step(); };
      phase.samplers = {every_steps(s_.sample_every_, [this](double) { record_gauges(); }),
                        // the energy of the first step of every 200
                        [this](double t) {
                          if ((steps_ - 1) % 200 == 0)
                            guard_energy(t);
                        }};
      loop.run(phase);
      wall_ = std::chrono::duration<double>(clock_type::now() - wall_start_).count();
    }

    double BarWaveRun::step()
    {
      if (striker_)
        impact_->step();
      else
        bar_->step();
      ++steps_;
      return bar_->time();
    }

    void BarWaveRun::record_gauges()
    {
      times_.push_back(bar_->time());
      for (unsigned g = 0; g < bar_->n_gauges(); ++g)
        {
          strain_[g].push_back(bar_->gauge_strain(g));
          velocity_[g].push_back(bar_->gauge_velocity(g));
        }
    }

    /// The energy series, and a stop when the bar's energy grows beyond ten
    /// times the work put in (an unstable step).
    void BarWaveRun::guard_energy(double t)
    {
      const fem::BarEnergy e = bar_->energy();
      energy_series_->append({t, e.kinetic, e.strain, e.dashpot_absorbed, e.external_work});
      const double v = s_.striker_velocity_;
      input_peak_ =
        std::max(input_peak_, e.external_work + (striker_ ? 0.5 * striker_bar_->total_mass() * v * v : 0.0));
      if (!std::isfinite(e.total()) || e.total() > 10.0 * input_peak_ + 1e-30)
        throw core::RunAborted("bar_wave: the energy of the bar grew to " + std::to_string(e.total()) +
                               " J at t = " + std::to_string(t) +
                               " s, beyond ten times the work put in; the step is unstable");
      ctx_.results.flush_if_due();
    }

    void BarWaveRun::report_bar() const
    {
      const fem::BarSettings &b = s_.bar_;
      io::Summary &S = ctx_.summary;
      S.set("bar.model", fem::to_string(b.model));
      S.set("bar.cross_section", bar_->cross_section_description());
      S.set("bar.area_m2", bar_->area());
      S.set("bar.length_m", b.length);
      S.set("bar.diameter_m", b.diameter);
      S.set("bar.element_order", int(b.degree));
      S.set("bar.element_size_m", bar_->cell_size()[0]);
      S.set("bar.cells", int(bar_->n_cells()));
      S.set("bar.stiffness_operator", fem::to_string(bar_->stiffness_operator()));
      S.set("bar.far_end", fem::to_string(b.end_condition[1]));
      S.set("bar.c0_m_per_s", bar_->c0());
      S.set("pulse", striker_ ? "striker " + std::to_string(s_.striker_length_) + " m at " +
                                  std::to_string(s_.striker_velocity_) + " m/s; theory: " + s_.pulse_->describe()
                              : s_.pulse_->describe());
    }

    /// Each gauge's record against the model's dispersion theory and against
    /// rod theory, with one far-end reflection.
    void BarWaveRun::compare_gauges_with_theory()
    {
      const fem::BarSettings &b = s_.bar_;
      const double c0 = bar_->c0(), E = b.youngs_modulus;
      const bool reflecting = b.end_condition[1] != fem::EndCondition::dashpot;
      fem::DispersionRelation rel = fem::DispersionRelation::none;
      if (b.model == fem::BarModel::axisymmetric)
        rel = fem::DispersionRelation::pochhammer_chree;
      else if (b.model == fem::BarModel::fem2d)
        rel = fem::DispersionRelation::rayleigh_lamb_plane_stress;
      const fem::DispersionCurve curve(rel, E, b.density, b.poisson_ratio, 0.5 * b.diameter);
      const double dts = dt_ * s_.sample_every_;
      std::vector<double> source(times_.size());
      for (std::size_t i = 0; i < times_.size(); ++i)
        source[i] = -s_.pulse_->value(times_[i]) / E; // strain at x = 0
      const double reflect_sign = b.end_condition[1] == fem::EndCondition::free ? -1.0 : 1.0;

      io::Summary &S = ctx_.summary;
      S.set("theory.model", fem::to_string(rel));
      S.set("dofs", int(bar_->n_dofs()));
      S.set("dt_s", dt_);
      S.set("stable_dt_s", stable_);
      S.set("steps", std::int64_t(steps_));
      S.set("end_time_s", bar_->time());
      S.set("wall_seconds", wall_);

      for (unsigned g = 0; g < bar_->n_gauges(); ++g)
        {
          const double x = s_.gauge_x_[g];
          std::vector<double> rod(times_.size()), model;
          for (std::size_t i = 0; i < times_.size(); ++i)
            {
              rod[i] = -s_.pulse_->value(times_[i] - x / c0) / E;
              if (reflecting)
                rod[i] += reflect_sign * -s_.pulse_->value(times_[i] - (2.0 * b.length - x) / c0) / E;
            }
          if (rel == fem::DispersionRelation::none)
            model = rod;
          else
            {
              model = fem::propagate(source, dts, x, curve);
              if (reflecting)
                {
                  const auto r = fem::propagate(source, dts, 2.0 * b.length - x, curve);
                  for (std::size_t i = 0; i < model.size(); ++i)
                    model[i] += reflect_sign * r[i];
                }
            }
          const std::string &name = s_.gauge_names_[g];
          const SignalErrors em = compare(times_, strain_[g], model), e1 = compare(times_, strain_[g], rod);
          io::TimeSeries &series = ctx_.results.create_series(
            "gauge_" + name, {{"time", "s"}, {"strain", "1"}, {"stress", "Pa"}, {"velocity", "m/s"},
                              {"model_theory_strain", "1"}, {"rod_theory_strain", "1"}});
          double peak = 0.0;
          for (std::size_t i = 0; i < times_.size(); ++i)
            {
              series.append({times_[i], strain_[g][i], E * strain_[g][i], velocity_[g][i], model[i], rod[i]});
              peak = std::max(peak, std::abs(strain_[g][i]));
            }
          const std::string k = "gauge." + name + ".";
          S.set(k + "x_m", x);
          S.set(k + "lateral_m", s_.gauge_lateral_[g]);
          S.set(k + "peak_strain", peak);
          S.set(k + "peak_stress_Pa", E * peak);
          S.set(k + "rel_l2_error_vs_model_theory", em.rel_l2);
          S.set(k + "rel_l2_error_vs_1d_theory", e1.rel_l2);
          S.set(k + "peak_error_vs_model_theory", em.peak);
          S.set(k + "peak_error_vs_1d_theory", e1.peak);
          S.set(k + "arrival_time_error_s", em.arrival);
          S.set(k + "arrival_time_error_vs_1d_theory_s", e1.arrival);
        }
    }

    void BarWaveRun::report_energy()
    {
      const fem::BarEnergy e = bar_->energy();
      const double input = e.external_work;
      io::Summary &S = ctx_.summary;
      S.set("energy.input_J", input);
      S.set("energy.kinetic_J", e.kinetic);
      S.set("energy.strain_J", e.strain);
      S.set("energy.dashpot_absorbed_J", e.dashpot_absorbed);
      if (input > 0.0)
        S.set("energy.balance_error", std::abs(input - e.total() - e.dashpot_absorbed) / input);
      ctx_.results.flush();
    }
  } // namespace

  std::unique_ptr<Scene> make_bar_wave_scene() { return std::make_unique<BarWaveScene>(); }
} // namespace kolsky::scenes
