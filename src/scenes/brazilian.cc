// The static platen tests of the grain-based rock, with no bars: the
// Brazilian test of the disc (the paper's 13.3 MPa) and the uniaxial
// compression of a block (its E = 42.3 GPa, nu = 0.21 and 129.6 MPa), the
// calibration counterparts of the SHPB scene.
#include <kolsky/core/input_error.h>
#include <kolsky/dem/measurement.h>
#include <kolsky/scenes/brazilian.h>
#include <kolsky/scenes/disc_specimen.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <numeric>

namespace kolsky::scenes
{
  namespace
  {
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

    class PlatenTestScene : public Scene
    {
    public:
      explicit PlatenTestScene(PlatenTest test)
        : test_(test)
      {}

      void declare_parameters(core::ParameterSet &prm) const override
      {
        grains::SpecimenSource::declare(prm, "build|file", "");
        grains::SpecimenRecipe::declare(prm);
        {
          auto s = prm.subsection("Platens");
          prm.declare("Velocity", "0.05", Double(0),
                      "Speed of each platen towards the specimen's centre, m/s (the specimen closes at twice this). "
                      "Quasi-static when the time to the peak is many P-wave transits of the specimen (about 9 us "
                      "across 50 mm of granite): the summary's equilibrium factor and kinetic share at the peak say "
                      "whether it was.");
          prm.declare("Modulus", "210e9", Double(0), "E of the particle-platen contacts: k_n = 2 t E (PFC rule with L = R), Pa.");
          prm.declare("Stiffness ratio", "2.5", Double(0), "k_n / k_s of the particle-platen contacts.");
          prm.declare("Friction", "0.3", Double(0),
                      "Friction coefficient between particles and platens. Dry steel on rock (the paper's platens "
                      "had no bearing strips) is about 0.2-0.5; with 0 a plain disc sits in neutral equilibrium "
                      "between the platens and, once a rim particle under one of them breaks, slides sideways "
                      "instead of seating.");
        }
        {
          auto s = prm.subsection("Integration");
          prm.declare("Time step", "0", Double(0), "dt, s; 0 takes the stable step. A larger one than stable is refused.");
          prm.declare("Local damping", "0.7", Double(0, 1),
                      "PFC local damping alpha: quasi-static loading (PFC's customary 0.7); its work is accounted "
                      "in the energy balance.");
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
          prm.declare("Energy growth limit", "0.05", Double(0),
                      "Stop with an error when the energy balance residual exceeds this fraction of the input work "
                      "(a numerical blow-up).");
        }
        {
          auto s = prm.subsection("Gauges");
          prm.declare("Specimen gauge positions", "0, 0.0125, -0.0125", List(Double()),
                      "x of the specimen gauges SG1, SG2, ... on the loading axis (specimen centre at 0), m; SG1 "
                      "gives the specimen's E and nu.");
          prm.declare("Specimen gauge radius", "2e-3", Double(0), "Radius of each gauge's measurement circle, m.");
          prm.declare("Sample interval", "2e-6", Double(0),
                      "Interval of the time series (platen forces, energies, cracks, gauges), s.");
          prm.declare("Equilibrium tolerance", "0.05", Double(0),
                      "The elastic fit uses samples where the platen forces agree, |eta| = |2 (P1 - P2) / (P1 + "
                      "P2)| within this.");
        }
        CrackPatternSettings::declare(prm);
      }

      void parse_parameters(const core::ParameterSet &prm) override
      {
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
        source_.parse(prm, recipe_);
        {
          auto s = prm.subsection("Platens");
          velocity_ = prm.get_positive("Velocity");
          modulus_ = prm.get_positive("Modulus");
          ratio_ = prm.get_positive("Stiffness ratio");
          friction_ = prm.get_double("Friction");
        }
        {
          auto s = prm.subsection("Integration");
          dt_requested_ = prm.get_double("Time step");
          damping_ = prm.get_double("Local damping");
          max_time_ = prm.get_positive("Maximum time");
          post_peak_ = prm.get_positive("Post-peak fraction");
          post_peak_travel_ = prm.get_double("Post-peak travel");
          energy_limit_ = prm.get_positive("Energy growth limit");
        }
        {
          auto s = prm.subsection("Gauges");
          gauge_positions_ = prm.get_double_list("Specimen gauge positions");
          gauge_radius_ = prm.get_positive("Specimen gauge radius");
          sample_interval_ = prm.get_positive("Sample interval");
          equilibrium_tolerance_ = prm.get_positive("Equilibrium tolerance");
        }
        crack_pattern_.parse(prm);
      }

      void run(RunContext &ctx) override;

    private:
      PlatenTest test_;
      grains::SpecimenSource source_;
      grains::SpecimenRecipe recipe_;
      double velocity_ = 0.05, modulus_ = 210e9, ratio_ = 2.5, friction_ = 0.3;
      double dt_requested_ = 0, damping_ = 0.7, max_time_ = 5e-3, post_peak_ = 0.8, post_peak_travel_ = 2e-3, energy_limit_ = 0.05;
      std::vector<double> gauge_positions_;
      double gauge_radius_ = 2e-3, sample_interval_ = 2e-6, equilibrium_tolerance_ = 0.05;
      CrackPatternSettings crack_pattern_;
    };

    void PlatenTestScene::run(RunContext &ctx)
    {
      io::Summary &S = ctx.summary;
      const bool uniaxial = test_ == PlatenTest::uniaxial;
      const std::string scene = uniaxial ? "uniaxial_compression" : "brazilian";
      const auto build_start = clock_type::now();
      dem::ModelOptions options;
      options.threads = ctx.threads;
      options.local_damping = damping_;
      options.loading_axis = 0.0; // platens load along x, as the SHPB's bars do
      grains::DiscSpecimen disc = grains::make_disc_specimen(specimen_context(ctx), source_, recipe_, options);
      if (disc.rectangle != uniaxial)
        throw core::InputError(source_.file + ": the specimen file holds a " +
                               (disc.rectangle ? "rectangular block" : "disc") + "; the " + scene +
                               " scene loads a " + (uniaxial ? "block" : "disc"));
      dem::Model &model = *disc.model;
      const double thickness = model.thickness(), diameter = disc.diameter;
      const double length = disc.x_max - disc.x_min, breadth = disc.y_max - disc.y_min;
      // The reported stress, 2 P / (pi D t) across the disc and P / (H t) along
      // the block, is the one the gauges' static solution is written in.
      const GaugeStressState gauge_state =
        uniaxial ? block_gauge_stress(gauge_positions_, gauge_radius_, length, breadth, thickness)
                 : disc_gauge_stress(gauge_positions_, gauge_radius_, diameter, thickness, source_.flattening_deg);
      const double stress_per_force_sum = gauge_state.stress_per_force_sum;
      const double post_peak_closing = post_peak_travel_ * (uniaxial ? length : diameter);

      auto platen = [&](double x, double direction, const std::string &name) {
        dem::WallSpec w;
        const double half_length = 0.6 * (disc.y_max - disc.y_min);
        w.a = {x, disc.centre().y - half_length};
        w.b = {x, disc.centre().y + half_length};
        w.modulus = modulus_;
        w.stiffness_ratio = ratio_;
        w.friction = friction_;
        w.name = name;
        const std::size_t id = model.add_wall(w);
        model.set_wall_velocity(id, {direction * velocity_, 0.0});
        return id;
      };
      // The platens touch the outermost particles with no overlap.
      const std::size_t left = platen(disc.x_min, +1, "left platen");
      const std::size_t right = platen(disc.x_max, -1, "right platen");
      std::vector<dem::StrainGauge> gauges;
      for (const double x : gauge_positions_)
        gauges.emplace_back(model, dem::Vec2{disc.centre().x + x, disc.centre().y}, gauge_radius_);

      const double stable = model.stable_time_step();
      double dt = stable;
      if (dt_requested_ > 0)
        {
          model.check_time_step(dt_requested_, "time step (Integration/Time step)");
          dt = dt_requested_;
        }
      model.compute_forces();
      model.reset_energy_account();
      const double build_seconds = std::chrono::duration<double>(clock_type::now() - build_start).count();
      S.set("platens.velocity_m_per_s", velocity_);
      S.set("platens.friction", friction_);
      S.set("integration.local_damping", damping_);
      S.set("time_step.s", dt);
      S.set("time_step.stable_s", stable);
      S.set("time_step.limited_by", model.stable_time_step_limiter());
      std::cout << scene << ": " << model.particles().size() << " particles in " << disc.grains
                << " grains; step " << dt << " s; platens at " << velocity_ << " m/s each, local damping "
                << damping_ << std::endl;

      std::vector<io::TimeSeries::Column> columns{{"time", "s"},
                                                  {"platen_displacement", "m"},
                                                  {"force_left", "N"},
                                                  {"force_right", "N"},
                                                  {uniaxial ? "compressive_stress" : "tensile_stress", "Pa"},
                                                  {"kinetic", "J"},
                                                  {"strain", "J"},
                                                  {"slip_work", "J"},
                                                  {"damping_work", "J"},
                                                  {"broken_bond_energy", "J"},
                                                  {"input_work", "J"},
                                                  {"energy_residual", "J"},
                                                  {"cracks_tension", "1"},
                                                  {"cracks_shear", "1"}};
      for (std::size_t g = 0; g < gauges.size(); ++g)
        {
          columns.push_back({"SG" + std::to_string(g + 1) + "_eps_xx", "1"});
          columns.push_back({"SG" + std::to_string(g + 1) + "_eps_yy", "1"});
        }
      auto &series = ctx.results.create_series(scene, columns);

      // Samples kept for the analysis after the run.
      std::vector<double> time, force_left, force_right, kinetic_share;
      std::vector<std::vector<double>> eps_xx(gauges.size()), eps_yy(gauges.size());
      double peak = 0, peak_time = 0, peak_left = 0, peak_right = 0;
      std::size_t shear = 0, cracks_seen = 0;
      bool disc_failed = false;
      double next_sample = 0;
      const auto loop_start = clock_type::now();
      try
        {
          while (model.time() < max_time_)
            {
              RunContext::throw_if_stop_requested();
              model.step(dt);
              const double f_left = -model.wall_force(left).x, f_right = model.wall_force(right).x;
              const double sigma = (f_left + f_right) * stress_per_force_sum;
              if (sigma > peak)
                peak = sigma, peak_time = model.time(), peak_left = f_left, peak_right = f_right;
              const bool failed = !model.cracks().empty() && sigma < post_peak_ * peak &&
                                  2 * velocity_ * (model.time() - peak_time) >= post_peak_closing;
              if (model.time() >= next_sample || failed)
                {
                  next_sample += sample_interval_;
                  const auto e = model.energies();
                  const double residual = e.residual();
                  check_dem_state(e, std::isfinite(sigma), energy_limit_, model.time());
                  const auto &cracks = model.cracks();
                  for (; cracks_seen < cracks.size(); ++cracks_seen)
                    shear += cracks[cracks_seen].shear;
                  const double kinetic = e.kinetic_translational + e.kinetic_rotational;
                  std::vector<double> row{model.time(),
                                          2 * velocity_ * model.time(),
                                          f_left,
                                          f_right,
                                          sigma,
                                          kinetic,
                                          e.strain_linear + e.strain_bond,
                                          e.slip_work,
                                          e.local_damping_work + e.viscous_damping_work,
                                          e.broken_bond_energy,
                                          e.input_work(),
                                          residual,
                                          double(cracks.size() - shear),
                                          double(shear)};
                  time.push_back(model.time());
                  force_left.push_back(f_left);
                  force_right.push_back(f_right);
                  kinetic_share.push_back(e.input_work() > 0 ? kinetic / e.input_work() : 0.0);
                  for (std::size_t g = 0; g < gauges.size(); ++g)
                    {
                      const auto eps = gauges[g].strain(model);
                      eps_xx[g].push_back(eps[0]);
                      eps_yy[g].push_back(eps[1]);
                      row.push_back(eps[0]);
                      row.push_back(eps[1]);
                    }
                  series.append(row);
                  ctx.results.flush_if_due();
                }
              if (failed)
                {
                  disc_failed = true;
                  break;
                }
            }
        }
      catch (const core::RunAborted &)
        {
          model.write_cracks(ctx.results); // the cracks so far, beside the flushed series
          throw;
        }
      const double loop_seconds = std::chrono::duration<double>(clock_type::now() - loop_start).count();
      const auto analysis_start = clock_type::now();
      S.set(uniaxial ? "specimen_failed" : "disc_failed", disc_failed);
      S.set("time.end_s", model.time());

      // ---- the strength and how static the loading was ------------------
      S.set(uniaxial ? "uniaxial_compressive_strength_Pa" : "static_tensile_strength_Pa", peak);
      S.set("time_of_peak_s", peak_time);
      S.set("peak_force_N", 0.5 * (peak_left + peak_right));
      S.set("platen_displacement_at_peak_m", 2 * velocity_ * peak_time);
      S.set("quasi_static.equilibrium_factor_at_peak",
            peak > 0 ? 2 * (peak_left - peak_right) / (peak_left + peak_right) : std::nan(""));
      {
        // the kinetic share of the input work at the sample nearest the peak
        std::size_t at = 0;
        for (std::size_t i = 0; i < time.size(); ++i)
          if (std::abs(time[i] - peak_time) < std::abs(time[at] - peak_time))
            at = i;
        S.set("quasi_static.kinetic_share_of_input_work_at_peak", time.empty() ? std::nan("") : kinetic_share[at]);
      }

      const auto cracks = report_cracks_and_fragments(ctx, model, disc, crack_pattern_, 0.0, model.time(),
                                                      sample_interval_);
      {
        // The paper's static pattern: tensile cracks within 30 degrees of the axis.
        const auto &hist = cracks.tension_orientation_histogram;
        const double tension = std::accumulate(hist.begin(), hist.end(), 0.0);
        const double near_axis = hist[0] + hist[1] + hist[2] + hist[15] + hist[16] + hist[17];
        S.set("cracks.tension_within_30deg_of_axis_share", tension > 0 ? near_axis / tension : std::nan(""));
      }

      // ---- E and nu from each gauge --------------------------------------
      // The disc: the loading before the splitting crack starts and before
      // the peak, above 10 % of the peak. The block: from 10 % to 50 % of the
      // peak, where rock's E is customarily taken (its cracks start earlier
      // than a disc's split). Both where the platen forces agree.
      std::vector<std::size_t> window;
      const double top = uniaxial ? 0.5 * peak : peak;
      const double until = uniaxial ? peak_time : std::min(peak_time, cracks.splitting_initiation_time);
      for (std::size_t i = 0; i < time.size(); ++i)
        {
          const double sum = force_left[i] + force_right[i];
          const double sigma = sum * stress_per_force_sum;
          if (time[i] <= until && sigma >= 0.1 * peak && sigma <= top &&
              std::abs(2 * (force_left[i] - force_right[i]) / sum) <= equilibrium_tolerance_)
            window.push_back(i);
        }
      const auto fit = report_gauge_elasticity(S, gauge_state, window, force_left, force_right, eps_xx, eps_yy);
      if (uniaxial)
        report_platen_modulus(S, window, time, force_left, force_right, 2 * velocity_, length, stress_per_force_sum);

      report_energies(S, model.energies());

      // ---- beside the paper (SPEC 5) --------------------------------------
      if (uniaxial)
        S.set("paper_static.uniaxial_compressive_strength_Pa", 129.6e6);
      else
        S.set("paper_static.tensile_strength_Pa", 13.3e6);
      S.set("paper_static.elastic_modulus_Pa", 42.3e9);
      S.set("paper_static.poisson_ratio", 0.21);
      S.set("paper_static.ig_tension_share", 0.72);
      S.set("paper_static.tg_tension_share", 0.25);
      S.set("paper_static.d50_m3", 104.4e-9);
      S.set("wall_time_s.specimen_build", build_seconds);
      S.set("wall_time_s.dem", loop_seconds);
      S.set("wall_time_s.analysis", std::chrono::duration<double>(clock_type::now() - analysis_start).count());
      if (!disc_failed)
        std::cout << scene << ": warning: the specimen had not failed by Integration/Maximum time ("
                  << max_time_ * 1e6 << " us): the strength below is the largest stress so far; raise the "
                  << "maximum time or the platen velocity" << std::endl;
      std::cout << scene << ": " << (disc_failed ? "failed" : "stopped") << " at " << model.time() * 1e6 << " us; "
                << (uniaxial ? "uniaxial compressive strength " : "static tensile strength ") << peak / 1e6
                << " MPa at a platen displacement of " << 2e3 * velocity_ * peak_time << " mm (paper "
                << (uniaxial ? "129.6" : "13.3") << " MPa)" << std::endl;
      if (fit.measured)
        std::cout << scene << ": E " << fit.modulus / 1e9 << " GPa, Poisson's ratio " << fit.poisson << " (SG1, "
                  << fit.samples << " samples; paper 42.3 GPa, 0.21)" << std::endl;
      else
        std::cout << scene << ": E and nu not measured at SG1: " << fit.why_not << std::endl;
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
