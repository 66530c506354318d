// The split Hopkinson pressure bar with a grain-based DEM disc: the
// project's main scene (doc/model.md 3.3, 4 and 5).
#include <kolsky/analysis/crack_pattern.h>
#include <kolsky/analysis/disc_elasticity.h>
#include <kolsky/analysis/equilibrium.h>
#include <kolsky/analysis/failure_stages.h>
#include <kolsky/analysis/fits.h>
#include <kolsky/analysis/fragments.h>
#include <kolsky/analysis/three_wave_io.h>
#include <kolsky/core/binary_record.h>
#include <kolsky/core/input_error.h>
#include <kolsky/coupling/bar_coupling.h>
#include <kolsky/coupling/particle_bar_coupling.h>
#include <kolsky/dem/measurement.h>
#include <kolsky/dem/particle_bar_contact.h>
#include <kolsky/fem/bar_input.h>
#include <kolsky/fem/striker.h>
#include <kolsky/grains/specimen_file.h>
#include <kolsky/scenes/dem_guards.h>
#include <kolsky/scenes/disc_specimen.h>
#include <kolsky/scenes/paper.h>
#include <kolsky/scenes/parameter_blocks.h>
#include <kolsky/scenes/particle_snapshots.h>
#include <kolsky/scenes/restart.h>
#include <kolsky/scenes/shpb.h>
#include <kolsky/scenes/shpb_bars.h>
#include <kolsky/scenes/specimen.h>
#include <kolsky/scenes/time_loop.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>
#include <type_traits>
#include <utility>

namespace kolsky::scenes
{
  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using clock_type = std::chrono::steady_clock;

    double seconds_since(clock_type::time_point t0)
    {
      return std::chrono::duration<double>(clock_type::now() - t0).count();
    }

    /// 68693 as "68,693".
    std::string with_thousands(int n)
    {
      std::string digits = std::to_string(n);
      for (int at = int(digits.size()) - 3; at > 0; at -= 3)
        digits.insert(std::size_t(at), ",");
      return digits;
    }

    struct GaugeSettings
    {
      double incident_position = 0.75;     // m from the loaded end
      double transmitted_position = 0.375; // m from the specimen face
      double lateral = 0;                  // m (2D models)
      SpecimenGaugePlaces specimen;        // x of SG1..SG3 from the disc centre, their radius
      analysis::GaugeRuptureSettings rupture;
    };

    /// What the parameter file sets.
    struct ShpbSettings
    {
      BarChoice incident, transmitted;
      fem::PulseInput pulse;
      grains::SpecimenSource source;
      grains::SpecimenRecipe recipe;
      double wall_modulus = 210e9, wall_ratio = 2.5, wall_friction = 0, bar_contact_factor = 10;
      Integration integration;
      double wake_margin = 10e-6, specimen_time = 160e-6;
      GaugeSettings gauges;
      double sample_interval = 0.1e-6, dem_interval = 1e-6;
      CrackPatternSettings crack_pattern;
      SnapshotRequest snapshots;
      analysis::ThreeWaveSetup setup;
      double checkpoint_interval = 0;
      std::string restart;
      RestartIdentity identity;
      std::shared_ptr<const core::Checkpoint> restart_checkpoint; // read and checked at parse time
      std::string restart_entry; // "FILE:LINE: Checkpoints/Restart from = '...'" for later refusals
    };

    class ShpbScene : public Scene
    {
    public:
      void declare_parameters(core::ParameterSet &prm) const override;
      void parse_parameters(const core::ParameterSet &prm) override;
      void run(RunContext &ctx) override;
      void check_before_run(RunContext &ctx) override;
      std::vector<std::string> series_names() const override
      {
        if (s_.source.source == "none")
          return {"gauges", "three_wave"};
        return {"gauges", "dem", "specimen_gauges", "three_wave"};
      }

    private:
      ShpbSettings s_;
    };

    void ShpbScene::declare_parameters(core::ParameterSet &prm) const
    {
      fem::BarSettings incident;
      incident.length = 1.5;
      incident.degree = 1;
      fem::BarSettings transmitted = incident;
      transmitted.length = 0.75;
      const fem::BarInput::Options options{false, false, {}, {}};
      BarChoice::declare(prm, "Incident bar", incident, options);
      BarChoice::declare(prm, "Transmitted bar", transmitted, options);
      fem::PulseInput::declare(prm);
      grains::SpecimenSource::declare(prm, "build|file|none",
                              "the bars meet directly through a penalty contact (a calibration run).");
      grains::SpecimenRecipe::declare(prm);
      {
        auto s = prm.subsection("Interface");
        prm.declare("Wall modulus", "210e9", Double(0),
                    "E of the contacts between the specimen's particles and the bars: k_n = 2 t E against an FE "
                    "bar's face (PFC rule with L = R), k_n = A E / L of the two radii against a particle bar's "
                    "end disks.");
        prm.declare("Wall stiffness ratio", "2.5", Double(0), "k_n / k_s of the particle-bar contacts.");
        prm.declare("Wall friction", "0.0", Double(0), "Friction coefficient between particles and bars.");
        prm.declare("Bar contact stiffness factor", "10", Double(1),
                    "Source = none, FE bars: the penalty stiffness of the bar-to-bar contact as a multiple of E A / h (one "
                    "element of the incident bar). A spring k between bars of impedance Z reflects about "
                    "omega Z / (2 k) of a wave of angular frequency omega; the stable step shrinks as sqrt(k). Particle "
                    "bars touch row by row through their own contact part (Contact modulus), without a bond.");
      }
      {
        auto s = prm.subsection("Integration");
        Integration::declare(
          prm, {"Common step of the coupled phase, s; 0 takes the stable step of DEM, bars and interfaces. A "
                "larger one than stable is refused.",
                "0",
                "PFC local damping alpha of the disc's particles. 0, none, is the default for a dynamic test "
                "(doc/model.md 2.3): damping takes work from the waves and the cracks that a real rock keeps. It "
                "is here for comparison with PFC studies that keep the quasi-static 0.7; the work it removes is "
                "accounted (energy.damping_work_J).",
                true});
        prm.declare("Wake margin", "10e-6", Double(0),
                    "The DEM starts this long before the incident front can reach the specimen (the front of the "
                    "explicit FE solution runs slightly ahead of c0), s.");
        prm.declare("Specimen time", "160e-6", Double(0),
                    "How long the specimen is simulated after the incident front reaches it, s (the analysis "
                    "window; the paper's failure ends near 107 us).");
      }
      {
        auto s = prm.subsection("Gauges");
        prm.declare("Incident gauge position", "0.75", Double(0), "Gauge A: distance from the loaded end, m.");
        prm.declare("Transmitted gauge position", "0.375", Double(0),
                    "Gauge B: distance from the transmitted bar's specimen face, m.");
        prm.declare("Lateral position", "0", Double(0),
                    "y (fem2d) or r (axisymmetric) of the bar gauges, m; lab gauges sit on the surface (d/2).");
        prm.declare("Sample interval", "0.1e-6", Double(0), "Uniform sampling of all gauges, s.");
        SpecimenGaugePlaces::declare(prm);
      }
      {
        auto s = prm.subsection("Fields");
        SnapshotRequest::declare(prm, "after the incident front reaches the specimen",
                                 "the particles, the cracks so far and both bars (incident_bar, transmitted_bar)");
        prm.declare("DEM sample interval", "1e-6", Double(0),
                    "Interval of the DEM time series (energies, cracks, interface forces), s.");
      }
      CrackPatternSettings::declare(prm);
      analysis::ThreeWaveParameters::declare(prm);
      analysis::GaugeRuptureParameters::declare(prm);
      {
        auto s = prm.subsection("Checkpoints");
        prm.declare("Interval", "0", Double(0),
                    "Simulated time between checkpoints (dem_checkpoint.bin in the results folder), s; 0 = none. "
                    "A checkpoint holds the whole run: the specimen, the bars and their ends, the coupling, the "
                    "gauge records and the clocks. Runs with a specimen only (Specimen source/Source = build or "
                    "file).");
        prm.declare("Restart from", "", Anything(),
                    "A checkpoint (from 'Interval') to continue from: one of this scene with the same parameters "
                    "(but for Output, Threads and these two entries), checked with its header and checksum before "
                    "the run starts. The specimen and the bars are built again, then take the saved state; the "
                    "run goes on as the uninterrupted one, bit for bit, its series holding the rows after the "
                    "checkpoint.");
      }
    }

    void ShpbScene::parse_parameters(const core::ParameterSet &prm)
    {
      s_.identity = RestartIdentity("shpb", prm, {"Checkpoints/Interval", "Checkpoints/Restart from"});
      const fem::BarInput::Options options{false, false, {}, {}};
      s_.incident = BarChoice::parse(prm, "Incident bar", "incident", options);
      s_.transmitted = BarChoice::parse(prm, "Transmitted bar", "transmitted", options);
      if (s_.incident.particles != s_.transmitted.particles)
        {
          auto s = prm.subsection("Transmitted bar");
          prm.fail("Model", std::string("a bar of the incident bar's kind (") +
                              (s_.incident.particles ? "particles" : "an FE model") +
                              "): the scene couples the specimen to two FE bars or to two particle bars");
        }
      s_.pulse = fem::PulseInput::parse(prm);
      s_.source.parse(prm, s_.recipe);
      {
        auto s = prm.subsection("Interface");
        s_.wall_modulus = prm.get_positive("Wall modulus");
        s_.wall_ratio = prm.get_positive("Wall stiffness ratio");
        s_.wall_friction = prm.get_double("Wall friction");
        s_.bar_contact_factor = prm.get_double("Bar contact stiffness factor");
      }
      {
        auto s = prm.subsection("Integration");
        s_.integration.parse(prm);
        s_.wake_margin = prm.get_double("Wake margin");
        s_.specimen_time = prm.get_positive("Specimen time");
      }
      {
        auto s = prm.subsection("Gauges");
        GaugeSettings &g = s_.gauges;
        g.incident_position = prm.get_double("Incident gauge position");
        prm.require(g.incident_position < s_.incident.length(), "Incident gauge position",
                    "expected a position inside the incident bar (shorter than its length)");
        g.transmitted_position = prm.get_double("Transmitted gauge position");
        prm.require(g.transmitted_position < s_.transmitted.length(), "Transmitted gauge position",
                    "expected a position inside the transmitted bar (shorter than its length)");
        g.lateral = prm.get_double("Lateral position");
        prm.require(g.lateral <= 0.5 * std::min(s_.incident.diameter(), s_.transmitted.diameter()), "Lateral position",
                    "expected a position inside the bars' cross-section (at most d/2)");
        s_.sample_interval = prm.get_positive("Sample interval");
        g.specimen.parse(prm);
      }
      {
        auto s = prm.subsection("Fields");
        s_.snapshots.parse(prm);
        s_.dem_interval = prm.get_positive("DEM sample interval");
      }
      s_.crack_pattern.parse(prm);
      analysis::ThreeWaveParameters::parse(prm, s_.setup);
      s_.gauges.rupture = analysis::GaugeRuptureParameters::parse(prm);
      if (s_.pulse.striker())
        {
          auto s = prm.subsection("Pulse");
          prm.fail("Shape", "a prescribed pulse: the SHPB scene loads the incident bar's free end with a stress "
                            "history (half-sine, trapezoid, smooth ramp or table); strikers are the bar_wave scene's");
        }
      {
        auto s = prm.subsection("Checkpoints");
        s_.checkpoint_interval = prm.get_double("Interval");
        const bool restart = !prm.get("Restart from").empty();
        if (s_.source.source == "none")
          {
            const std::string why = ": checkpoints of the shpb scene hold a specimen, and Specimen source/Source = "
                                    "none has none";
            prm.require(s_.checkpoint_interval == 0, "Interval", "expected 0" + why);
            prm.require(!restart, "Restart from", "expected no checkpoint" + why);
          }
        s_.restart = restart ? prm.get_input_file("Restart from") : "";
        s_.restart_checkpoint.reset();
        if (restart)
          {
            s_.restart_checkpoint = std::make_shared<core::Checkpoint>(s_.identity.read(prm, "Restart from", s_.restart));
            s_.restart_entry = prm.location("Restart from") + ": " + prm.qualified("Restart from") + " = '" +
                               prm.get("Restart from") + "'";
            for (const auto &file :
                 Snapshots::files_of(*s_.restart_checkpoint, std::filesystem::path(s_.restart).parent_path()))
              prm.keep_input_file(file);
          }
      }
    }

    /// One run of the scene: the parts it builds and the records it keeps,
    /// filled in by the named steps that ShpbScene::run calls in order.
    class ShpbRun
    {
    public:
      ShpbRun(ShpbSettings &settings, RunContext &ctx)
        : s_(settings)
        , ctx_(ctx)
        , S(ctx.summary)
        , with_specimen_(settings.source.source != "none")
      {}

      /// The specimen, the bars, the faces, the times and the coupled step.
      void build()
      {
        build_specimen();
        build_bars();
        place_faces();
        plan_times();
        couple();
      }
      void build_specimen();
      void build_bars();
      void place_faces();
      void plan_times();
      void couple();
      void open_series();
      void open_snapshots();
      void restore(const core::Checkpoint &checkpoint);
      void run_phases();
      void analyse_waves();
      void analyse_specimen();
      void report_failure_stages(const CrackReport &cracks);
      void report() const;

    private:
      void report_face_rest();
      /// Appends the checkpoint sampler to a phase: the last of its samplers,
      /// so that a checkpoint holds the state after all of a step's records.
      Phase with_checkpoints(Phase phase);
      void save_checkpoint() const;
      // The scene's own state in a checkpoint: the phase, the clocks, the
      // records the analysis reads, the counters the summary prints.
      template <class IO, class R>
      static void scene_state(IO &io, R &run);
      /// Where each bar face that touches the specimen is along x: the DEM
      /// wall of an FE face, every disk of a particle bar's end column.
      std::vector<std::vector<double>> face_positions() const;
      /// core::RunAborted when a face moved more than
      /// max_wall_travel_per_radius of the smallest particle radius in the
      /// step that ended at t.
      void check_face_travel(double t);
      void couple_directly();
      double step_bars(double dt);
      Phase bars_alone(const std::string &name, double until);
      Phase coupled_phase();
      Phase bars_in_contact(const std::string &name, double until, bool sample_contact);
      void record_dem(double t);
      void report_interfaces();
      void report_specimen_gauges(const CrackReport &crack_report);
      void report_elasticity(const CrackReport &crack_report);

      ShpbSettings &s_;
      RunContext &ctx_;
      io::Summary &S;
      const bool with_specimen_;

      // wall-clock seconds
      clock_type::time_point build_start_;
      double build_seconds_ = 0, dem_seconds_ = 0, bar_seconds_ = 0, coupling_seconds_ = 0, output_seconds_ = 0;

      // the parts
      grains::DiscSpecimen disc_;
      dem::Model *model_ = nullptr;
      Domain domain_; // the escape guard's, from the disc as built
      std::unique_ptr<RunGuard> guard_;
      RunGuard::State guard_state_; // in the checkpoint
      double thickness_ = 0, diameter_ = 0, flattening_ = 0;
      dem::Vec2 disc_centre_;
      std::unique_ptr<ShpbBar> incident_, transmitted_;
      unsigned gauge_a_ = 0, gauge_b_ = 0;
      std::size_t wall_in_ = 0, wall_out_ = 0;
      double incident_origin_x_ = 0, transmitted_origin_x_ = 0; // global x of the bars' x = 0 ends
      std::vector<dem::StrainGauge> specimen_gauges_;
      std::unique_ptr<coupling::SpecimenCoupling> coupled_;
      std::unique_ptr<fem::StrikerImpact> direct_;                   // FE bars in contact
      std::unique_ptr<dem::ParticleBarContact> direct_particles_;   // particle bars in contact
      double direct_dt_ = 0;

      // the phase reached (0 bars alone, 1 coupled or bars in contact, 2
      // bars alone with the faces released) and the clocks of the records
      // and checkpoints, all in a checkpoint
      std::uint32_t phase_ = 0;
      double next_dem_sample_ = 0, next_checkpoint_ = 0;
      std::vector<std::vector<double>> last_face_positions_; // at the last step's end
      double largest_face_travel_[2] = {0, 0};                // in one step, m
      bool restored_ = false;

      // the times
      double t_ = 0, t_arrival_ = 0, t_wake_ = 0, t_specimen_end_ = 0, t_end_ = 0;
      double dt_bars_ = 0, dt_coupled_ = 0;
      double incident_wave_energy_ = 0; // J, what the pulse sends into the incident bar

      // the records
      std::unique_ptr<UniformSampler> gauges_;
      io::TimeSeries *dem_series_ = nullptr, *sg_series_ = nullptr;
      std::vector<std::vector<double>> sg_strain_, sg_strain_xx_;
      std::vector<double> sg_time_, face_time_, force_in_, force_out_;
      std::size_t crack_counts_[4] = {0, 0, 0, 0};
      std::size_t cracks_seen_ = 0;
      std::unique_ptr<Snapshots> snapshots_;

      // the results
      analysis::ThreeWaveResult waves_;
      double interface_peak_ = std::nan(""), interface_peak_time_ = std::nan("");
    };

    /// The specimen, the bars and the coupled step, as the run makes them.
    void ShpbScene::check_before_run(RunContext &ctx)
    {
      ShpbRun run(s_, ctx);
      run.build();
    }

    void ShpbScene::run(RunContext &ctx)
    {
      ShpbRun run(s_, ctx);
      run.build();
      run.open_series();
      if (s_.restart_checkpoint)
        run.restore(*s_.restart_checkpoint);
      run.run_phases();
      run.analyse_waves();
      run.analyse_specimen();
      run.report();
    }

    void ShpbRun::build_specimen()
    {
      build_start_ = clock_type::now();
      if (with_specimen_)
        {
          dem::ModelOptions options;
          options.threads = ctx_.threads;
          options.loading_axis = 0.0; // bars along x
          options.local_damping = s_.integration.local_damping;
          disc_ = grains::make_disc_specimen(specimen_context(ctx_), s_.source, s_.recipe, options);
        }
      model_ = disc_.model.get();
      if (model_)
        domain_ = escape_domain(*model_, s_.integration.escape_margin);
      thickness_ = with_specimen_ ? model_->thickness() : s_.recipe.thickness();
      diameter_ = with_specimen_ ? disc_.diameter : 0.05;
      disc_centre_ = disc_.centre();
      flattening_ = s_.source.flattening_deg;
    }

    void ShpbRun::build_bars()
    {
      incident_ = make_shpb_bar(s_.incident, true, s_.pulse.pulse, thickness_, ctx_.threads);
      transmitted_ = make_shpb_bar(s_.transmitted, false, s_.pulse.pulse, thickness_, ctx_.threads);
      gauge_a_ = incident_->add_gauge("A", s_.gauges.incident_position, s_.gauges.lateral);
      gauge_b_ = transmitted_->add_gauge("B", s_.gauges.transmitted_position, s_.gauges.lateral);
      S.set("bars.cross_section", incident_->cross_section_description());
      incident_->report(S, "bars.incident");
      transmitted_->report(S, "bars.transmitted");
      S.set("pulse", s_.pulse.pulse->describe());
    }

    /// FE bar faces as DEM walls touching the outermost particles with no
    /// overlap (a particle bar's end disks touch them in the coupling), the
    /// specimen gauges, and the model's start state.
    void ShpbRun::place_faces()
    {
      if (with_specimen_)
        {
          auto face = [&](double x, double d, const std::string &name) {
            dem::WallSpec w;
            w.a = {x, -0.5 * d};
            w.b = {x, 0.5 * d};
            w.drive = dem::WallDrive::external;
            w.modulus = s_.wall_modulus;
            w.stiffness_ratio = s_.wall_ratio;
            w.friction = s_.wall_friction;
            w.name = name;
            return model_->add_wall(w);
          };
          if (!s_.incident.particles)
            {
              wall_in_ = face(disc_.x_min, s_.incident.diameter(), "incident face");
              wall_out_ = face(disc_.x_max, s_.transmitted.diameter(), "transmitted face");
            }
          incident_origin_x_ = disc_.x_min - incident_->length();
          transmitted_origin_x_ = disc_.x_max;
          if (flattening_ > 0)
            report_face_rest();
          for (const double x : s_.gauges.specimen.positions)
            specimen_gauges_.emplace_back(*model_, dem::Vec2{disc_centre_.x + x, disc_centre_.y},
                                          s_.gauges.specimen.radius);
          model_->compute_forces();
          model_->reset_energy_account();
        }
      else
        incident_origin_x_ = -incident_->length(); // the bars meet at x = 0 (a snapshot's frame)
      build_seconds_ = seconds_since(build_start_);
    }

    /// Which particles each face rests on. A packed flat is a row whose every
    /// disc touches the flat plane, so the face bears on the whole flat at
    /// once; a flat cut through a loaded disc is rough at the particle scale,
    /// and the face rests on the few that stand out, often at a corner where
    /// the disc's rim layer reaches the cut: the load then enters off the axis.
    void ShpbRun::report_face_rest()
    {
      const auto &p = model_->particles();
      double r_min = INFINITY;
      for (std::size_t i = 0; i < p.size(); ++i)
        r_min = std::min(r_min, p.radius[i]);
      const double touch_tolerance = 1e-3 * r_min; // a 1e-3 r_min overlap carries ~1e-3 of a contact's strength
      const double flat_half_width = 0.5 * diameter_ * std::sin(0.5 * flattening_ * M_PI / 180);
      for (const double side : {-1.0, 1.0})
        {
          const std::string name = side < 0 ? "incident" : "transmitted";
          const double plane = side < 0 ? disc_.x_min : disc_.x_max;
          std::size_t touching = 0;
          double y_lo = INFINITY, y_hi = -INFINITY;
          for (std::size_t i = 0; i < p.size(); ++i)
            if (std::abs(p.x[i] + side * p.radius[i] - plane) <= touch_tolerance)
              {
                ++touching;
                y_lo = std::min(y_lo, p.y[i] - disc_centre_.y);
                y_hi = std::max(y_hi, p.y[i] - disc_centre_.y);
              }
          const double span = y_hi - y_lo;
          S.set("specimen." + name + "_face_particles", touching);
          S.set("specimen." + name + "_face_contact_span_m", span);
          S.set("specimen." + name + "_face_contact_centre_y_m", 0.5 * (y_lo + y_hi));
          if (span < flat_half_width)
            std::cout << "shpb: warning: the " << name << " face rests on " << touching << " particle(s) spanning "
                      << span * 1e3 << " mm of its " << 2e3 * flat_half_width << " mm flat (at y = "
                      << 0.5e3 * (y_lo + y_hi)
                      << " mm): the flat is rough at the particle scale (a loaded disc cut at the flats), "
                      << "so the load enters through a few particles, not the flat; build the specimen "
                      << "(Specimen source/Source = build) to pack the flats" << std::endl;
        }
    }

    /// When the front reaches the specimen, when the DEM wakes, how long the
    /// specimen and then the bars alone run.
    void ShpbRun::plan_times()
    {
      t_arrival_ = incident_->length() / incident_->wave_speed();
      t_wake_ = std::max(0.0, t_arrival_ - s_.wake_margin);
      t_specimen_end_ = t_arrival_ + s_.specimen_time;
      // Gauges record the faces' history L/c later (the reflected wave of a
      // particle bar is a slower tensile one).
      t_end_ = t_specimen_end_ +
               std::max((incident_->length() - s_.gauges.incident_position) / incident_->slowest_wave_speed(),
                        s_.gauges.transmitted_position / transmitted_->slowest_wave_speed()) +
               2 * s_.sample_interval;
      dt_bars_ = std::min(incident_->stable_time_step(), transmitted_->stable_time_step());
      // The incident wave's energy, A / (rho c) times the integral of sigma^2.
      const fem::Pulse &pulse = *s_.pulse.pulse;
      const int samples = 4000;
      double integral = 0;
      for (int k = 0; k < samples; ++k)
        integral += std::pow(pulse.value((k + 0.5) * pulse.end_time() / samples), 2);
      const analysis::BarProperties bar = incident_->wave_properties();
      incident_wave_energy_ = integral * pulse.end_time() / samples * bar.area * bar.area / bar.impedance();
      S.set("bars.incident_wave_energy_J", incident_wave_energy_);
    }

    void ShpbRun::couple()
    {
      dt_coupled_ = dt_bars_;
      if (with_specimen_)
        {
          if (s_.incident.particles)
            {
              // the incident bar's x = length end and the transmitted bar's
              // x = 0 end just touch the disc, their axes on its axis
              using coupling::ParticleBarSpecimenCoupling;
              dem::ParticleBar &in = *incident_->particle_bar(), &out = *transmitted_->particle_bar();
              incident_origin_x_ = ParticleBarSpecimenCoupling::touching_origin_x(*model_, in, 1, 0.0);
              transmitted_origin_x_ = ParticleBarSpecimenCoupling::touching_origin_x(*model_, out, 0, 0.0);
              const std::vector<coupling::ParticleFaceLink> links{{&in, 1, {incident_origin_x_, 0.0}, "incident"},
                                                                  {&out, 0, {transmitted_origin_x_, 0.0}, "transmitted"}};
              coupled_ = std::make_unique<coupling::ParticleBarSpecimenCoupling>(
                *model_, links, coupling::InterfaceContactLaw{s_.wall_modulus, s_.wall_ratio, s_.wall_friction});
            }
          else
            coupled_ = std::make_unique<coupling::BarSpecimenCoupling>(
              *model_, std::vector<coupling::FaceLink>{{incident_->fe_bar(), 1, wall_in_, "incident"},
                                                       {transmitted_->fe_bar(), 0, wall_out_, "transmitted"}});
          const double stable = coupled_->stable_time_step();
          const double requested = s_.integration.time_step;
          if (requested > 0)
            {
              try
                {
                  coupled_->check_time_step(requested);
                }
              catch (const core::InputError &e)
                {
                  throw core::InputError(s_.integration.time_step_setting + ": " + e.what());
                }
              dt_coupled_ = requested;
            }
          else
            dt_coupled_ = stable;
          S.set("integration.local_damping", s_.integration.local_damping);
          S.set("time_step.coupled_s", dt_coupled_);
          S.set("time_step.stable_s", stable);
          S.set("time_step.limited_by", coupled_->stable_time_step_limiter());
        }
      S.set("time_step.bars_s", dt_bars_);
      S.set("time.incident_front_at_specimen_s", t_arrival_);
      S.set("time.end_s", t_end_);
      std::cout << "shpb: "
                << (with_specimen_ ? std::to_string(model_->particles().size()) + " particles in " +
                                       std::to_string(disc_.grains) + " grains (paper " +
                                       with_thousands(paper::test1::particles) + " in " +
                                       with_thousands(paper::test1::grains) + ")"
                                   : "no specimen")
                << "; bar step " << dt_bars_ << " s, coupled step " << dt_coupled_
                << " s; front reaches the specimen at " << t_arrival_ * 1e6 << " us; end " << t_end_ * 1e6 << " us"
                << std::endl;
    }

    void ShpbRun::open_series()
    {
      auto &gauge_series = ctx_.results.create_series("gauges", {{"time", "s"}, {"A", "1"}, {"B", "1"}});
      gauges_ = std::make_unique<UniformSampler>(gauge_series, s_.sample_interval);
      open_snapshots();
      if (!with_specimen_)
        return;
      dem_series_ = &ctx_.results.create_series("dem", {{"time", "s"},
                                                        {"time_from_arrival", "s"},
                                                        {"force_incident_face", "N"},
                                                        {"force_transmitted_face", "N"},
                                                        {"face_stress", "Pa"},
                                                        {"kinetic_translational", "J"},
                                                        {"kinetic_rotational", "J"},
                                                        {"strain_linear", "J"},
                                                        {"strain_bond", "J"},
                                                        {"slip_work", "J"},
                                                        {"damping_work", "J"},
                                                        {"broken_bond_energy", "J"},
                                                        {"work_incident_face", "J"},
                                                        {"work_transmitted_face", "J"},
                                                        {"energy_residual", "J"},
                                                        {"cracks_ig_tension", "1"},
                                                        {"cracks_ig_shear", "1"},
                                                        {"cracks_tg_tension", "1"},
                                                        {"cracks_tg_shear", "1"}});
      std::vector<io::TimeSeries::Column> sg{{"time_from_arrival", "s"}};
      for (std::size_t g = 0; g < specimen_gauges_.size(); ++g)
        sg.push_back({"SG" + std::to_string(g + 1) + "_eps_yy", "1"});
      for (std::size_t g = 0; g < specimen_gauges_.size(); ++g)
        sg.push_back({"SG" + std::to_string(g + 1) + "_eps_xx", "1"});
      sg_series_ = &ctx_.results.create_series("specimen_gauges", sg);
      sg_strain_.resize(specimen_gauges_.size());
      sg_strain_xx_.resize(specimen_gauges_.size());
    }

    /// The snapshot series on the clock of the front's arrival: the disc's
    /// particles and cracks (their crack times on that clock too) and both
    /// bars, each at its place along x.
    void ShpbRun::open_snapshots()
    {
      snapshots_ = std::make_unique<Snapshots>(s_.snapshots, ctx_.output_folder);
      if (with_specimen_)
        add_dem_series(*snapshots_, *model_, t_wake_ - t_arrival_);
      snapshots_->add_series("incident_bar", [this](const std::string &path, double t) {
        incident_->write_snapshot(path, incident_origin_x_, t);
      });
      snapshots_->add_series("transmitted_bar", [this](const std::string &path, double t) {
        transmitted_->write_snapshot(path, transmitted_origin_x_, t);
      });
    }

    /// Bars alone until the front nears the specimen; the bars and the disc
    /// coupled (or the bars in direct contact) while the specimen is
    /// simulated; then bars alone until the gauges have seen the faces'
    /// history (the faces are released: what they do from then on reaches
    /// the gauges only after the analysed record).
    void ShpbRun::run_phases()
    {
      // A restart enters the phase its checkpoint was taken in; what a run
      // does on entering a phase it has already entered is in the state.
      const std::uint32_t from = phase_;
      TimeLoop loop(ctx_, "shpb", t_end_, t_);
      loop.add_sampler([this](double t) {
        gauges_->add(t, {incident_->gauge_strain(gauge_a_), transmitted_->gauge_strain(gauge_b_)});
      });
      loop.add_sampler([this](double t) { snapshots_->sample(t - t_arrival_); });
      auto t0 = clock_type::now();
      if (!restored_)
        {
          incident_->set_time_step(dt_bars_);
          transmitted_->set_time_step(dt_bars_);
          incident_->initialize(0.0);
          transmitted_->initialize(0.0);
          gauges_->add(0.0, {incident_->gauge_strain(gauge_a_), transmitted_->gauge_strain(gauge_b_)});
          if (s_.checkpoint_interval > 0)
            next_checkpoint_ = s_.checkpoint_interval;
        }
      if (from == 0)
        loop.run(with_checkpoints(bars_alone("bars alone", with_specimen_ ? t_wake_ : 0.0)));
      bar_seconds_ += seconds_since(t0);

      if (with_specimen_)
        {
          if (from < 1)
            {
              phase_ = 1;
              incident_->set_time_step(dt_coupled_);
              transmitted_->set_time_step(dt_coupled_);
              next_dem_sample_ = t_;
              last_face_positions_ = face_positions();
            }
          if (from <= 1)
            {
              const PhaseTiming timing = loop.run(with_checkpoints(coupled_phase()));
              output_seconds_ += timing.sampling;
              const double coupled_seconds = timing.wall - timing.sampling;
              dem_seconds_ = coupled_->timing().dem;
              bar_seconds_ += coupled_->timing().bars;
              coupling_seconds_ = std::max(0.0, coupled_seconds - coupled_->timing().dem - coupled_->timing().bars);
            }
          phase_ = 2;
          bar_seconds_ += loop.run(with_checkpoints(bars_alone("bars alone (faces released)", t_end_))).wall;
          RunGuard::report(S, guard_state_, domain_);
        }
      else
        {
          couple_directly();
          bar_seconds_ += loop.run(bars_in_contact("bars in contact", t_specimen_end_, true)).wall;
          bar_seconds_ += loop.run(bars_in_contact("bars in contact (past the analysed record)", t_end_, false)).wall;
        }
    }

    Phase ShpbRun::with_checkpoints(Phase phase)
    {
      if (s_.checkpoint_interval > 0)
        phase.samplers.push_back([this](double t) {
          if (t >= next_checkpoint_)
            {
              next_checkpoint_ += s_.checkpoint_interval;
              save_checkpoint();
            }
        });
      return phase;
    }

    template <class IO, class R>
    void ShpbRun::scene_state(IO &io, R &run)
    {
      io.pod(run.phase_), io.pod(run.t_), io.pod(run.next_dem_sample_), io.pod(run.next_checkpoint_);
      std::uint64_t gauges = run.sg_strain_.size(), faces = run.last_face_positions_.size();
      io.pod(gauges), io.pod(faces);
      if constexpr (!std::is_const_v<R>)
        run.sg_strain_.resize(gauges), run.sg_strain_xx_.resize(gauges), run.last_face_positions_.resize(faces);
      for (std::uint64_t g = 0; g < gauges; ++g)
        io.vec(run.sg_strain_[g]), io.vec(run.sg_strain_xx_[g]);
      for (std::uint64_t f = 0; f < faces; ++f)
        io.vec(run.last_face_positions_[f]);
      io.vec(run.sg_time_), io.vec(run.face_time_), io.vec(run.force_in_), io.vec(run.force_out_);
      io.pod(run.crack_counts_), io.pod(run.cracks_seen_);
      io.pod(run.largest_face_travel_);
      io.pod(run.guard_state_);
    }

    void ShpbRun::save_checkpoint() const
    {
      core::CheckpointHeader counts = model_->checkpoint_header("shpb");
      counts.time = t_; // the scene's clock (the DEM's starts when the disc wakes)
      core::Checkpoint c = s_.identity.new_checkpoint(counts);
      c.add("dem", model_->checkpoint_state());
      core::BinaryWriter w;
      scene_state(w, *this);
      gauges_->save_state(w);
      incident_->save_state(w);
      transmitted_->save_state(w);
      coupled_->save_state(w);
      c.add("scene", w.bytes());
      snapshots_->save(c);
      core::write_checkpoint((ctx_.output_folder / "dem_checkpoint.bin").string(), c);
    }

    /// Continues the run the checkpoint holds on the specimen and bars built
    /// again: the DEM state, the bars', the coupling's, the records and the
    /// clocks.
    void ShpbRun::restore(const core::Checkpoint &checkpoint)
    {
      core::BinaryReader r = restore_dem_state(checkpoint, *model_, s_.restart_entry, "this specimen");
      scene_state(r, *this);
      if (sg_strain_.size() != specimen_gauges_.size())
        throw core::InputError(s_.restart_entry + ": a checkpoint of " + std::to_string(specimen_gauges_.size()) +
                               " specimen gauges, but it holds " + std::to_string(sg_strain_.size()));
      gauges_->restore_state(r);
      incident_->restore_state(r);
      transmitted_->restore_state(r);
      coupled_->restore_state(r);
      r.expect_end();
      snapshots_->restore(checkpoint, std::filesystem::path(s_.restart).parent_path());
      restored_ = true;
      S.set("restart.from", s_.restart);
      S.set("restart.time_s", t_);
    }

    double ShpbRun::step_bars(double dt)
    {
      incident_->set_time_step(dt);
      transmitted_->set_time_step(dt);
      incident_->step();
      transmitted_->step();
      return t_ += dt;
    }

    Phase ShpbRun::bars_alone(const std::string &name, double until)
    {
      Phase phase;
      phase.name = name;
      phase.goes_on = [until](double t) { return t < until - 1e-15; };
      phase.planned_end = until;
      phase.step = [this, until] { return step_bars(std::min(dt_bars_, until - t_)); };
      phase.samplers = {[this](double) { ctx_.results.flush_if_due(); }};
      return phase;
    }

    Phase ShpbRun::coupled_phase()
    {
      Phase phase;
      phase.name = "bars and disc coupled";
      phase.goes_on = [this](double t) { return t < t_specimen_end_ - 1e-15; };
      phase.planned_end = t_specimen_end_;
      phase.step = [this] {
        coupled_->step(dt_coupled_);
        return t_ += dt_coupled_;
      };
      // The clock of the DEM rows is the run's own member, so that a
      // checkpoint holds it.
      // Both couplings pass the step to the bars' kicks and drifts at every
      // step, so the coupled step may follow the stable step down as the
      // disc's contacts stiffen it; a restarted run continues at the step the
      // guard had taken.
      const bool follows = !(s_.integration.time_step > 0);
      if (follows && guard_state_.changes > 0)
        dt_coupled_ = guard_state_.smallest;
      guard_ = std::make_unique<RunGuard>(
        *model_, s_.integration, domain_, dt_coupled_, guard_state_,
        RunGuard::StepSource{[this] { return coupled_->stable_time_step(); },
                             [this] { return coupled_->stable_time_step_limiter(); }, follows, "the coupled step",
                             "lower Integration/Time step, or set it to 0 (the stable step, followed down as it "
                             "falls)"});
      phase.samplers = {[this](double t) { check_face_travel(t); },
                        [this](double t) { (*guard_)(t); },
                        [this](double t) {
                          if (t >= next_dem_sample_)
                            {
                              next_dem_sample_ += s_.dem_interval;
                              record_dem(t);
                            }
                        },
                        [this](double) { ctx_.results.flush_if_due(); }};
      // the cracks so far, beside the flushed series, and the guards' counts
      phase.on_abort = [this] {
        model_->write_cracks(ctx_.results);
        guard_->report(S);
      };
      return phase;
    }

    /// Bars in direct contact: the incident bar's specimen end meets the
    /// transmitted bar's through a penalty contact.
    void ShpbRun::couple_directly()
    {
      if (s_.incident.particles)
        {
          // the bars' own contacts: the lattice pair's contact part without its bond
          dem::ParticleBar &in = *incident_->particle_bar();
          direct_particles_ = std::make_unique<dem::ParticleBarContact>(in, *transmitted_->particle_bar(),
                                                                       in.settings().contact_modulus);
          direct_dt_ = std::min(dt_bars_, direct_particles_->stable_time_step());
          direct_particles_->set_time_step(direct_dt_); // the bars are initialised and at rest
          return;
        }
      fem::Bar &incident = *incident_->fe_bar();
      const double k =
        s_.bar_contact_factor * incident.settings().youngs_modulus * incident.area() / incident.cell_size()[0];
      direct_ = std::make_unique<fem::StrikerImpact>(incident, *transmitted_->fe_bar(), 0.0, k);
      S.set("bar_contact.stiffness_N_per_m", k);
      direct_dt_ = std::min(dt_bars_, 0.9 * direct_->critical_time_step());
      direct_->set_time_step(direct_dt_);
      direct_->initialize(0.0);
    }

    /// The contact's force is recorded as both faces' while `sample_contact`.
    Phase ShpbRun::bars_in_contact(const std::string &name, double until, bool sample_contact)
    {
      Phase phase;
      phase.name = name;
      phase.goes_on = [until](double t) { return t < until - 1e-15; };
      phase.planned_end = until;
      phase.step = [this] {
        if (direct_particles_)
          direct_particles_->step();
        else
          direct_->step();
        return t_ += direct_dt_;
      };
      if (sample_contact)
        phase.samplers.push_back(every_interval(0.0, s_.dem_interval, [this](double t) {
          face_time_.push_back(t - t_arrival_);
          const double f = direct_particles_ ? direct_particles_->force() : direct_->contact_force();
          force_in_.push_back(f);
          force_out_.push_back(f);
        }));
      phase.samplers.push_back([this](double) { ctx_.results.flush_if_due(); });
      return phase;
    }

    std::vector<std::vector<double>> ShpbRun::face_positions() const
    {
      std::vector<std::vector<double>> out;
      if (!s_.incident.particles)
        return {{model_->wall_offset(wall_in_).x}, {model_->wall_offset(wall_out_).x}};
      for (const auto &[bar, end] : {std::pair{incident_.get(), 1u}, std::pair{transmitted_.get(), 0u}})
        {
          const dem::ParticleBar &b = *bar->particle_bar();
          const unsigned column = end == 0 ? 0 : b.columns() - 1;
          std::vector<double> x(b.rows());
          for (unsigned j = 0; j < b.rows(); ++j)
            x[j] = b.ux()[b.index(column, j)];
          out.push_back(std::move(x));
        }
      return out;
    }

    void ShpbRun::check_face_travel(double t)
    {
      std::vector<std::vector<double>> now = face_positions();
      const double radius = smallest_radius(*model_), limit = max_wall_travel_per_radius * radius;
      for (std::size_t k = 0; k < now.size(); ++k)
        {
          double travel = 0;
          for (std::size_t i = 0; i < now[k].size(); ++i)
            travel = std::max(travel, std::abs(now[k][i] - last_face_positions_[k][i]));
          largest_face_travel_[k] = std::max(largest_face_travel_[k], travel);
          if (!(travel <= limit))
            throw core::RunAborted(
              std::string("the ") + (k == 0 ? "incident" : "transmitted") + " bar's face moved " +
              core::message_number(travel) + " m in the step of " + core::message_number(dt_coupled_) +
              " s that ended at t = " + core::message_number(t) + " s, more than the limit of " +
              core::message_number(limit) + " m (" + core::message_number(max_wall_travel_per_radius) +
              " of the smallest particle radius, " + core::message_number(radius) +
              " m): the bar drives the specimen faster than its contacts resolve; lower the Pulse amplitude "
              "or Integration/Time step");
        }
      last_face_positions_ = std::move(now);
    }

    void ShpbRun::record_dem(double t)
    {
      const auto e = model_->energies();
      const auto &cracks = model_->cracks();
      for (; cracks_seen_ < cracks.size(); ++cracks_seen_)
        ++crack_counts_[(cracks[cracks_seen_].transgranular ? 2 : 0) + (cracks[cracks_seen_].shear ? 1 : 0)];
      const double f_in = -coupled_->interfaces()[0].force, f_out = coupled_->interfaces()[1].force;
      const double residual = e.residual();
      check_dem_state(e, std::isfinite(f_in) && std::isfinite(f_out), s_.integration.energy_growth_limit, t,
                      1e-3 * incident_wave_energy_);
      // the faces' forces as eq. 3 reads the bars' (2 P / (pi D t), P their mean)
      const double face_stress = (f_in + f_out) / (M_PI * diameter_ * thickness_);
      dem_series_->append({t, t - t_arrival_, f_in, f_out, face_stress, e.kinetic_translational, e.kinetic_rotational,
                           e.strain_linear, e.strain_bond, e.slip_work, e.local_damping_work + e.viscous_damping_work,
                           e.broken_bond_energy, coupled_->work_on_specimen(0), coupled_->work_on_specimen(1), residual,
                           double(crack_counts_[0]), double(crack_counts_[1]), double(crack_counts_[2]),
                           double(crack_counts_[3])});
      std::vector<double> row{t - t_arrival_};
      for (std::size_t g = 0; g < specimen_gauges_.size(); ++g)
        {
          const auto eps = specimen_gauges_[g].strain(*model_);
          sg_strain_[g].push_back(eps[1]);
          sg_strain_xx_[g].push_back(eps[0]);
          row.push_back(eps[1]);
        }
      for (std::size_t g = 0; g < specimen_gauges_.size(); ++g)
        row.push_back(sg_strain_xx_[g].back());
      sg_series_->append(row);
      sg_time_.push_back(t - t_arrival_);
      face_time_.push_back(t - t_arrival_);
      force_in_.push_back(f_in);
      force_out_.push_back(f_out);
    }

    /// The three-wave analysis of the bar gauges, and the same stress from
    /// the faces' own forces.
    void ShpbRun::analyse_waves()
    {
      const auto t0 = clock_type::now();
      analysis::GaugeRecord record{gauges_->times(), gauges_->column(0), gauges_->column(1)};
      analysis::ThreeWaveSetup &setup = s_.setup;
      setup.incident_bar = incident_->wave_properties();
      setup.transmitted_bar = transmitted_->wave_properties();
      setup.gauge_a_to_specimen = incident_->length() - s_.gauges.incident_position;
      setup.gauge_b_to_specimen = s_.gauges.transmitted_position;
      setup.specimen_diameter = diameter_;
      setup.specimen_thickness = thickness_;
      if (with_specimen_)
        setup.specimen_present_until = t_specimen_end_;
      waves_ = analysis::analyse_three_waves(record, setup);
      analysis::write_three_wave(waves_, ctx_.results, S);

      if (!face_time_.empty())
        {
          double peak = 0, at = 0;
          for (std::size_t i = 0; i < face_time_.size(); ++i)
            {
              const double stress = (force_in_[i] + force_out_[i]) / (M_PI * diameter_ * thickness_);
              if (stress > peak)
                peak = stress, at = face_time_[i];
            }
          S.set("interface.peak_tensile_stress_Pa", peak);
          interface_peak_ = peak, interface_peak_time_ = at;
          S.set("interface.time_of_peak_s", at);
          // Two measurements of one quantity: the gauges' three-wave peak and
          // the faces' own forces.
          S.set("interface.peak_relative_difference_to_three_wave",
                peak > 0 ? (waves_.dynamic_tensile_strength - peak) / peak : std::nan(""));
          // The transmitted face alone against the transmitted bar's gauge
          // (the one-wave analysis): no reflected wave enters either.
          const double out_peak = 2 * *std::max_element(force_out_.begin(), force_out_.end()) /
                                  (M_PI * diameter_ * thickness_);
          S.set("interface.transmitted_face_peak_stress_Pa", out_peak);
          S.set("interface.one_wave_relative_difference",
                out_peak > 0 ? (waves_.one_wave_strength - out_peak) / out_peak : std::nan(""));
        }
      output_seconds_ += seconds_since(t0);
    }

    void ShpbRun::analyse_specimen()
    {
      if (!with_specimen_)
        return;
      const auto t0 = clock_type::now();
      report_interfaces();
      report_energies(S, model_->energies());
      ctx_.results.write_scalar("/dem/clock_start_s", t_wake_, "s"); // DEM time 0 in the scene's time
      // Crack times from the front's arrival (the DEM's clock starts at t_wake).
      const auto crack_report = report_cracks_and_fragments(ctx_, *model_, disc_, s_.crack_pattern,
                                                            t_wake_ - t_arrival_, s_.specimen_time, s_.dem_interval);
      report_specimen_gauges(crack_report);
      report_elasticity(crack_report);
      report_failure_stages(crack_report);
      output_seconds_ += seconds_since(t0);
    }

    /// The paper's five stage points (doc/model.md 4) from the crack times
    /// and the three-wave stress, both on the clock of the front's arrival;
    /// the crack rate they are read from goes to run.h5.
    void ShpbRun::report_failure_stages(const CrackReport &cracks)
    {
      const analysis::FailureStageRule rule;
      const auto stages = analysis::find_failure_stages(cracks.times, waves_.time, waves_.tensile_stress, rule);
      S.set("stages.rule", "A: 1 % of the cracks; B: crack rate up through 20 % of its peak; C: its peak; D: down "
                           "through 50 % after it; E: stress down through 10 % of its peak after it; rate in 2 us "
                           "windows");
      const std::pair<const char *, double> points[] = {{"stages.a_initiation_s", stages.initiation},
                                                        {"stages.b_propagation_s", stages.propagation},
                                                        {"stages.c_coalescence_s", stages.coalescence},
                                                        {"stages.d_branching_s", stages.branching},
                                                        {"stages.e_crushing_s", stages.crushing}};
      for (const auto &[key, value] : points)
        if (std::isfinite(value))
          S.set(key, value);
      if (std::isfinite(stages.peak_crack_rate))
        S.set("stages.peak_crack_rate_per_s", stages.peak_crack_rate);
      if (!stages.missing.empty())
        S.set("stages.missing", stages.missing);
      if (cracks.times.empty())
        return;
      ctx_.results.write_vector("/dem/crack_rate/time", stages.rate_time, "s");
      ctx_.results.write_vector("/dem/crack_rate/rate", stages.rate, "1/s");
      // The orientation of the cracks so far at each stage point, by type,
      // per 10 degrees from the loading axis (the paper's Fig. 14 roses).
      const auto &records = model_->cracks();
      const char *type_name[] = {"ig_tension", "ig_shear", "tg_tension", "tg_shear"};
      const std::pair<const char *, double> at[] = {{"A", stages.initiation},  {"B", stages.propagation},
                                                    {"C", stages.coalescence}, {"D", stages.branching},
                                                    {"E", stages.crushing}};
      for (const auto &[name, time] : at)
        {
          if (!std::isfinite(time))
            continue;
          std::vector<std::vector<double>> rose(4, std::vector<double>(18, 0.0));
          for (std::size_t k = 0; k < records.size(); ++k)
            if (cracks.times[k] <= time)
              rose[2 * records[k].transgranular + records[k].shear]
                  [std::min<std::size_t>(17, std::size_t(records[k].angle / 10.0))] += 1;
          const std::string group = std::string("/dem/stages/") + name;
          ctx_.results.write_scalar(group + "/time", time, "s");
          for (int type = 0; type < 4; ++type)
            ctx_.results.write_vector(group + "/orientation_" + type_name[type], rose[type],
                                      "cracks per 10 degrees from the loading axis");
        }
    }

    /// Work and impulse each bar face passed into the specimen, as the bar's
    /// face motion and as the DEM wall's account measure them.
    void ShpbRun::report_interfaces()
    {
      const auto &r = coupled_->interfaces();
      for (std::size_t k = 0; k < r.size(); ++k)
        {
          const std::string key = "interface." + coupled_->link_name(k);
          S.set(key + ".work_into_specimen_bar_side_J", -r[k].work_bar_side);
          S.set(key + ".work_into_specimen_dem_side_J", r[k].work_dem_side);
          S.set(key + ".impulse_into_specimen_bar_side_N_s", -r[k].impulse_on_bar);
          S.set(key + ".impulse_into_specimen_dem_side_N_s", r[k].impulse_on_dem);
          // the bar side's work = the DEM side's + what the contacts hold or dissipated
          const double held = coupled_->interface_energy_total(k), bar_side = -r[k].work_bar_side;
          if (s_.incident.particles)
            S.set(key + ".contact_energy_J", held);
          S.set(key + ".work_mismatch_relative",
                bar_side != 0 ? (bar_side - r[k].work_dem_side - held) / std::abs(bar_side) : 0.0);
          S.set(key + ".largest_step_travel_m", largest_face_travel_[k]);
          S.set(key + ".largest_step_travel_per_smallest_radius", largest_face_travel_[k] / smallest_radius(*model_));
          S.set(key + ".impulse_mismatch_relative",
                r[k].impulse_on_bar != 0 ? (r[k].impulse_on_dem + r[k].impulse_on_bar) / std::abs(r[k].impulse_on_bar)
                                         : 0.0);
        }
    }

    /// Rupture times as the lab reads them off the gauges' own signals, the
    /// crack velocity SG1 -> SG2, and what the lab gauge cannot see: the
    /// first tensile crack inside each gauge circle, the crack's true
    /// arrival, and the first bond of the macro crack (the one the disc split
    /// along) there.
    void ShpbRun::report_specimen_gauges(const CrackReport &crack_report)
    {
      std::vector<double> disc_stress;
      for (std::size_t i = 0; i < face_time_.size(); ++i)
        disc_stress.push_back((force_in_[i] + force_out_[i]) / (M_PI * diameter_ * thickness_));
      const auto &cracks = model_->cracks();
      const std::vector<double> &ct = crack_report.times;
      const SpecimenGaugePlaces &places = s_.gauges.specimen;
      const std::vector<double> &gauge_x = places.positions; // from the disc centre
      const auto rupture =
        analysis::write_specimen_gauge_ruptures(S, gauge_x, sg_time_, sg_strain_, disc_stress, s_.gauges.rupture);
      const auto first_inside_gauges = [&](const std::vector<std::size_t> &which) {
        std::vector<double> first(specimen_gauges_.size(), INFINITY);
        for (const std::size_t k : which)
          for (std::size_t g = 0; g < specimen_gauges_.size(); ++g)
            if (std::hypot(cracks[k].x - specimen_gauges_[g].centre().x,
                           cracks[k].y - specimen_gauges_[g].centre().y) < places.radius)
              first[g] = std::min(first[g], ct[k]);
        return first;
      };
      std::vector<std::size_t> tensile;
      for (std::size_t k = 0; k < cracks.size(); ++k)
        if (!cracks[k].shear)
          tensile.push_back(k);
      const auto first_crack = first_inside_gauges(tensile);
      const auto macro_arrival = first_inside_gauges(crack_report.macro_crack.members);
      std::string early_gauges;
      for (std::size_t g = 0; g < rupture.size(); ++g)
        {
          const std::string key = "specimen_gauges.SG" + std::to_string(g + 1) + ".";
          S.set(key + "first_crack_time_s", std::isfinite(first_crack[g]) ? first_crack[g] : std::nan(""));
          if (crack_report.macro_crack.found)
            S.set(key + "macro_crack_arrival_s", std::isfinite(macro_arrival[g]) ? macro_arrival[g] : std::nan(""));
          // A crack's own strain field runs ahead of it: allow the time a
          // crack at 1000 m/s (the paper's speed) takes to cross the circle.
          const double lead = places.radius / 1000.0;
          if (std::isfinite(rupture[g]) && !(first_crack[g] <= rupture[g] + lead))
            early_gauges += (early_gauges.empty() ? "SG" : ", SG") + std::to_string(g + 1);
        }
      if (!early_gauges.empty())
        {
          const std::string warning =
            early_gauges + " left their elastic response while no bond inside had broken: a crack outside the "
                           "gauge circle, or the disc's own nonlinearity, raised the strain; the rupture times "
                           "and crack velocity then do not time a crack crossing the gauge";
          S.set("specimen_gauges.warning", warning);
          std::cout << "shpb: warning: " << warning << std::endl;
        }
      if (rupture.size() >= 2)
        {
          S.set("crack_velocity_from_first_cracks_m_per_s",
                analysis::crack_velocity(gauge_x[1] - gauge_x[0], first_crack[0], first_crack[1]));
          if (crack_report.macro_crack.found)
            S.set("crack_velocity_from_macro_crack_m_per_s",
                  analysis::crack_velocity(gauge_x[1] - gauge_x[0], macro_arrival[0], macro_arrival[1]));
        }
    }

    /// The disc's elastic constants from each gauge on the axis: the loading
    /// before the splitting crack starts and before the peak, where the
    /// faces' forces agree (|eta| within the equilibrium tolerance), as the
    /// static disc solution assumes.
    void ShpbRun::report_elasticity(const CrackReport &crack_report)
    {
      const analysis::ForcePeak peak =
        analysis::peak_force_sum(face_time_, force_in_, force_out_, crack_report.splitting_initiation_time);
      std::vector<std::size_t> window;
      if (peak.found)
        {
          analysis::EquilibriumLimits limits;
          limits.tolerance = s_.setup.equilibrium_tolerance;
          limits.from = 0;
          limits.until = face_time_[peak.index];
          limits.low = 0.1 * peak.force_sum;
          window = analysis::equilibrium_samples(face_time_, force_in_, force_out_, limits);
        }
      const SpecimenGaugePlaces &places = s_.gauges.specimen;
      const auto fit = report_gauge_elasticity(
        S, disc_gauge_stress(places.positions, places.radius, diameter_, thickness_, flattening_), window, force_in_,
        force_out_, sg_strain_xx_, sg_strain_);
      if (fit.measured)
        std::cout << "shpb: disc elastic modulus " << fit.modulus / 1e9 << " GPa, Poisson's ratio " << fit.poisson
                  << " (SG1, " << fit.samples << " samples in equilibrium before cracking; "
                  << "the strain rate uses E_s = " << s_.setup.static_modulus / 1e9 << " GPa)" << std::endl;
    }

    /// The paper's Test 1 beside the run (doc/model.md 5), the wall times,
    /// and the console lines.
    void ShpbRun::report() const
    {
      namespace test1 = paper::test1;
      S.set("paper_test1.dynamic_tensile_strength_Pa", test1::strength);
      S.set("paper_test1.time_of_peak_s", test1::time_of_peak);
      S.set("paper_test1.stress_rate_secant_Pa_per_s", test1::stress_rate);
      S.set("paper_test1.strain_rate_secant_per_s", test1::strain_rate);
      S.set("paper_test1.equilibrium_window_xi_s", std::vector<double>{test1::xi_window_start, test1::xi_window_end});
      S.set("paper_test1.crack_velocity_m_per_s", test1::crack_velocity);
      S.set("paper_test1.particles", test1::particles);
      S.set("paper_test1.grains", test1::grains);
      S.set("fields.snapshots", std::size_t(snapshots_->taken()));
      S.set("wall_time_s.specimen_build", build_seconds_);
      S.set("wall_time_s.dem", dem_seconds_);
      S.set("wall_time_s.bars", bar_seconds_);
      S.set("wall_time_s.coupling", coupling_seconds_);
      S.set("wall_time_s.output_and_analysis", output_seconds_);
      incident_->report(S, "bars.incident"); // with the steps made
      transmitted_->report(S, "bars.transmitted");
      const double tolerance = s_.setup.equilibrium_tolerance;
      std::cout << "shpb: peak tensile stress " << waves_.dynamic_tensile_strength / 1e6 << " MPa at "
                << waves_.time_of_peak * 1e6 << " us (paper " << test1::strength / 1e6 << " MPa at "
                << test1::time_of_peak * 1e6 << " us); as peak over time of peak (the paper's eqs. 4-5) "
                << "stress rate " << waves_.stress_rate_secant / 1e9 << " GPa/s (" << test1::stress_rate / 1e9
                << "), strain rate " << waves_.strain_rate_secant << " /s (" << test1::strain_rate
                << "); by the 10-90 % fit " << waves_.stress_rate_fit / 1e9 << " GPa/s, " << waves_.strain_rate
                << " /s" << std::endl;
      if (std::isfinite(waves_.xi_window_start))
        std::cout << "shpb: at the peak the faces agree: |xi| <= " << 100 * tolerance << " % over "
                  << waves_.xi_window_start * 1e6 << "-" << waves_.xi_window_end * 1e6 << " us (paper "
                  << test1::xi_window_start * 1e6 << "-" << test1::xi_window_end * 1e6 << " us)" << std::endl;
      else
        std::cout << "shpb: at the peak the faces disagree (|xi| above " << 100 * tolerance
                  << " %): the strength was not measured in equilibrium" << std::endl;
      if (!waves_.warning.empty())
        std::cout << "shpb: warning: " << waves_.warning << std::endl;
      if (waves_.waves_overlap && std::isfinite(interface_peak_))
        std::cout << "shpb: the bar-gauge figures above are unreliable; the faces' own forces give a peak of "
                  << interface_peak_ / 1e6 << " MPa at " << interface_peak_time_ * 1e6
                  << " us (summary: interface.peak_tensile_stress_Pa)" << std::endl;
    }
  } // namespace

  std::unique_ptr<Scene> make_shpb_scene()
  {
    return std::make_unique<ShpbScene>();
  }
} // namespace kolsky::scenes
