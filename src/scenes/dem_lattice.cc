// A bonded DEM lattice in a box, loaded by platens, by held rows or by a
// velocity pulse: drives the whole DEM engine without the bars, and carries
// the lattice theory to check it against.
#include <kolsky/core/binary_record.h>
#include <kolsky/core/input_error.h>
#include <kolsky/dem/contact_class_input.h>
#include <kolsky/dem/lattice.h>
#include <kolsky/dem/model.h>
#include <kolsky/scenes/dem_guards.h>
#include <kolsky/scenes/dem_lattice.h>
#include <kolsky/scenes/parameter_blocks.h>
#include <kolsky/scenes/particle_snapshots.h>
#include <kolsky/scenes/restart.h>
#include <kolsky/scenes/time_loop.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>

namespace kolsky::scenes
{
  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;

    enum class Loading
    {
      platen_compression,
      row_tension,
      velocity_pulse
    };

    class LatticeRun;

    class DemLatticeScene : public Scene
    {
    public:
      void declare_parameters(core::ParameterSet &prm) const override
      {
        {
          auto s = prm.subsection("Lattice");
          prm.declare("Packing", "hexagonal", Selection("hexagonal|square"),
                      "hexagonal: rows along x, each touching its neighbours at 0, 60, 120 deg; square: a square grid.");
          prm.declare("Columns", "20", Integer(1), "Particles a row.");
          prm.declare("Rows", "20", Integer(2), "Rows of particles.");
          prm.declare("Particle radius", "1e-4", Double(0), "R of every disk, m.");
          prm.declare("Density", "2650", Double(0), "Density of the disks, kg/m^3.");
          prm.declare("Thickness", "2e-4", Double(0), "Out-of-plane thickness t of the model, m.");
          prm.declare("Mineral name", "quartz", Anything(), "Name of the one mineral (messages and summary).");
          prm.declare("Seed", "1", Integer(0), "Seed of the strength draws.");
        }
        {
          auto s = prm.subsection("Contact");
          dem::ContactClassInput::declare(prm, {"95e9", "1.0", "0.13", "95e9", "1.0", "7.5", "196e6", "0", "105e6", "0"});
          dem::ContactClassInput::declare_bond_law(
            prm, "Weight of the bending moment in the bond's normal stress.",
            "true: the linear part slides at mu |F_n| under an intact bond (PFC's linear parallel bond); false: mu "
            "is the residual friction of a broken contact (the paper's eq. 9).");
        }
        {
          auto s = prm.subsection("Loading");
          prm.declare("Mode", "platen compression", Selection("platen compression|row tension|velocity pulse"),
                      "platen compression: rigid walls above and below move towards each other; row tension: the "
                      "top and bottom rows are held in y (free in x) and pulled apart; velocity pulse: the left "
                      "column is driven in x by a sin^2 velocity pulse, then held still.");
          prm.declare("Velocity", "0.05", Double(0), "Speed of each platen or held row, m/s.");
          prm.declare("Hold rows laterally", "true", Bool(),
                      "row tension: hold the pulled rows in x and in rotation as well (clamped grips); false leaves "
                      "them free in x and rotation.");
          prm.declare("Pulse velocity", "0.01", Double(0), "Peak of the pulse, m/s.");
          prm.declare("Pulse duration", "2e-6", Double(0), "Length of the sin^2 pulse, s.");
          prm.declare("Platen modulus", "200e9", Double(0), "E of the platen contacts (k_n = 2 t E), Pa.");
          prm.declare("Platen friction", "0.0", Double(0), "Friction coefficient of the platens.");
        }
        {
          auto s = prm.subsection("Integration");
          Integration::declare(prm, {"", "0.0", "PFC local damping alpha (0.7 for quasi-static runs).", true});
          prm.declare("End time", "5e-5", Double(0), "Simulated time, s.");
          prm.declare("Safety factor", "0.8", Double(0, 1), "dt_stable = safety x min(sqrt(m/sum k), sqrt(I/sum k_rot)).");
          prm.declare("Viscous damping", "0.0", Double(0, 1), "Critical damping ratio of every contact.");
          prm.declare("Stop after failure", "true", Bool(),
                      "End the run when the load has fallen below half its peak after bonds broke.");
        }
        {
          auto s = prm.subsection("DEM output");
          prm.declare("Sample interval", "0", Double(0), "Time between rows of the time series, s; 0 = every 100 steps.");
          prm.declare("Checkpoint interval", "0", Double(0), "Simulated time between checkpoints, s; 0 = none.");
          prm.declare("Restart from", "", Anything(),
                      "A checkpoint (from 'Checkpoint interval') to continue from instead of building the lattice: "
                      "one of this scene with the same parameters (but for Output, Threads, these two entries and "
                      "the end time), checked with its header and checksum before the run starts.");
        }
        {
          auto s = prm.subsection("Fields");
          SnapshotRequest::declare(prm, "from the start of the run", "the particles and the cracks so far");
        }
      }

      void parse_parameters(const core::ParameterSet &prm_in) override
      {
        auto &prm = const_cast<core::ParameterSet &>(prm_in);
        identity_ = RestartIdentity("dem_lattice", prm,
                                    {"DEM output/Checkpoint interval", "DEM output/Restart from", "Integration/End time"});
        {
          auto s   = prm.subsection("Lattice");
          hex_     = prm.get("Packing") == "hexagonal";
          columns_ = std::size_t(prm.get_integer("Columns"));
          rows_    = std::size_t(prm.get_integer("Rows"));
          radius_  = prm.get_double("Particle radius");
          density_ = prm.get_double("Density");
          thick_   = prm.get_double("Thickness");
          mineral_ = prm.get("Mineral name");
          seed_    = std::uint64_t(prm.get_integer("Seed"));
          prm.require(density_ > 0, "Density", "a positive density in kg/m^3");
          prm.require(radius_ > 0, "Particle radius", "a positive radius in m");
          prm.require(thick_ > 0, "Thickness", "a positive thickness in m");
          prm.require(columns_ * rows_ <= 5000000, "Rows", "at most 5 million particles (Columns x Rows)");
        }
        {
          auto s = prm.subsection("Contact");
          dem::ContactClassParameters &c = params_.transgranular[0];
          c = dem::ContactClassInput::parse(prm, mineral_);
          dem::ContactClassInput::parse_bond_law(prm, params_);
          prm.require(c.bond_modulus > 0, "Bond modulus", "a positive modulus in Pa (the lattice is bonded)");
          prm.require(c.tensile_mean > 0, "Tensile strength", "a positive strength in Pa");
          prm.require(c.cohesion_mean > 0, "Cohesion", "a positive cohesion in Pa");
          params_.intergranular = c;
        }
        {
          auto s = prm.subsection("Loading");
          const std::string m = prm.get("Mode");
          loading_ = m == "platen compression" ? Loading::platen_compression
                     : m == "row tension"      ? Loading::row_tension
                                               : Loading::velocity_pulse;
          velocity_       = prm.get_double("Velocity");
          hold_lateral_   = prm.get_bool("Hold rows laterally");
          pulse_v_        = prm.get_double("Pulse velocity");
          pulse_t_        = prm.get_double("Pulse duration");
          platen_modulus_ = prm.get_double("Platen modulus");
          platen_mu_      = prm.get_double("Platen friction");
          drive_setting_  = prm.setting(loading_ == Loading::velocity_pulse ? "Pulse velocity" : "Velocity");
          prm.require(platen_modulus_ > 0, "Platen modulus", "a positive modulus in Pa");
          if (loading_ == Loading::velocity_pulse)
            prm.require(pulse_t_ > 0, "Pulse duration", "a positive duration in s");
        }
        {
          auto s = prm.subsection("Integration");
          integration_.parse(prm);
          dt_      = integration_.time_step;
          energy_limit_ = integration_.energy_growth_limit;
          time_step_setting_ = integration_.time_step_setting;
          damping_ = integration_.local_damping;
          end_     = prm.get_double("End time");
          safety_  = prm.get_double("Safety factor");
          viscous_ = prm.get_double("Viscous damping");
          stop_after_failure_ = prm.get_bool("Stop after failure");
          prm.require(end_ > 0, "End time", "a positive time in s");
          prm.require(safety_ > 0, "Safety factor", "a factor in (0, 1]");
        }
        {
          auto s      = prm.subsection("DEM output");
          sample_     = prm.get_double("Sample interval");
          checkpoint_ = prm.get_double("Checkpoint interval");
          restart_    = prm.get("Restart from").empty() ? "" : prm.get_input_file("Restart from");
          restart_checkpoint_.reset();
          if (!restart_.empty())
            {
              restart_checkpoint_ = std::make_shared<core::Checkpoint>(identity_.read(prm, "Restart from", restart_));
              restart_entry_ = prm.location("Restart from") + ": " + prm.qualified("Restart from") + " = '" +
                               prm.get("Restart from") + "'";
              for (const auto &file : Snapshots::files_of(*restart_checkpoint_, std::filesystem::path(restart_).parent_path()))
                prm.keep_input_file(file);
            }
        }
        {
          auto s = prm.subsection("Fields");
          snapshots_.parse(prm);
        }
      }

      void run(RunContext &ctx) override;
      void check_before_run(RunContext &ctx) override;
      std::vector<std::string> series_names() const override { return {"dem_energy", "dem_loading"}; }

    private:
      bool hex_ = true;
      std::size_t columns_ = 20, rows_ = 20;
      double radius_ = 1e-4, density_ = 2650, thick_ = 2e-4;
      std::string mineral_;
      std::uint64_t seed_ = 1;
      dem::ContactParameters params_;
      Loading loading_ = Loading::platen_compression;
      double velocity_ = 0.05, pulse_v_ = 0.01, pulse_t_ = 2e-6, platen_modulus_ = 200e9, platen_mu_ = 0;
      double end_ = 5e-5, dt_ = 0, safety_ = 0.8, damping_ = 0, viscous_ = 0;
      bool stop_after_failure_ = true, hold_lateral_ = true;
      double sample_ = 0, checkpoint_ = 0;
      std::string restart_;
      double energy_limit_ = 0.05;
      Integration integration_; // the guards' entries
      std::string drive_setting_, time_step_setting_; // to lead messages about the speed and the step
      RestartIdentity identity_;
      std::shared_ptr<const core::Checkpoint> restart_checkpoint_; // read and checked at parse time
      std::string restart_entry_; // "FILE:LINE: DEM output/Restart from = '...'" for later refusals
      SnapshotRequest snapshots_;

      friend class LatticeRun;
    };

    /// One run of the scene: the lattice and its loading, the response
    /// measured at every step, and the theory it is checked against.
    class LatticeRun
    {
    public:
      LatticeRun(const DemLatticeScene &scene, RunContext &ctx)
        : s_(scene)
        , ctx_(ctx)
        , snapshots_(scene.snapshots_, ctx.output_folder)
      {}

      void build();
      void apply_loading();
      void choose_time_step();
      void measure_geometry();
      void restore(const core::Checkpoint &checkpoint);
      void open_series();
      void load();
      void report();

    private:
      double step();
      double row_mean_y(std::size_t row) const;
      void record(double t);
      void report_theory(io::Summary &summary) const;
      void save_checkpoint() const;
      // The scene's own state: what it measured so far and its clocks.
      template <class IO, class R>
      static void scene_state(IO &io, R &run);

      const DemLatticeScene &s_;
      RunContext &ctx_;
      std::unique_ptr<dem::Model> model_;
      dem::LatticeLayout l_;
      std::size_t bonds_ = 0, wall_top_ = 0, wall_bottom_ = 0;
      double stable_ = 0, dt_ = 0;
      std::size_t r_lo_ = 0, r_hi_ = 0, probe_ = 0;
      double h0_ = 0, width_ = 0;
      io::TimeSeries *energy_series_ = nullptr, *load_series_ = nullptr;
      Snapshots snapshots_;
      Domain domain_; // the escape guard's, from the lattice as built
      std::unique_ptr<RunGuard> guard_;
      RunGuard::State guard_state_; // in the checkpoint

      // the response after the last step
      double f_top_ = 0, f_bottom_ = 0, stress_ = 0, strain_ = 0;
      double peak_stress_ = 0, peak_time_ = 0, peak_strain_ = 0, probe_peak_ = 0, probe_time_ = 0;
      double first_crack_time_ = -1;
      // least-squares slope of stress vs strain over the rising part
      double sxx_ = 0, sxy_ = 0;
      std::size_t fit_points_ = 0;
      std::uint64_t steps_ = 0;
      double next_sample_ = 0, next_checkpoint_ = 0; // the clocks of the series rows and the checkpoints
      bool stopped_ = false;
      std::string stop_reason_ = "end time";
    };

    /// The lattice, its loading and its step, as the run makes them (a
    /// restart takes its step from the checkpoint, checked at parse time).
    void DemLatticeScene::check_before_run(RunContext &ctx)
    {
      LatticeRun run(*this, ctx);
      run.build();
      run.apply_loading();
      run.measure_geometry();
      if (!restart_checkpoint_)
        run.choose_time_step();
    }

    void DemLatticeScene::run(RunContext &ctx)
    {
      LatticeRun run(*this, ctx);
      run.build();
      run.apply_loading();
      run.measure_geometry();
      if (restart_checkpoint_)
        run.restore(*restart_checkpoint_);
      else
        run.choose_time_step();
      run.open_series();
      run.load();
      run.report();
    }

    void LatticeRun::build()
    {
      dem::ModelOptions o;
      o.thickness       = s_.thick_;
      o.local_damping   = s_.damping_;
      o.viscous_damping = s_.viscous_;
      o.safety          = s_.safety_;
      o.loading_axis    = s_.loading_ == Loading::velocity_pulse ? 0.0 : 90.0;
      o.threads         = ctx_.threads;
      model_ = std::make_unique<dem::Model>(o, s_.params_);
      l_ = s_.hex_ ? dem::add_hexagonal_lattice(*model_, s_.columns_, s_.rows_, s_.radius_, s_.density_)
                   : dem::add_square_lattice(*model_, s_.columns_, s_.rows_, s_.radius_, s_.density_);
      bonds_ = model_->bond_touching_pairs(1e-6 * s_.radius_, s_.params_, s_.seed_);
      domain_ = escape_domain(*model_, s_.integration_.escape_margin);
      add_dem_series(snapshots_, *model_, 0.0);
    }

    void LatticeRun::apply_loading()
    {
      dem::Model &model = *model_;
      const double radius = s_.radius_, velocity = s_.velocity_;
      if (s_.loading_ == Loading::platen_compression)
        {
          dem::WallSpec w;
          w.modulus  = s_.platen_modulus_;
          w.friction = s_.platen_mu_;
          w.a = {l_.x_min - radius, l_.y_max}, w.b = {l_.x_max + radius, l_.y_max}, w.name = "top platen";
          wall_top_ = model.add_wall(w);
          w.a = {l_.x_min - radius, l_.y_min}, w.b = {l_.x_max + radius, l_.y_min}, w.name = "bottom platen";
          wall_bottom_ = model.add_wall(w);
          model.set_wall_velocity(wall_top_, {0, -velocity});
          model.set_wall_velocity(wall_bottom_, {0, velocity});
        }
      else if (s_.loading_ == Loading::row_tension)
        {
          // clamped grips hold rotation too: a corner disk with one bond
          // into the lattice could otherwise balance its moment only by
          // bending that bond
          const std::uint8_t mask = s_.hold_lateral_ ? dem::fix_all : dem::fix_y;
          for (std::size_t q : l_.top_row)
            model.fix_particle(q, mask, 0, velocity, 0);
          for (std::size_t q : l_.bottom_row)
            model.fix_particle(q, mask, 0, -velocity, 0);
        }
      else
        for (std::size_t q : l_.left_column)
          model.fix_particle(q, dem::fix_all, 0, 0, 0);
    }

    /// Continues the run the checkpoint holds: the DEM state and the
    /// scene's own, the time step in use included (the stable step of the
    /// restored state differs from the one the run started with).
    void LatticeRun::restore(const core::Checkpoint &checkpoint)
    {
      core::BinaryReader r = restore_dem_state(checkpoint, *model_, s_.restart_entry_, "this lattice");
      scene_state(r, *this);
      r.expect_end();
      snapshots_.restore(checkpoint, std::filesystem::path(s_.restart_).parent_path());
      ctx_.summary.set("restart.from", s_.restart_);
      ctx_.summary.set("restart.time_s", model_->time());
    }

    template <class IO, class R>
    void LatticeRun::scene_state(IO &io, R &run)
    {
      io.pod(run.stable_), io.pod(run.dt_), io.pod(run.h0_);
      io.pod(run.f_top_), io.pod(run.f_bottom_), io.pod(run.stress_), io.pod(run.strain_);
      io.pod(run.peak_stress_), io.pod(run.peak_time_), io.pod(run.peak_strain_);
      io.pod(run.probe_peak_), io.pod(run.probe_time_), io.pod(run.first_crack_time_);
      io.pod(run.sxx_), io.pod(run.sxy_), io.pod(run.fit_points_), io.pod(run.steps_);
      io.pod(run.next_sample_), io.pod(run.next_checkpoint_);
      io.pod(run.guard_state_);
    }

    void LatticeRun::save_checkpoint() const
    {
      core::Checkpoint c = s_.identity_.new_checkpoint(model_->checkpoint_header("dem_lattice"));
      c.add("dem", model_->checkpoint_state());
      core::BinaryWriter w;
      scene_state(w, *this);
      c.add("scene", w.bytes());
      snapshots_.save(c);
      core::write_checkpoint((ctx_.output_folder / "dem_checkpoint.bin").string(), c);
    }

    void LatticeRun::choose_time_step()
    {
      stable_ = model_->stable_time_step();
      dt_ = s_.dt_ > 0 ? s_.dt_ : stable_;
      check_dem_time_step(*model_, dt_, s_.time_step_setting_);
      const bool pulse = s_.loading_ == Loading::velocity_pulse;
      check_wall_travel(s_.drive_setting_,
                        pulse                                          ? "the driven column"
                        : s_.loading_ == Loading::platen_compression ? "each platen"
                                                                     : "each held row",
                        pulse ? s_.pulse_v_ : s_.velocity_, dt_, smallest_radius(*model_));
      model_->compute_forces();
    }

    double LatticeRun::row_mean_y(std::size_t row) const
    {
      const dem::Particles &p = model_->particles();
      double s = 0;
      for (std::size_t i = 0; i < s_.columns_; ++i)
        s += p.y[l_.first + row * s_.columns_ + i];
      return s / double(s_.columns_);
    }

    /// The rows away from the loaded ones that the strain is measured
    /// between, the width a row pair carries, and the probe of the pulse.
    void LatticeRun::measure_geometry()
    {
      r_lo_ = s_.loading_ == Loading::platen_compression ? std::min<std::size_t>(2, s_.rows_ / 4) : 0;
      r_hi_ = s_.rows_ - 1 - r_lo_;
      h0_ = row_mean_y(r_hi_) - row_mean_y(r_lo_);
      // Width carried by a row pair: the span of its load-carrying bonds,
      // (2C - 1) R for the hexagonal packing, 2 C R for the square one.
      width_ = s_.hex_ ? double(2 * s_.columns_ - 1) * s_.radius_ : double(2 * s_.columns_) * s_.radius_;
      probe_ = s_.loading_ == Loading::velocity_pulse ? l_.right_column[l_.right_column.size() / 2] : l_.first;
    }

    void LatticeRun::open_series()
    {
      energy_series_ = &ctx_.results.create_series(
        "dem_energy", {{"time", "s"}, {"kinetic", "J"}, {"strain_linear", "J"}, {"strain_bond", "J"},
                       {"slip_work", "J"}, {"damping_work", "J"}, {"broken_bond_energy", "J"},
                       {"input_work", "J"}, {"residual", "J"}});
      load_series_ = &ctx_.results.create_series(
        "dem_loading", {{"time", "s"}, {"force_top", "N"}, {"force_bottom", "N"}, {"stress", "Pa"},
                        {"strain", "1"}, {"cracks_tension", "1"}, {"cracks_shear", "1"}, {"probe_velocity", "m/s"}});
    }

    /// Steps to the end time, or until the load has fallen below half its
    /// peak after bonds broke (when asked); a row every sample interval (or
    /// every 100 steps), a checkpoint every checkpoint interval. The clocks
    /// of both are the run's own (the time, the step count), so that a
    /// restarted run keeps the schedule of the run it continues.
    void LatticeRun::load()
    {
      dem::Model &model = *model_;
      TimeLoop loop(ctx_, "dem_lattice", s_.end_, model.time());
      Phase phase;
      phase.name = "loading";
      phase.goes_on = [this](double t) { return !stopped_ && t < s_.end_ - 0.5 * dt_; };
      phase.step = [this] { return step(); };
      guard_ = std::make_unique<RunGuard>(
        model, s_.integration_, domain_, dt_, guard_state_,
        RunGuard::StepSource{[&model] { return model.stable_time_step(); },
                             [&model] { return model.stable_time_step_limiter(); }, !(s_.dt_ > 0), "the DEM step",
                             "lower Integration/Time step, or set it to 0 (the stable step, followed down as it "
                             "falls)"});
      phase.samplers.push_back([this](double t) { (*guard_)(t); });
      if (s_.sample_ > 0)
        phase.samplers.push_back([this](double t) {
          if (t >= next_sample_)
            {
              next_sample_ += s_.sample_;
              record(t);
            }
        });
      else
        phase.samplers.push_back([this](double t) {
          if (steps_ % 100 == 0)
            record(t);
        });
      phase.samplers.push_back([this](double t) { snapshots_.sample(t); });
      phase.samplers.push_back([this](double) {
        if (s_.stop_after_failure_ && s_.loading_ != Loading::velocity_pulse && !model_->cracks().empty() &&
            stress_ < 0.5 * peak_stress_)
          {
            stop_reason_ = "load fell below half its peak after failure";
            stopped_ = true;
          }
      });
      // the cracks so far, beside the flushed series, and the guards' counts
      phase.on_abort = [this] {
        model_->write_cracks(ctx_.results, "/dem/cracks");
        guard_->report(ctx_.summary);
      };
      if (s_.checkpoint_ > 0)
        {
          if (!s_.restart_checkpoint_)
            next_checkpoint_ = model.time() + s_.checkpoint_;
          phase.samplers.push_back([this](double t) {
            if (t >= next_checkpoint_ && !stopped_)
              {
                next_checkpoint_ += s_.checkpoint_;
                save_checkpoint();
              }
          });
        }
      loop.run(phase);
      guard_->report(ctx_.summary);
      model.write_cracks(ctx_.results, "/dem/cracks");
      ctx_.results.flush();
    }

    double LatticeRun::step()
    {
      dem::Model &model = *model_;
      const dem::Particles &p = model.particles();
      if (s_.loading_ == Loading::velocity_pulse)
        {
          const double tt = model.time() + dt_;
          const double v  = tt < s_.pulse_t_ ? s_.pulse_v_ * std::pow(std::sin(M_PI * tt / s_.pulse_t_), 2) : 0.0;
          for (std::size_t q : l_.left_column)
            model.fix_particle(q, dem::fix_all, v, 0, 0);
        }
      model.step(dt_);
      ++steps_;

      f_top_ = 0, f_bottom_ = 0;
      if (s_.loading_ == Loading::platen_compression)
        f_top_ = model.wall_force(wall_top_).y, f_bottom_ = -model.wall_force(wall_bottom_).y;
      else if (s_.loading_ == Loading::row_tension)
        {
          for (std::size_t q : l_.top_row)
            f_top_ -= p.fy[q]; // the holder pulls with minus the contact force
          for (std::size_t q : l_.bottom_row)
            f_bottom_ += p.fy[q];
        }
      else
        for (std::size_t q : l_.left_column)
          f_top_ -= p.fx[q];
      stress_ = 0.5 * (f_top_ + f_bottom_) / (width_ * s_.thick_);
      strain_ = h0_ > 0 ? std::fabs(row_mean_y(r_hi_) - row_mean_y(r_lo_) - h0_) / h0_ : 0.0;
      if (stress_ > peak_stress_)
        peak_stress_ = stress_, peak_time_ = model.time(), peak_strain_ = strain_;
      if (model.cracks().empty() && strain_ > 0)
        sxx_ += strain_ * strain_, sxy_ += strain_ * stress_, ++fit_points_;
      if (first_crack_time_ < 0 && !model.cracks().empty())
        first_crack_time_ = model.cracks().front().time;
      if (std::fabs(p.vx[probe_]) > probe_peak_)
        probe_peak_ = std::fabs(p.vx[probe_]), probe_time_ = model.time();
      return model.time();
    }

    void LatticeRun::record(double t)
    {
      const dem::Energies e = model_->energies();
      check_dem_state(e, std::isfinite(e.kinetic_translational) && std::isfinite(stress_), s_.energy_limit_, t);
      energy_series_->append({t, e.kinetic_translational + e.kinetic_rotational, e.strain_linear, e.strain_bond,
                              e.slip_work, e.local_damping_work + e.viscous_damping_work, e.broken_bond_energy,
                              e.input_work(), e.residual()});
      std::size_t shear = 0;
      for (const auto &c : model_->cracks())
        shear += c.shear;
      load_series_->append({t, f_top_, f_bottom_, stress_, strain_, double(model_->cracks().size() - shear),
                            double(shear), model_->particles().vx[probe_]});
      ctx_.results.flush_if_due();
    }

    /// Lattice theory: the affine deformation of the bonded lattice with the
    /// PFC stiffness rule (doc/model.md 2.3).
    void LatticeRun::report_theory(io::Summary &s) const
    {
      const dem::ContactClassParameters &c = s_.params_.transgranular[0];
      const double radius = s_.radius_, thick = s_.thick_;
      const double kn_b = dem::pfc_normal_stiffness(c.bond_modulus, radius, radius, thick);
      const double ks_b = kn_b / c.bond_stiffness_ratio;
      const double kn_c = dem::pfc_normal_stiffness(c.linear_modulus, radius, radius, thick);
      const double ks_c = kn_c / c.linear_stiffness_ratio;
      const bool platens = s_.loading_ == Loading::platen_compression;
      const double kn = kn_b + (platens ? kn_c : 0.0);
      const double ks = ks_b + (platens ? ks_c : 0.0);
      const double mass = model_->particles().mass[l_.first];
      double modulus = 0, nu = 0, peak_theory = 0, c_p = 0;
      if (s_.hex_)
        {
          modulus     = 2 * std::sqrt(3.0) * kn * (kn + ks) / (3 * kn + ks) / thick;
          nu          = (kn - ks) / (3 * kn + ks);
          // 60/120-degree bonds reach sigma_t: F_n = kn 2R (3 - nu)/4 eps
          peak_theory = 4 * modulus * c.tensile_mean * thick / (kn_b * (3 - nu));
          c_p         = radius * std::sqrt(3 * (3 * kn + ks) / (2 * mass));
        }
      else
        {
          modulus     = kn / thick;
          peak_theory = c.tensile_mean;
          c_p         = 2 * radius * std::sqrt(kn / mass);
        }
      s.set("theory.modulus_Pa", modulus);
      s.set("theory.poisson_ratio", nu);
      s.set("theory.peak_stress_Pa", peak_theory);
      s.set("theory.p_wave_speed_m_per_s", c_p);
    }

    void LatticeRun::report()
    {
      dem::Model &model = *model_;
      const dem::Particles &p = model.particles();
      const dem::Energies e = model.energies();
      std::size_t shear = 0, tg = 0;
      for (const auto &cr : model.cracks())
        shear += cr.shear, tg += cr.transgranular;
      auto &s = ctx_.summary;
      s.set("lattice.packing", s_.hex_ ? "hexagonal" : "square");
      s.set("lattice.particles", p.size());
      s.set("lattice.contacts", model.contacts().size());
      s.set("lattice.bonds", bonds_);
      s.set("lattice.height_m", l_.y_max - l_.y_min);
      s.set("lattice.width_m", l_.x_max - l_.x_min);
      s.set("time_step.stable_s", stable_);
      s.set("time_step.used_s", dt_);
      s.set("time_step.limiter", model.stable_time_step_limiter());
      s.set("run.steps", std::int64_t(steps_));
      s.set("run.end_time_s", model.time());
      s.set("run.stop_reason", stop_reason_);
      s.set("run.threads", std::int64_t(model.threads()));
      s.set("run.rebuilds", std::int64_t(model.rebuild_count()));
      s.set("response.peak_stress_Pa", peak_stress_);
      s.set("response.peak_time_s", peak_time_);
      s.set("response.strain_at_peak", peak_strain_);
      s.set("response.modulus_Pa", sxx_ > 0 && fit_points_ > 10 ? sxy_ / sxx_ : 0.0);
      s.set("response.first_crack_time_s", first_crack_time_);
      report_theory(s);
      if (s_.loading_ == Loading::velocity_pulse)
        {
          const double distance = p.x[probe_] - p.x[l_.left_column[l_.left_column.size() / 2]];
          // the pulse peak leaves the driven column at half the pulse duration
          s.set("pulse.probe_peak_time_s", probe_time_);
          s.set("pulse.probe_peak_velocity_m_per_s", probe_peak_);
          s.set("pulse.wave_speed_m_per_s", distance / (probe_time_ - 0.5 * s_.pulse_t_));
          s.set("pulse.distance_m", distance);
        }
      s.set("fields.snapshots", std::size_t(snapshots_.taken()));
      s.set("cracks.total", model.cracks().size());
      s.set("cracks.tension", model.cracks().size() - shear);
      s.set("cracks.shear", shear);
      s.set("cracks.transgranular", tg);
      s.set("energy.kinetic_J", e.kinetic_translational + e.kinetic_rotational);
      s.set("energy.strain_linear_J", e.strain_linear);
      s.set("energy.strain_bond_J", e.strain_bond);
      s.set("energy.slip_work_J", e.slip_work);
      s.set("energy.damping_work_J", e.local_damping_work + e.viscous_damping_work);
      s.set("energy.broken_bond_J", e.broken_bond_energy);
      s.set("energy.input_work_J", e.input_work());
      s.set("energy.residual_J", e.residual());
      s.set("energy.relative_residual", e.input_work() > 0 ? std::fabs(e.residual()) / e.input_work() : 0.0);
    }
  } // namespace

  std::unique_ptr<Scene> make_dem_lattice_scene() { return std::make_unique<DemLatticeScene>(); }
} // namespace kolsky::scenes
