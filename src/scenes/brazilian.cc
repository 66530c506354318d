// The static platen tests of the grain-based rock, with no bars: the
// Brazilian test of the disc (the paper's 13.3 MPa) and the uniaxial
// compression of a block (its E = 42.3 GPa, nu = 0.21 and 129.6 MPa), the
// calibration counterparts of the SHPB scene.
#include <kolsky/analysis/equilibrium.h>
#include <kolsky/core/binary_record.h>
#include <kolsky/core/input_error.h>
#include <kolsky/dem/measurement.h>
#include <kolsky/scenes/brazilian.h>
#include <kolsky/scenes/dem_guards.h>
#include <kolsky/scenes/disc_specimen.h>
#include <kolsky/scenes/paper.h>
#include <kolsky/scenes/parameter_blocks.h>
#include <kolsky/scenes/particle_snapshots.h>
#include <kolsky/scenes/restart.h>
#include <kolsky/scenes/time_loop.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <numeric>
#include <type_traits>

namespace kolsky::scenes
{
  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::List;
    using clock_type = std::chrono::steady_clock;

    /// A block's gauges under the uniform uniaxial stress P / (H t): {p, q} =
    /// {0, 1} where Saint-Venant lets the stress be uniform, at least H/2 from
    /// each platen (their friction holds the ends).
    GaugeStressState block_gauge_stress(const std::vector<double> &gauge_x, double gauge_radius, double length,
                                        double breadth, double thickness)
    {
      GaugeStressState state;
      state.solution = "uniform uniaxial stress P / (H t), at least H/2 from the platens";
      state.stress_per_force_sum = 1 / (2 * breadth * thickness);
      for (const double x : gauge_x)
        if (std::abs(x) + gauge_radius <= 0.5 * (length - breadth) && gauge_radius < 0.5 * breadth)
          state.ratios.push_back(std::array<double, 2>{{0.0, 1.0}});
        else
          state.ratios.push_back(std::nullopt);
      return state;
    }

    /// The block's modulus from the platens' closure, a second measure beside
    /// the gauges': the slope of the stress against closure / length over the
    /// window (with an intercept for the seating of the rough ends). The
    /// closure includes the compliance of the particle-platen contacts and of
    /// the end zones, so this reads below the gauge's E.
    void report_platen_modulus(io::Summary &S, const std::vector<std::size_t> &window,
                               const std::vector<double> &time, const std::vector<double> &force_a,
                               const std::vector<double> &force_b, double closing_speed, double length,
                               double stress_per_force_sum)
    {
      if (window.size() < 5)
        {
          S.set("specimen.platen_modulus", "not measured: fewer than five samples in the fitting window");
          return;
        }
      double n = 0, se = 0, ss = 0, see = 0, ses = 0;
      for (const std::size_t i : window)
        {
          const double strain = closing_speed * time[i] / length;
          const double stress = (force_a[i] + force_b[i]) * stress_per_force_sum;
          n += 1, se += strain, ss += stress, see += strain * strain, ses += strain * stress;
        }
      S.set("specimen.platen_modulus_Pa", (n * ses - se * ss) / (n * see - se * se));
    }

    enum class PlatenTest
    {
      brazilian, ///< a disc loaded across its diameter
      uniaxial   ///< a rectangular block loaded along x
    };

    /// What the parameter file sets.
    struct PlatenTestSettings
    {
      grains::SpecimenSource source;
      grains::SpecimenRecipe recipe;
      Platens platens;
      Integration integration;
      double max_time = 5e-3, post_peak = 0.8, post_peak_travel = 2e-3;
      SpecimenGaugePlaces gauges;
      double sample_interval = 2e-6, equilibrium_tolerance = 0.05;
      CrackPatternSettings crack_pattern;
      double checkpoint_interval = 0;
      std::string restart;
      RestartIdentity identity;
      std::shared_ptr<const core::Checkpoint> restart_checkpoint; // read and checked at parse time
      std::string restart_entry; // "FILE:LINE: Checkpoints/Restart from = '...'" for later refusals
      SnapshotRequest snapshots;
    };

    class PlatenTestScene : public Scene
    {
    public:
      explicit PlatenTestScene(PlatenTest test)
        : test_(test)
      {}

      void declare_parameters(core::ParameterSet &prm) const override;
      void parse_parameters(const core::ParameterSet &prm) override;
      void run(RunContext &ctx) override;
      void check_before_run(RunContext &ctx) override;
      std::vector<std::string> series_names() const override
      {
        return {test_ == PlatenTest::uniaxial ? "uniaxial_compression" : "brazilian"};
      }

    private:
      PlatenTest test_;
      PlatenTestSettings s_;
    };

    void PlatenTestScene::declare_parameters(core::ParameterSet &prm) const
    {
      grains::SpecimenSource::declare(prm, "build|file", "");
      grains::SpecimenRecipe::declare(prm);
      Platens::declare(prm);
      {
        auto s = prm.subsection("Integration");
        Integration::declare(prm, {"", "0.7",
                                   "PFC local damping alpha: quasi-static loading (PFC's customary 0.7); its work "
                                   "is accounted in the energy balance.",
                                   true});
        prm.declare("Maximum time", "5e-3", Double(0),
                    "The run stops here if the specimen has not failed, s (the summary says so: disc_failed, or "
                    "specimen_failed for a block, = false).");
        prm.declare("Post-peak fraction", "0.8", Double(0, 1),
                    "The specimen has failed, and the run ends, when bonds have broken, the platens have closed by "
                    "'Post-peak travel' since the peak force without passing it, and the force is below this "
                    "fraction of the peak. A split plain disc keeps some load on its wedged halves.");
        prm.declare("Post-peak travel", "2e-3", Double(0),
                    "That closing beyond the peak, as a fraction of D (of the block's length along x). A rim "
                    "particle crushed out from under a platen drops the force until the platen, closing at its "
                    "speed, meets the rim beside it, up to (d/2)^2 / D further for particles of diameter d, and "
                    "the force then climbs past its earlier peak: that was not the disc's failure.");
      }
      {
        auto s = prm.subsection("Gauges");
        SpecimenGaugePlaces::declare(prm);
        prm.declare("Sample interval", "2e-6", Double(0),
                    "Interval of the time series (platen forces, energies, cracks, gauges), s.");
        prm.declare("Equilibrium tolerance", "0.05", Double(0),
                    "The elastic fit uses samples where the platen forces agree, |eta| = |2 (P1 - P2) / (P1 + "
                    "P2)| within this.");
      }
      CrackPatternSettings::declare(prm);
      {
        auto s = prm.subsection("Checkpoints");
        prm.declare("Interval", "0", Double(0),
                    "Simulated time between checkpoints (dem_checkpoint.bin in the results folder), s; 0 = none.");
        prm.declare("Restart from", "", Anything(),
                    "A checkpoint (from 'Interval') to continue from: one of this scene with the same parameters "
                    "(but for Output, Threads, these two entries and the maximum time), checked with its header "
                    "and checksum before the run starts. The specimen is built again, then takes the saved state.");
      }
      {
        auto s = prm.subsection("Fields");
        SnapshotRequest::declare(prm, "from the start of the loading", "the particles and the cracks so far");
      }
    }

    void PlatenTestScene::parse_parameters(const core::ParameterSet &prm)
    {
      s_.identity = RestartIdentity(test_ == PlatenTest::uniaxial ? "uniaxial_compression" : "brazilian", prm,
                                    {"Checkpoints/Interval", "Checkpoints/Restart from", "Integration/Maximum time"});
      bool built = true;
      {
        auto s = prm.subsection("Specimen source");
        built = prm.get("Source") == "build";
      }
      if (built)
        {
          auto s = prm.subsection("Specimen");
          if (test_ == PlatenTest::uniaxial)
            prm.require(prm.get("Shape") == "rectangle", "Shape",
                        "expected Shape = rectangle: the uniaxial_compression scene loads a block along x "
                        "(Width its length, Height its breadth); a disc's test is Scene = brazilian");
          else
            prm.require(prm.get("Shape") == "disc", "Shape",
                        "expected Shape = disc: the brazilian scene loads a disc across its diameter; a block's "
                        "test is Scene = uniaxial_compression");
        }
      s_.source.parse(prm, s_.recipe);
      s_.platens.parse(prm);
      {
        auto s = prm.subsection("Integration");
        s_.integration.parse(prm);
        s_.max_time = prm.get_positive("Maximum time");
        s_.post_peak = prm.get_positive("Post-peak fraction");
        s_.post_peak_travel = prm.get_double("Post-peak travel");
      }
      {
        auto s = prm.subsection("Gauges");
        s_.gauges.parse(prm);
        s_.sample_interval = prm.get_positive("Sample interval");
        s_.equilibrium_tolerance = prm.get_positive("Equilibrium tolerance");
      }
      s_.crack_pattern.parse(prm);
      {
        auto s = prm.subsection("Checkpoints");
        s_.checkpoint_interval = prm.get_double("Interval");
        s_.restart = prm.get("Restart from").empty() ? "" : prm.get_input_file("Restart from");
        s_.restart_checkpoint.reset();
        if (!s_.restart.empty())
          {
            s_.restart_checkpoint = std::make_shared<core::Checkpoint>(s_.identity.read(prm, "Restart from", s_.restart));
            s_.restart_entry = prm.location("Restart from") + ": " + prm.qualified("Restart from") + " = '" +
                               prm.get("Restart from") + "'";
            for (const auto &file :
                 Snapshots::files_of(*s_.restart_checkpoint, std::filesystem::path(s_.restart).parent_path()))
              prm.keep_input_file(file);
          }
      }
      {
        auto s = prm.subsection("Fields");
        s_.snapshots.parse(prm);
      }
    }

    /// One run of a platen test: the parts it builds and the records it
    /// keeps, filled in by the named steps that PlatenTestScene::run calls.
    class PlatenTestRun
    {
    public:
      PlatenTestRun(PlatenTest test, PlatenTestSettings &settings, RunContext &ctx)
        : s_(settings)
        , ctx_(ctx)
        , S(ctx.summary)
        , uniaxial_(test == PlatenTest::uniaxial)
        , scene_(uniaxial_ ? "uniaxial_compression" : "brazilian")
        , snapshots_(settings.snapshots, ctx.output_folder)
      {}

      void build_specimen();
      void place_platens_and_gauges();
      void choose_time_step();
      void restore(const core::Checkpoint &checkpoint);
      void open_series();
      void load();
      void report_strength();
      void report_cracks();
      void report_elasticity();
      void report();

    private:
      std::size_t add_platen(double x, double direction, const std::string &name);
      double step();
      void record(double t);
      void report_time_step();
      void save_checkpoint() const;
      // The scene's own state: what it measured and kept so far, its clocks.
      template <class IO, class R>
      static void scene_state(IO &io, R &run);

      PlatenTestSettings &s_;
      RunContext &ctx_;
      io::Summary &S;
      const bool uniaxial_;
      const std::string scene_;
      Snapshots snapshots_;

      clock_type::time_point build_start_, analysis_start_;
      double build_seconds_ = 0, loop_seconds_ = 0;

      grains::DiscSpecimen disc_;
      dem::Model *model_ = nullptr;
      double length_ = 0;
      GaugeStressState gauge_state_;
      double post_peak_closing_ = 0;
      std::size_t left_ = 0, right_ = 0;
      std::vector<dem::StrainGauge> gauges_;
      double dt_ = 0, stable_ = 0;
      std::string limiter_;
      Domain domain_; // the escape guard's, from the specimen as built
      std::unique_ptr<RunGuard> guard_;
      RunGuard::State guard_state_; // in the checkpoint
      io::TimeSeries *series_ = nullptr;
      double next_sample_ = 0, next_checkpoint_ = 0; // the clocks of the series rows and the checkpoints

      // the state after the last step
      double f_left_ = 0, f_right_ = 0, sigma_ = 0;
      bool failed_ = false;
      // samples kept for the analysis after the run
      std::vector<double> time_, force_left_, force_right_, kinetic_share_;
      std::vector<std::vector<double>> eps_xx_, eps_yy_;
      double peak_ = 0, peak_time_ = 0, peak_left_ = 0, peak_right_ = 0;
      std::size_t shear_ = 0, cracks_seen_ = 0;
      CrackReport cracks_;
      analysis::DiscElasticity fit_;
    };

    /// The specimen, its platens and its step, as the run makes them.
    void PlatenTestScene::check_before_run(RunContext &ctx)
    {
      PlatenTestRun run(test_, s_, ctx);
      run.build_specimen();
      run.place_platens_and_gauges();
      if (!s_.restart_checkpoint)
        run.choose_time_step();
    }

    void PlatenTestScene::run(RunContext &ctx)
    {
      PlatenTestRun run(test_, s_, ctx);
      run.build_specimen();
      run.place_platens_and_gauges();
      if (s_.restart_checkpoint)
        run.restore(*s_.restart_checkpoint);
      else
        run.choose_time_step();
      run.open_series();
      run.load();
      run.report_strength();
      run.report_cracks();
      run.report_elasticity();
      run.report();
    }

    void PlatenTestRun::build_specimen()
    {
      build_start_ = clock_type::now();
      dem::ModelOptions options;
      options.threads = ctx_.threads;
      options.local_damping = s_.integration.local_damping;
      options.loading_axis = 0.0; // platens load along x, as the SHPB's bars do
      disc_ = grains::make_disc_specimen(specimen_context(ctx_), s_.source, s_.recipe, options);
      if (disc_.rectangle != uniaxial_)
        throw core::InputError(s_.source.file + ": the specimen file holds a " +
                               (disc_.rectangle ? "rectangular block" : "disc") + "; the " + scene_ +
                               " scene loads a " + (uniaxial_ ? "block" : "disc"));
      model_ = disc_.model.get();
      domain_ = escape_domain(*model_, s_.integration.escape_margin);
      add_dem_series(snapshots_, *model_, 0.0);
      const double thickness = model_->thickness(), diameter = disc_.diameter;
      length_ = disc_.x_max - disc_.x_min;
      const double breadth = disc_.y_max - disc_.y_min;
      // The reported stress, 2 P / (pi D t) across the disc and P / (H t) along
      // the block, is the one the gauges' static solution is written in.
      gauge_state_ =
        uniaxial_ ? block_gauge_stress(s_.gauges.positions, s_.gauges.radius, length_, breadth, thickness)
                  : disc_gauge_stress(s_.gauges.positions, s_.gauges.radius, diameter, thickness,
                                      s_.source.flattening_deg);
      post_peak_closing_ = s_.post_peak_travel * (uniaxial_ ? length_ : diameter);
    }

    std::size_t PlatenTestRun::add_platen(double x, double direction, const std::string &name)
    {
      dem::WallSpec w;
      const double half_length = 0.6 * (disc_.y_max - disc_.y_min);
      w.a = {x, disc_.centre().y - half_length};
      w.b = {x, disc_.centre().y + half_length};
      w.modulus = s_.platens.modulus;
      w.stiffness_ratio = s_.platens.stiffness_ratio;
      w.friction = s_.platens.friction;
      w.name = name;
      const std::size_t id = model_->add_wall(w);
      model_->set_wall_velocity(id, {direction * s_.platens.velocity, 0.0});
      return id;
    }

    void PlatenTestRun::place_platens_and_gauges()
    {
      // The platens touch the outermost particles with no overlap.
      left_ = add_platen(disc_.x_min, +1, "left platen");
      right_ = add_platen(disc_.x_max, -1, "right platen");
      for (const double x : s_.gauges.positions)
        gauges_.emplace_back(*model_, dem::Vec2{disc_.centre().x + x, disc_.centre().y}, s_.gauges.radius);
    }

    void PlatenTestRun::choose_time_step()
    {
      dem::Model &model = *model_;
      stable_ = model.stable_time_step();
      dt_ = stable_;
      if (s_.integration.time_step > 0)
        {
          check_dem_time_step(model, s_.integration.time_step, s_.integration.time_step_setting);
          dt_ = s_.integration.time_step;
        }
      check_wall_travel(s_.platens.velocity_setting, "each platen", s_.platens.velocity, dt_, smallest_radius(model));
      model.compute_forces();
      model.reset_energy_account();
      limiter_ = model.stable_time_step_limiter();
      report_time_step();
    }

    /// Continues the run the checkpoint holds on the specimen built again:
    /// the DEM state, the time step in use and the samples kept for the
    /// analysis after the run.
    void PlatenTestRun::restore(const core::Checkpoint &checkpoint)
    {
      core::BinaryReader r = restore_dem_state(checkpoint, *model_, s_.restart_entry, "this specimen");
      scene_state(r, *this);
      r.expect_end();
      snapshots_.restore(checkpoint, std::filesystem::path(s_.restart).parent_path());
      report_time_step();
      S.set("restart.from", s_.restart);
      S.set("restart.time_s", model_->time());
    }

    template <class IO, class R>
    void PlatenTestRun::scene_state(IO &io, R &run)
    {
      io.pod(run.dt_), io.pod(run.stable_), io.str(run.limiter_);
      io.pod(run.f_left_), io.pod(run.f_right_), io.pod(run.sigma_), io.pod(run.failed_);
      io.vec(run.time_), io.vec(run.force_left_), io.vec(run.force_right_), io.vec(run.kinetic_share_);
      std::uint64_t gauges = run.eps_xx_.size();
      io.pod(gauges);
      if constexpr (!std::is_const_v<R>)
        run.eps_xx_.resize(gauges), run.eps_yy_.resize(gauges);
      for (std::uint64_t g = 0; g < gauges; ++g)
        io.vec(run.eps_xx_[g]), io.vec(run.eps_yy_[g]);
      io.pod(run.peak_), io.pod(run.peak_time_), io.pod(run.peak_left_), io.pod(run.peak_right_);
      io.pod(run.shear_), io.pod(run.cracks_seen_);
      io.pod(run.next_sample_), io.pod(run.next_checkpoint_);
      io.pod(run.guard_state_);
    }

    void PlatenTestRun::save_checkpoint() const
    {
      core::Checkpoint c = s_.identity.new_checkpoint(model_->checkpoint_header(scene_));
      c.add("dem", model_->checkpoint_state());
      core::BinaryWriter w;
      scene_state(w, *this);
      c.add("scene", w.bytes());
      snapshots_.save(c);
      core::write_checkpoint((ctx_.output_folder / "dem_checkpoint.bin").string(), c);
    }

    void PlatenTestRun::report_time_step()
    {
      const dem::Model &model = *model_;
      build_seconds_ = std::chrono::duration<double>(clock_type::now() - build_start_).count();
      const double damping = s_.integration.local_damping;
      S.set("platens.velocity_m_per_s", s_.platens.velocity);
      S.set("platens.friction", s_.platens.friction);
      S.set("integration.local_damping", damping);
      // the step the run started with (a restart continues at the one in use)
      S.set("time_step.s", guard_state_.started ? guard_state_.step_at_start : dt_);
      S.set("time_step.stable_s", stable_);
      S.set("time_step.limited_by", limiter_);
      std::cout << scene_ << ": " << model.particles().size() << " particles in " << disc_.grains
                << " grains; step " << dt_ << " s; platens at " << s_.platens.velocity
                << " m/s each, local damping " << damping << std::endl;
    }

    void PlatenTestRun::open_series()
    {
      std::vector<io::TimeSeries::Column> columns{{"time", "s"},
                                                  {"platen_displacement", "m"},
                                                  {"force_left", "N"},
                                                  {"force_right", "N"},
                                                  {uniaxial_ ? "compressive_stress" : "tensile_stress", "Pa"},
                                                  {"kinetic", "J"},
                                                  {"strain", "J"},
                                                  {"slip_work", "J"},
                                                  {"damping_work", "J"},
                                                  {"broken_bond_energy", "J"},
                                                  {"input_work", "J"},
                                                  {"energy_residual", "J"},
                                                  {"cracks_tension", "1"},
                                                  {"cracks_shear", "1"}};
      for (std::size_t g = 0; g < gauges_.size(); ++g)
        {
          columns.push_back({"SG" + std::to_string(g + 1) + "_eps_xx", "1"});
          columns.push_back({"SG" + std::to_string(g + 1) + "_eps_yy", "1"});
        }
      series_ = &ctx_.results.create_series(scene_, columns);
      eps_xx_.resize(gauges_.size());
      eps_yy_.resize(gauges_.size());
    }

    /// The platens close until the specimen fails (past its peak by the
    /// post-peak travel and below the post-peak fraction, with bonds broken)
    /// or the maximum time; a row of the series at every sample interval and
    /// at failure, a checkpoint every checkpoint interval, both on clocks a
    /// restarted run takes over.
    void PlatenTestRun::load()
    {
      const auto loop_start = clock_type::now();
      TimeLoop loop(ctx_, scene_, s_.max_time, model_->time());
      Phase closing;
      closing.name = "platens closing";
      closing.goes_on = [this](double t) { return !failed_ && t < s_.max_time; };
      closing.step = [this] { return step(); };
      dem::Model &model = *model_;
      guard_ = std::make_unique<RunGuard>(
        model, s_.integration, domain_, dt_, guard_state_,
        RunGuard::StepSource{[&model] { return model.stable_time_step(); },
                             [&model] { return model.stable_time_step_limiter(); }, !(s_.integration.time_step > 0),
                             "the DEM step", "lower Integration/Time step, or set it to 0 (the stable step, "
                                             "followed down as it falls)"});
      closing.samplers = {[this](double t) { (*guard_)(t); },
                          [this](double t) {
                            if (t >= next_sample_ || failed_)
                              {
                                next_sample_ += s_.sample_interval;
                                record(t);
                              }
                          },
                          [this](double t) { snapshots_.sample(t); }};
      if (s_.checkpoint_interval > 0)
        {
          if (!s_.restart_checkpoint)
            next_checkpoint_ = model_->time() + s_.checkpoint_interval;
          closing.samplers.push_back([this](double t) {
            if (t >= next_checkpoint_ && !failed_)
              {
                next_checkpoint_ += s_.checkpoint_interval;
                save_checkpoint();
              }
          });
        }
      // the cracks so far, beside the flushed series, and the guards' counts
      closing.on_abort = [this] {
        model_->write_cracks(ctx_.results);
        guard_->report(S);
      };
      loop.run(closing);
      guard_->report(S);
      loop_seconds_ = std::chrono::duration<double>(clock_type::now() - loop_start).count();
      analysis_start_ = clock_type::now();
      S.set(uniaxial_ ? "specimen_failed" : "disc_failed", failed_);
      S.set("time.end_s", model_->time());
    }

    double PlatenTestRun::step()
    {
      dem::Model &model = *model_;
      model.step(dt_);
      f_left_ = -model.wall_force(left_).x, f_right_ = model.wall_force(right_).x;
      sigma_ = (f_left_ + f_right_) * gauge_state_.stress_per_force_sum;
      if (sigma_ > peak_)
        peak_ = sigma_, peak_time_ = model.time(), peak_left_ = f_left_, peak_right_ = f_right_;
      failed_ = !model.cracks().empty() && sigma_ < s_.post_peak * peak_ &&
                2 * s_.platens.velocity * (model.time() - peak_time_) >= post_peak_closing_;
      return model.time();
    }

    void PlatenTestRun::record(double t)
    {
      dem::Model &model = *model_;
      const auto e = model.energies();
      const double residual = e.residual();
      check_dem_state(e, std::isfinite(sigma_), s_.integration.energy_growth_limit, t);
      const auto &cracks = model.cracks();
      for (; cracks_seen_ < cracks.size(); ++cracks_seen_)
        shear_ += cracks[cracks_seen_].shear;
      const double kinetic = e.kinetic_translational + e.kinetic_rotational;
      std::vector<double> row{t,
                              2 * s_.platens.velocity * t,
                              f_left_,
                              f_right_,
                              sigma_,
                              kinetic,
                              e.strain_linear + e.strain_bond,
                              e.slip_work,
                              e.local_damping_work + e.viscous_damping_work,
                              e.broken_bond_energy,
                              e.input_work(),
                              residual,
                              double(cracks.size() - shear_),
                              double(shear_)};
      time_.push_back(t);
      force_left_.push_back(f_left_);
      force_right_.push_back(f_right_);
      kinetic_share_.push_back(e.input_work() > 0 ? kinetic / e.input_work() : 0.0);
      for (std::size_t g = 0; g < gauges_.size(); ++g)
        {
          const auto eps = gauges_[g].strain(model);
          eps_xx_[g].push_back(eps[0]);
          eps_yy_[g].push_back(eps[1]);
          row.push_back(eps[0]);
          row.push_back(eps[1]);
        }
      series_->append(row);
      ctx_.results.flush_if_due();
    }

    /// The strength and how static the loading was.
    void PlatenTestRun::report_strength()
    {
      S.set(uniaxial_ ? "uniaxial_compressive_strength_Pa" : "static_tensile_strength_Pa", peak_);
      S.set("time_of_peak_s", peak_time_);
      S.set("peak_force_N", 0.5 * (peak_left_ + peak_right_));
      S.set("platen_displacement_at_peak_m", 2 * s_.platens.velocity * peak_time_);
      S.set("quasi_static.equilibrium_factor_at_peak",
            peak_ > 0 ? 2 * (peak_left_ - peak_right_) / (peak_left_ + peak_right_) : std::nan(""));
      // the kinetic share of the input work at the sample nearest the peak
      std::size_t at = 0;
      for (std::size_t i = 0; i < time_.size(); ++i)
        if (std::abs(time_[i] - peak_time_) < std::abs(time_[at] - peak_time_))
          at = i;
      S.set("quasi_static.kinetic_share_of_input_work_at_peak", time_.empty() ? std::nan("") : kinetic_share_[at]);
    }

    void PlatenTestRun::report_cracks()
    {
      cracks_ = report_cracks_and_fragments(ctx_, *model_, disc_, s_.crack_pattern, 0.0, model_->time(),
                                            s_.sample_interval);
      // The paper's static pattern: tensile cracks within 30 degrees of the axis.
      const auto &hist = cracks_.tension_orientation_histogram;
      const double tension = std::accumulate(hist.begin(), hist.end(), 0.0);
      const double near_axis = hist[0] + hist[1] + hist[2] + hist[15] + hist[16] + hist[17];
      S.set("cracks.tension_within_30deg_of_axis_share", tension > 0 ? near_axis / tension : std::nan(""));
    }

    /// E and nu from each gauge. The disc: the loading before the splitting
    /// crack starts and before the peak, above 10 % of the peak. The block:
    /// from 10 % to 50 % of the peak, where rock's E is customarily taken
    /// (its cracks start earlier than a disc's split). Both where the platen
    /// forces agree.
    void PlatenTestRun::report_elasticity()
    {
      analysis::EquilibriumLimits limits;
      limits.tolerance = s_.equilibrium_tolerance;
      limits.until = uniaxial_ ? peak_time_ : std::min(peak_time_, cracks_.splitting_initiation_time);
      limits.scale = gauge_state_.stress_per_force_sum;
      limits.low = 0.1 * peak_;
      limits.high = uniaxial_ ? 0.5 * peak_ : peak_;
      const auto window = analysis::equilibrium_samples(time_, force_left_, force_right_, limits);
      fit_ = report_gauge_elasticity(S, gauge_state_, window, force_left_, force_right_, eps_xx_, eps_yy_);
      if (uniaxial_)
        report_platen_modulus(S, window, time_, force_left_, force_right_, 2 * s_.platens.velocity, length_,
                              gauge_state_.stress_per_force_sum);
      report_energies(S, model_->energies());
    }

    /// The paper's static figures beside the run (doc/model.md 5), the wall
    /// times, and the console lines.
    void PlatenTestRun::report()
    {
      namespace paper_static = paper::static_tests;
      const double paper_strength =
        uniaxial_ ? paper_static::uniaxial_compressive_strength : paper_static::tensile_strength;
      S.set(uniaxial_ ? "paper_static.uniaxial_compressive_strength_Pa" : "paper_static.tensile_strength_Pa",
            paper_strength);
      S.set("paper_static.elastic_modulus_Pa", paper_static::elastic_modulus);
      S.set("paper_static.poisson_ratio", paper_static::poisson_ratio);
      S.set("paper_static.ig_tension_share", paper_static::ig_tension_share);
      S.set("paper_static.tg_tension_share", paper_static::tg_tension_share);
      S.set("paper_static.d50_m3", paper_static::d50);
      S.set("fields.snapshots", std::size_t(snapshots_.taken()));
      S.set("wall_time_s.specimen_build", build_seconds_);
      S.set("wall_time_s.dem", loop_seconds_);
      S.set("wall_time_s.analysis", std::chrono::duration<double>(clock_type::now() - analysis_start_).count());
      const double end = model_->time();
      if (!failed_)
        std::cout << scene_ << ": warning: the specimen had not failed by Integration/Maximum time ("
                  << s_.max_time * 1e6 << " us): the strength below is the largest stress so far; raise the "
                  << "maximum time or the platen velocity" << std::endl;
      std::cout << scene_ << ": " << (failed_ ? "failed" : "stopped") << " at " << end * 1e6 << " us; "
                << (uniaxial_ ? "uniaxial compressive strength " : "static tensile strength ") << peak_ / 1e6
                << " MPa at a platen displacement of " << 2e3 * s_.platens.velocity * peak_time_ << " mm (paper "
                << paper_strength / 1e6 << " MPa)" << std::endl;
      if (fit_.measured)
        std::cout << scene_ << ": E " << fit_.modulus / 1e9 << " GPa, Poisson's ratio " << fit_.poisson << " (SG1, "
                  << fit_.samples << " samples; paper " << paper_static::elastic_modulus / 1e9 << " GPa, "
                  << paper_static::poisson_ratio << ")" << std::endl;
      else
        std::cout << scene_ << ": E and nu not measured at SG1: " << fit_.why_not << std::endl;
    }
  } // namespace

  std::unique_ptr<Scene> make_brazilian_scene()
  {
    return std::make_unique<PlatenTestScene>(PlatenTest::brazilian);
  }

  std::unique_ptr<Scene> make_uniaxial_compression_scene()
  {
    return std::make_unique<PlatenTestScene>(PlatenTest::uniaxial);
  }
} // namespace kolsky::scenes
