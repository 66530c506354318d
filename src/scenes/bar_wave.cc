// One bar (FE or particles), a pulse and gauges, checked against the theory
// of its model.
#include <kolsky/core/input_error.h>
#if KOLSKY_HAVE_PARTICLE_BARS
#  include <kolsky/dem/particle_bar.h>
#endif
#include <kolsky/fem/bar.h>
#include <kolsky/fem/bar_input.h>
#include <kolsky/fem/dispersion.h>
#include <kolsky/fem/pulse.h>
#include <kolsky/fem/striker.h>
#include <kolsky/scenes/bar_choice.h>
#include <kolsky/scenes/bar_wave.h>
#include <kolsky/scenes/parameter_blocks.h>
#include <kolsky/scenes/snapshots.h>
#include <kolsky/scenes/time_loop.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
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
        BarChoice::declare(prm, "Bar", defaults, {});
        fem::PulseInput::declare(prm);
        {
          auto s = prm.subsection("Gauges");
          prm.declare("Names", "A", List(Anything()), "Gauge names, comma separated.");
          prm.declare("Axial positions", "0.75", List(Double(0)), "x of each gauge from the loaded end, m.");
          prm.declare("Lateral positions", "", List(Double()),
                      "y (fem2d and particles, -d/2..d/2) or r (axisymmetric, 0..d/2) of each gauge, m; empty: "
                      "on the axis. Lab gauges sit on the surface (d/2).");
        }
        {
          auto s = prm.subsection("Run");
          prm.declare("End time", "0", Double(0),
                      "Simulated time, s; 0: until the pulse (and a far-end reflection) has passed every gauge.");
          declare_time_step(prm);
          prm.declare("Sample every", "1", Integer(1), "Record the gauges every this many steps.");
        }
        {
          auto s = prm.subsection("Fields");
          SnapshotRequest::declare(prm, "from the start of the run",
                                   "the bar's nodes or disks with their axial displacement, velocity and stress (bar)");
        }
      }

      void parse_parameters(const core::ParameterSet &prm) override
      {
        choice_ = BarChoice::parse(prm, "Bar", "bar", {});
#if KOLSKY_HAVE_PARTICLE_BARS
        if (choice_.particles)
          {
            // the common entries, for the checks and the theory below
            bar_.length = choice_.particle.length;
            bar_.diameter = choice_.particle.width;
            bar_.end_condition[1] = choice_.particle.far_end_dashpot ? fem::EndCondition::dashpot : fem::EndCondition::free;
          }
        else
#endif
          bar_ = choice_.fe;
        const fem::PulseInput pulse = fem::PulseInput::parse(prm);
        shape_ = pulse.shape;
        pulse_ = pulse.pulse;
        if (pulse.striker() && choice_.particles)
          {
            auto s = prm.subsection("Pulse");
            prm.fail("Shape", "a stress history (half-sine, trapezoid, smooth ramp or table) for a particle bar");
          }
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
            prm.require(choice_.particles ? std::abs(y) <= half
                        : bar_.model != fem::BarModel::fem1d
                          ? (y <= half + 1e-12 && y >= (bar_.model == fem::BarModel::fem2d ? -half : 0.0) - 1e-12)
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
        {
          auto s = prm.subsection("Fields");
          snapshots_.parse(prm);
        }
      }

      void run(RunContext &context) override;
      void check_before_run(RunContext &context) override;
      std::vector<std::string> series_names() const override
      {
        std::vector<std::string> names{"energy"};
        for (const auto &gauge : gauge_names_)
          names.push_back("gauge_" + gauge);
        return names;
      }

    private:
      BarChoice choice_;
      fem::BarSettings bar_; // the FE bar, or the particle bar's length, diameter and far end
      std::string shape_;
      std::shared_ptr<const fem::Pulse> pulse_;
      double striker_length_ = 0.0, striker_velocity_ = 0.0, contact_stiffness_ = 0.0;
      std::vector<std::string> gauge_names_;
      std::vector<double> gauge_x_, gauge_lateral_;
      double end_time_ = 0.0, time_step_ = 0.0;
      unsigned sample_every_ = 1;
      std::string time_step_location_;
      SnapshotRequest snapshots_;

      friend class BarWaveRun;
    };

    struct WaveBarEnergy
    {
      double kinetic = 0, strain = 0, dashpot_absorbed = 0, external_work = 0;
      double total() const { return kinetic + strain; }
    };

    /// The bar the scene runs, as the run and its theory see it: an FE bar
    /// (with its striker) or a particle bar.
    class WaveBar
    {
    public:
      virtual ~WaveBar() = default;
      virtual double stable_time_step() const = 0;
      /// core::InputError above the stable step.
      virtual void set_time_step(double dt) = 0;
      virtual void initialize() = 0;
      virtual void step() = 0;
      virtual double time() const = 0;
      virtual unsigned add_gauge(const std::string &name, double x, double lateral) = 0;
      virtual double gauge_strain(unsigned g) const = 0;
      virtual double gauge_stress(unsigned g) const = 0; ///< axial, tension positive, Pa
      virtual double gauge_velocity(unsigned g) const = 0;
      virtual WaveBarEnergy energy() const = 0;
      /// Energy put in besides the external work (a striker's kinetic energy), J.
      virtual double other_input() const { return 0.0; }
      virtual std::size_t unknowns() const = 0;
      virtual void report(io::Summary &S) const = 0;
      /// Speed and modulus of a compressive (or tensile) wave: what turns the
      /// pulse into the rod theory's strain.
      virtual double wave_speed(bool compression) const = 0;
      virtual double modulus(bool compression) const = 0;
      virtual std::string theory_name() const = 0;
      /// The bar's fields for a snapshot (fem::Bar, dem::ParticleBar field_cloud).
      virtual io::PointCloud field_cloud() const = 0;
      /// Whether the model's theory differs from rod theory.
      virtual bool dispersive() const = 0;
      /// A strain history at x = 0 carried a distance down the bar by the
      /// dispersion of the bar's model; the first `before_reflection` of it
      /// at the speeds of this wave (compressive or not), the rest after a
      /// reflection that turns it into the other kind.
      virtual std::vector<double> model_theory(const std::vector<double> &source, double dts, double distance,
                                               double before_reflection, bool compression) const = 0;
    };

    class FeWaveBar : public WaveBar
    {
    public:
      FeWaveBar(const fem::BarSettings &settings, bool striker, std::shared_ptr<const fem::Pulse> pulse,
                double striker_length, double striker_velocity, double contact_stiffness)
        : bar_(std::make_unique<fem::Bar>(settings))
        , striker_velocity_(striker_velocity)
      {
        if (striker)
          {
            fem::BarSettings ss = settings;
            ss.name = "striker";
            ss.model = fem::BarModel::fem1d;
            ss.cross_section = fem::CrossSection::strip;
            ss.thickness = bar_->area() / settings.diameter; // same area as the bar
            ss.length = striker_length;
            ss.element_size = bar_->cell_size()[0];
            ss.end_condition[0] = ss.end_condition[1] = fem::EndCondition::free;
            striker_bar_ = std::make_unique<fem::Bar>(ss);
            impact_ = std::make_unique<fem::StrikerImpact>(*striker_bar_, *bar_, striker_velocity, contact_stiffness);
          }
        else
          bar_->set_pulse(0, std::move(pulse));
        const fem::BarSettings &b = bar_->settings();
        fem::DispersionRelation rel = fem::DispersionRelation::none;
        if (b.model == fem::BarModel::axisymmetric)
          rel = fem::DispersionRelation::pochhammer_chree;
        else if (b.model == fem::BarModel::fem2d)
          rel = fem::DispersionRelation::rayleigh_lamb_plane_stress;
        curve_ = std::make_unique<fem::DispersionCurve>(rel, b.youngs_modulus, b.density, b.poisson_ratio,
                                                         0.5 * b.diameter);
      }
      double stable_time_step() const override
      {
        return impact_ ? bar_->settings().safety_factor * impact_->critical_time_step() : bar_->stable_time_step();
      }
      void set_time_step(double dt) override
      {
        if (impact_)
          impact_->set_time_step(dt);
        else
          bar_->set_time_step(dt);
      }
      void initialize() override
      {
        if (impact_)
          impact_->initialize(0.0);
        else
          bar_->initialize(0.0);
      }
      void step() override
      {
        if (impact_)
          impact_->step();
        else
          bar_->step();
      }
      double time() const override { return bar_->time(); }
      unsigned add_gauge(const std::string &name, double x, double lateral) override
      {
        return bar_->add_gauge(name, x, lateral);
      }
      double gauge_strain(unsigned g) const override { return bar_->gauge_strain(g); }
      double gauge_stress(unsigned g) const override { return bar_->settings().youngs_modulus * bar_->gauge_strain(g); }
      double gauge_velocity(unsigned g) const override { return bar_->gauge_velocity(g); }
      WaveBarEnergy energy() const override
      {
        const fem::BarEnergy e = bar_->energy();
        return {e.kinetic, e.strain, e.dashpot_absorbed, e.external_work};
      }
      double other_input() const override
      {
        return impact_ ? 0.5 * striker_bar_->total_mass() * striker_velocity_ * striker_velocity_ : 0.0;
      }
      std::size_t unknowns() const override { return bar_->n_dofs(); }
      void report(io::Summary &S) const override
      {
        const fem::BarSettings &b = bar_->settings();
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
      }
      double wave_speed(bool) const override { return bar_->c0(); }
      double modulus(bool) const override { return bar_->settings().youngs_modulus; }
      std::string theory_name() const override { return fem::to_string(curve_->relation()); }
      io::PointCloud field_cloud() const override { return bar_->field_cloud(0.0); }
      std::vector<double> model_theory(const std::vector<double> &source, double dts, double distance, double,
                                       bool) const override
      {
        return fem::propagate(source, dts, distance, *curve_);
      }
      bool dispersive() const override { return curve_->relation() != fem::DispersionRelation::none; }

    private:
      std::unique_ptr<fem::Bar> bar_, striker_bar_;
      std::unique_ptr<fem::StrikerImpact> impact_;
      std::unique_ptr<fem::DispersionCurve> curve_;
      double striker_velocity_ = 0;
    };

#if KOLSKY_HAVE_PARTICLE_BARS
    /// The paper's bar of bonded disks; its theory is the square lattice's
    /// (dem/square_lattice.h): the chain's dispersion, and different speeds
    /// and moduli in compression and in tension.
    class ParticleWaveBar : public WaveBar
    {
    public:
      ParticleWaveBar(const dem::ParticleBarSettings &settings, double gauge_radius,
                      std::shared_ptr<const fem::Pulse> pulse)
        : bar_(settings)
        , gauge_radius_(gauge_radius)
      {
        bar_.set_pulse([pulse](double t0, double t1) { return pulse->average(t0, t1); }, pulse->end_time());
      }
      double stable_time_step() const override { return bar_.stable_time_step(); }
      void set_time_step(double dt) override { bar_.set_time_step(dt); }
      void initialize() override { bar_.initialize(0.0); }
      void step() override { bar_.step(); }
      double time() const override { return bar_.time(); }
      unsigned add_gauge(const std::string &name, double x, double lateral) override
      {
        return bar_.add_gauge(name, x, lateral, gauge_radius_);
      }
      double gauge_strain(unsigned g) const override { return bar_.gauge_strain(g); }
      double gauge_stress(unsigned g) const override { return bar_.gauge_stress(g); }
      double gauge_velocity(unsigned g) const override { return bar_.gauge_velocity(g); }
      WaveBarEnergy energy() const override
      {
        const dem::ParticleBarEnergy e = bar_.energy();
        return {e.kinetic, e.strain, e.dashpot_absorbed, e.external_work};
      }
      std::size_t unknowns() const override { return 3 * bar_.particle_count(); }
      void report(io::Summary &S) const override
      {
        const dem::ParticleBarSettings &b = bar_.settings();
        S.set("bar.model", "particles");
        S.set("bar.cross_section", "strip (A = diameter x thickness)");
        S.set("bar.area_m2", bar_.area());
        S.set("bar.length_m", bar_.length());
        S.set("bar.diameter_m", b.width);
        S.set("bar.particle_radius_m", bar_.radius());
        S.set("bar.particles", bar_.particle_count());
        S.set("bar.rows", int(bar_.rows()));
        S.set("bar.columns", int(bar_.columns()));
        S.set("bar.layout_note", bar_.layout().note);
        S.set("bar.bulk_density_kg_per_m3", bar_.bulk_density());
        S.set("bar.gauge_radius_m", gauge_radius_);
        S.set("bar.far_end", b.far_end_dashpot ? "dashpot" : "free");
        S.set("bar.c0_m_per_s", wave_speed(true));
        S.set("bar.c_tension_m_per_s", wave_speed(false));
        S.set("bar.youngs_modulus_compression_Pa", modulus(true));
        S.set("bar.youngs_modulus_tension_Pa", modulus(false));
        S.set("bar.memory_bytes", bar_.bytes());
      }
      double wave_speed(bool compression) const override { return bar_.lattice().axial_wave_speed(compression); }
      double modulus(bool compression) const override
      {
        return bar_.lattice().youngs_modulus(compression, bar_.settings().thickness);
      }
      std::string theory_name() const override { return "square lattice chain"; }
      io::PointCloud field_cloud() const override { return bar_.field_cloud(0.0); }
      bool dispersive() const override { return true; }
      const std::string &layout_note() const { return bar_.layout().note; }
      std::vector<double> model_theory(const std::vector<double> &source, double dts, double distance,
                                       double before_reflection, bool compression) const override
      {
        const double first = std::min(distance, before_reflection), second = distance - first;
        // omega = 2 sqrt(k/m) sin(kappa r) inverted for kappa; the path's
        // phase is that of `first` at this wave's speed and `second` at the
        // reflected one's, as one effective phase velocity over both
        const dem::SquareLattice &l = bar_.lattice();
        auto inverse = [&](double omega, bool comp) {
          const double cut = l.axial_frequency(M_PI / (2.0 * l.radius), comp);
          return std::asin(std::min(1.0, omega / cut)) / l.radius;
        };
        auto speed = [&, compression](double f) {
          const double omega = 2.0 * M_PI * std::abs(f);
          if (omega == 0.0)
            return (first + second) / (first / wave_speed(compression) + second / wave_speed(!compression));
          const double time = first * inverse(omega, compression) / omega + second * inverse(omega, !compression) / omega;
          return (first + second) / time;
        };
        return fem::propagate(source, dts, distance, speed);
      }

    private:
      dem::ParticleBar bar_;
      double gauge_radius_;
    };
#endif

    /// One run of the scene: the bar, the gauges' records, and their
    /// comparison with the theories of the bar's model.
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
      std::unique_ptr<WaveBar> bar_;
      bool striker_ = false;
      double stable_ = 0, dt_ = 0, t_end_ = 0;
      io::TimeSeries *energy_series_ = nullptr;
      std::vector<double> times_;
      std::vector<std::vector<double>> strain_, stress_, velocity_;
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

    /// The bar and its step, as the run makes them.
    void BarWaveScene::check_before_run(RunContext &context)
    {
      BarWaveRun run(*this, context);
      run.build();
      run.choose_time_step();
    }

    void BarWaveRun::build()
    {
      striker_ = s_.shape_ == "striker";
#if KOLSKY_HAVE_PARTICLE_BARS
      if (s_.choice_.particles)
        {
          dem::ParticleBarSettings p = s_.choice_.particle;
          p.threads = ctx_.threads;
          auto particles = std::make_unique<ParticleWaveBar>(p, s_.choice_.gauge_radius, s_.pulse_);
          if (!particles->layout_note().empty())
            std::cerr << "kolsky: note: " << particles->layout_note() << std::endl;
          bar_ = std::move(particles);
        }
      else
#endif
        bar_ = std::make_unique<FeWaveBar>(s_.bar_, striker_, s_.pulse_, s_.striker_length_, s_.striker_velocity_,
                                           s_.contact_stiffness_);
      for (std::size_t g = 0; g < s_.gauge_names_.size(); ++g)
        bar_->add_gauge(s_.gauge_names_[g], s_.gauge_x_[g], s_.gauge_lateral_[g]);
    }

    /// The step, and the end: until the pulse (and a far-end reflection) has
    /// passed every gauge, unless an end time is set.
    void BarWaveRun::choose_time_step()
    {
      stable_ = bar_->stable_time_step();
      dt_ = s_.time_step_ > 0.0 ? s_.time_step_ : stable_;
      try
        {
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
      const double c = std::min(bar_->wave_speed(true), bar_->wave_speed(false));
      t_end_ = s_.end_time_ > 0.0
                 ? s_.end_time_
                 : t_pulse + (reflecting ? 2.0 * length - std::min(x_max, length) : x_max) / c + 0.25 * t_pulse + 20e-6;
      bar_->initialize();
    }

    void BarWaveRun::propagate()
    {
      const unsigned ng = unsigned(s_.gauge_names_.size());
      times_ = {0.0};
      strain_.resize(ng);
      stress_.resize(ng);
      velocity_.resize(ng);
      for (unsigned g = 0; g < ng; ++g)
        {
          strain_[g].push_back(bar_->gauge_strain(g));
          stress_[g].push_back(bar_->gauge_stress(g));
          velocity_[g].push_back(bar_->gauge_velocity(g));
        }
      energy_series_ = &ctx_.results.create_series(
        "energy", {{"time", "s"}, {"kinetic", "J"}, {"strain", "J"}, {"dashpot_absorbed", "J"},
                   {"external_work", "J"}});
      n_steps_ = (unsigned long)std::ceil(t_end_ / dt_ - 1e-9);
      Snapshots snapshots(s_.snapshots_, ctx_.output_folder);
      snapshots.add_series("bar",
                           [this](const std::string &path, double t) { io::write_vtu(path, bar_->field_cloud(), t); });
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
                        },
                        [&snapshots](double t) { snapshots.sample(t); }};
      loop.run(phase);
      ctx_.summary.set("fields.snapshots", std::size_t(snapshots.taken()));
      wall_ = std::chrono::duration<double>(clock_type::now() - wall_start_).count();
    }

    double BarWaveRun::step()
    {
      bar_->step();
      ++steps_;
      return bar_->time();
    }

    void BarWaveRun::record_gauges()
    {
      times_.push_back(bar_->time());
      for (unsigned g = 0; g < strain_.size(); ++g)
        {
          strain_[g].push_back(bar_->gauge_strain(g));
          stress_[g].push_back(bar_->gauge_stress(g));
          velocity_[g].push_back(bar_->gauge_velocity(g));
        }
    }

    /// The energy series, and a stop when the bar's energy grows beyond ten
    /// times the work put in (an unstable step) and beyond 1 nJ, the DEM's
    /// floor too: a load of round-off size (a pulse table that starts with an
    /// earlier run's noise of either sign) stores energy its discrete work
    /// does not match, and an unstable step passes any floor within a few
    /// steps.
    void BarWaveRun::guard_energy(double t)
    {
      constexpr double energy_floor_J = 1e-9;
      const WaveBarEnergy e = bar_->energy();
      energy_series_->append({t, e.kinetic, e.strain, e.dashpot_absorbed, e.external_work});
      input_peak_ = std::max(input_peak_, e.external_work + bar_->other_input());
      if (!std::isfinite(e.total()) || (e.total() > 10.0 * input_peak_ && e.total() > energy_floor_J))
        throw core::RunAborted("bar_wave: the energy of the bar grew to " + core::message_number(e.total()) +
                               " J at t = " + core::message_number(t) +
                               " s, beyond ten times the work put in; the step is unstable");
      ctx_.results.flush_if_due();
    }

    void BarWaveRun::report_bar() const
    {
      io::Summary &S = ctx_.summary;
      bar_->report(S);
      S.set("pulse", striker_ ? "striker " + std::to_string(s_.striker_length_) + " m at " +
                                  std::to_string(s_.striker_velocity_) + " m/s; theory: " + s_.pulse_->describe()
                              : s_.pulse_->describe());
    }

    /// Each gauge's record against the model's dispersion theory and against
    /// rod theory, with one far-end reflection. A compressive pulse reflects
    /// from a free end as a tensile one, which a particle bar carries at its
    /// own speed and modulus.
    void BarWaveRun::compare_gauges_with_theory()
    {
      const fem::BarSettings &b = s_.bar_;
      const bool reflecting = b.end_condition[1] != fem::EndCondition::dashpot;
      const bool compression = s_.pulse_->integral(s_.pulse_->end_time()) >= 0.0;
      const double reflect_sign = b.end_condition[1] == fem::EndCondition::free ? -1.0 : 1.0;
      const bool reflected_compression = reflect_sign > 0 ? compression : !compression;
      const double c_in = bar_->wave_speed(compression), E_in = bar_->modulus(compression);
      const double c_back = bar_->wave_speed(reflected_compression), E_back = bar_->modulus(reflected_compression);
      const double dts = dt_ * s_.sample_every_;
      std::vector<double> source(times_.size()), source_back(times_.size());
      for (std::size_t i = 0; i < times_.size(); ++i)
        {
          source[i] = -s_.pulse_->value(times_[i]) / E_in; // strain at x = 0
          source_back[i] = -s_.pulse_->value(times_[i]) / E_back;
        }
      const bool dispersive = bar_->dispersive();

      io::Summary &S = ctx_.summary;
      S.set("theory.model", bar_->theory_name());
      S.set("dofs", bar_->unknowns());
      S.set("dt_s", dt_);
      S.set("stable_dt_s", stable_);
      S.set("steps", std::int64_t(steps_));
      S.set("end_time_s", bar_->time());
      S.set("wall_seconds", wall_);

      for (unsigned g = 0; g < strain_.size(); ++g)
        {
          const double x = s_.gauge_x_[g];
          std::vector<double> rod(times_.size()), model;
          for (std::size_t i = 0; i < times_.size(); ++i)
            {
              rod[i] = -s_.pulse_->value(times_[i] - x / c_in) / E_in;
              // one path at one speed unless the reflection changes it
              const double delay = c_in == c_back ? (2.0 * b.length - x) / c_in : b.length / c_in + (b.length - x) / c_back;
              if (reflecting)
                rod[i] += reflect_sign * -s_.pulse_->value(times_[i] - delay) / E_back;
            }
          if (!dispersive)
            model = rod;
          else
            {
              model = bar_->model_theory(source, dts, x, x, compression);
              if (reflecting)
                {
                  const auto r = bar_->model_theory(source_back, dts, 2.0 * b.length - x, b.length, compression);
                  for (std::size_t i = 0; i < model.size(); ++i)
                    model[i] += reflect_sign * r[i];
                }
            }
          const std::string &name = s_.gauge_names_[g];
          const SignalErrors em = compare(times_, strain_[g], model), e1 = compare(times_, strain_[g], rod);
          io::TimeSeries &series = ctx_.results.create_series(
            "gauge_" + name, {{"time", "s"}, {"strain", "1"}, {"stress", "Pa"}, {"velocity", "m/s"},
                              {"model_theory_strain", "1"}, {"rod_theory_strain", "1"}});
          double peak = 0.0, peak_stress = 0.0;
          for (std::size_t i = 0; i < times_.size(); ++i)
            {
              series.append({times_[i], strain_[g][i], stress_[g][i], velocity_[g][i], model[i], rod[i]});
              peak = std::max(peak, std::abs(strain_[g][i]));
              peak_stress = std::max(peak_stress, std::abs(stress_[g][i]));
            }
          const std::string k = "gauge." + name + ".";
          S.set(k + "x_m", x);
          S.set(k + "lateral_m", s_.gauge_lateral_[g]);
          S.set(k + "peak_strain", peak);
          S.set(k + "peak_stress_Pa", peak_stress);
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
      const WaveBarEnergy e = bar_->energy();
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
