// The split Hopkinson pressure bar with a grain-based DEM disc: the
// project's main scene (SPEC 3.3, 4 and 5).
#include <kolsky/analysis/crack_pattern.h>
#include <kolsky/analysis/disc_elasticity.h>
#include <kolsky/analysis/fits.h>
#include <kolsky/analysis/fragments.h>
#include <kolsky/analysis/three_wave_io.h>
#include <kolsky/core/input_error.h>
#include <kolsky/coupling/bar_coupling.h>
#include <kolsky/dem/measurement.h>
#include <kolsky/fem/bar_input.h>
#include <kolsky/fem/striker.h>
#include <kolsky/grains/specimen_file.h>
#include <kolsky/io/vtu.h>
#include <kolsky/scenes/disc_specimen.h>
#include <kolsky/scenes/shpb.h>
#include <kolsky/scenes/specimen.h>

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
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::List;
    using dealii::Patterns::Selection;
    using clock_type = std::chrono::steady_clock;

    /// The paper's simulated Test 1 (SPEC 5), for the summary and the console.
    /// Its rates are its eqs. 4-5, peak over time of peak: 29.5 MPa / 78 us =
    /// 378 GPa/s, / 42.3 GPa = 9.0 /s, so they compare with the secant rates,
    /// not with the 10-90 % fit.
    namespace paper_test1
    {
      constexpr double strength = 29.5e6, time_of_peak = 78e-6;   // Pa, s
      constexpr double stress_rate = 378e9, strain_rate = 9.0;    // Pa/s, 1/s
      constexpr double xi_window_start = 50e-6, xi_window_end = 106e-6; // s
      constexpr double crack_velocity = 1136.0;                   // m/s, SG1 -> SG2
      constexpr int particles = 68693, grains = 2052;
    } // namespace paper_test1

    double seconds_since(clock_type::time_point t0)
    {
      return std::chrono::duration<double>(clock_type::now() - t0).count();
    }

    /// Samples a set of signals at t_k = k * interval from a stepping
    /// process, interpolating linearly between the states before and after
    /// each step, so that the record is uniform whatever the time step.
    class UniformSampler
    {
    public:
      UniformSampler(io::TimeSeries &series, double interval) : series_(series), interval_(interval) {}
      /// Call with the state after every step (t increasing).
      void add(double t, const std::vector<double> &values)
      {
        if (!previous_.empty())
          while (next_ <= t + 1e-12 * interval_)
            {
              const double w = t > previous_t_ ? (next_ - previous_t_) / (t - previous_t_) : 1.0;
              std::vector<double> row{next_};
              for (std::size_t i = 0; i < values.size(); ++i)
                row.push_back((1 - w) * previous_[i] + w * values[i]);
              series_.append(row);
              for (std::size_t i = 0; i < values.size(); ++i)
                columns_[i].push_back(row[i + 1]);
              times_.push_back(next_);
              next_ = double(times_.size()) * interval_;
            }
        else
          columns_.resize(values.size());
        previous_ = values;
        previous_t_ = t;
      }
      const std::vector<double> &times() const { return times_; }
      const std::vector<double> &column(std::size_t i) const { return columns_[i]; }

    private:
      io::TimeSeries &series_;
      double interval_;
      double next_ = 0, previous_t_ = 0;
      std::vector<double> previous_, times_;
      std::vector<std::vector<double>> columns_;
    };

    struct GaugeSettings
    {
      double incident_position = 0.75;    // m from the loaded end
      double transmitted_position = 0.375; // m from the specimen face
      double lateral = 0;                  // m (2D models)
      std::vector<double> specimen_positions{0.0, 12.5e-3, -12.5e-3}; // x of SG1..SG3, m
      double specimen_radius = 2e-3;       // m
      analysis::GaugeRuptureSettings rupture;
    };

    class ShpbScene : public Scene
    {
    public:
      void declare_parameters(core::ParameterSet &prm) const override
      {
        fem::BarSettings incident;
        incident.length = 1.5;
        incident.degree = 1;
        fem::BarSettings transmitted = incident;
        transmitted.length = 0.75;
        const fem::BarInput::Options options{false, false};
        fem::BarInput::declare(prm, "Incident bar", incident, options);
        fem::BarInput::declare(prm, "Transmitted bar", transmitted, options);
        fem::PulseInput::declare(prm);
        grains::SpecimenSource::declare(prm, "build|file|none",
                                "the bars meet directly through a penalty contact (a calibration run).");
        grains::SpecimenRecipe::declare(prm);
        {
          auto s = prm.subsection("Interface");
          prm.declare("Wall modulus", "210e9", Double(0),
                      "E of the particle-face contacts: k_n = 2 t E (PFC rule with L = R).");
          prm.declare("Wall stiffness ratio", "2.5", Double(0), "k_n / k_s of the particle-face contacts.");
          prm.declare("Wall friction", "0.0", Double(0), "Friction coefficient between particles and bar faces.");
          prm.declare("Bar contact stiffness factor", "10", Double(1),
                      "Source = none: the penalty stiffness of the bar-to-bar contact as a multiple of E A / h (one "
                      "element of the incident bar). A spring k between bars of impedance Z reflects about "
                      "omega Z / (2 k) of a wave of angular frequency omega; the stable step shrinks as sqrt(k).");
        }
        {
          auto s = prm.subsection("Integration");
          prm.declare("Time step", "0", Double(0),
                      "Common step of the coupled phase, s; 0 takes the stable step of DEM, bars and interfaces. A "
                      "larger one than stable is refused.");
          prm.declare("Wake margin", "10e-6", Double(0),
                      "The DEM starts this long before the incident front can reach the specimen (the front of the "
                      "explicit FE solution runs slightly ahead of c0), s.");
          prm.declare("Specimen time", "160e-6", Double(0),
                      "How long the specimen is simulated after the incident front reaches it, s (the analysis "
                      "window; the paper's failure ends near 107 us).");
          prm.declare("Energy growth limit", "0.05", Double(0),
                      "Stop with an error when the DEM energy balance residual exceeds this fraction of the "
                      "input work (a numerical blow-up).");
          prm.declare("Local damping", "0", Double(0, 1),
                      "PFC local damping alpha of the disc's particles. 0, none, is the default for a dynamic "
                      "test (SPEC 2.3): damping takes work from the waves and the cracks that a real rock keeps. "
                      "It is here for comparison with PFC studies that keep the quasi-static 0.7; the work it "
                      "removes is accounted (energy.damping_work_J).");
        }
        {
          auto s = prm.subsection("Gauges");
          prm.declare("Incident gauge position", "0.75", Double(0), "Gauge A: distance from the loaded end, m.");
          prm.declare("Transmitted gauge position", "0.375", Double(0),
                      "Gauge B: distance from the transmitted bar's specimen face, m.");
          prm.declare("Lateral position", "0", Double(0),
                      "y (fem2d) or r (axisymmetric) of the bar gauges, m; lab gauges sit on the surface (d/2).");
          prm.declare("Sample interval", "0.1e-6", Double(0), "Uniform sampling of all gauges, s.");
          prm.declare("Specimen gauge positions", "0, 0.0125, -0.0125", List(Double()),
                      "x of the specimen gauges SG1, SG2, ... on the loading axis (disc centre at 0), m.");
          prm.declare("Specimen gauge radius", "2e-3", Double(0), "Radius of each gauge's measurement circle, m.");

        }
        {
          auto s = prm.subsection("Fields");
          prm.declare("Snapshot times", "", List(Double(0)),
                      "Times after the incident front reaches the specimen at which particle and bar snapshots "
                      "(VTU) are written, s; empty writes none.");
          prm.declare("DEM sample interval", "1e-6", Double(0),
                      "Interval of the DEM time series (energies, cracks, interface forces), s.");
        }
        CrackPatternSettings::declare(prm);
        analysis::ThreeWaveParameters::declare(prm);
        analysis::GaugeRuptureParameters::declare(prm);
      }

      void parse_parameters(const core::ParameterSet &prm) override
      {
        const fem::BarInput::Options options{false, false};
        incident_ = fem::BarInput::parse(prm, "Incident bar", "incident", options);
        transmitted_ = fem::BarInput::parse(prm, "Transmitted bar", "transmitted", options);
        pulse_ = fem::PulseInput::parse(prm);
        source_.parse(prm, recipe_);
        {
          auto s = prm.subsection("Interface");
          wall_modulus_ = prm.get_positive("Wall modulus");
          wall_ratio_ = prm.get_positive("Wall stiffness ratio");
          wall_friction_ = prm.get_double("Wall friction");
          bar_contact_factor_ = prm.get_double("Bar contact stiffness factor");
        }
        {
          auto s = prm.subsection("Integration");
          dt_requested_ = prm.get_double("Time step");
          wake_margin_ = prm.get_double("Wake margin");
          specimen_time_ = prm.get_positive("Specimen time");
          energy_limit_ = prm.get_positive("Energy growth limit");
          local_damping_ = prm.get_double("Local damping");
        }
        {
          auto s = prm.subsection("Gauges");
          gauges_.incident_position = prm.get_double("Incident gauge position");
          prm.require(gauges_.incident_position < incident_.length, "Incident gauge position",
                      "expected a position inside the incident bar (shorter than its length)");
          gauges_.transmitted_position = prm.get_double("Transmitted gauge position");
          prm.require(gauges_.transmitted_position < transmitted_.length, "Transmitted gauge position",
                      "expected a position inside the transmitted bar (shorter than its length)");
          gauges_.lateral = prm.get_double("Lateral position");
          prm.require(gauges_.lateral <= 0.5 * std::min(incident_.diameter, transmitted_.diameter), "Lateral position",
                      "expected a position inside the bars' cross-section (at most d/2)");
          sample_interval_ = prm.get_positive("Sample interval");
          gauges_.specimen_positions = prm.get_double_list("Specimen gauge positions");
          gauges_.specimen_radius = prm.get_positive("Specimen gauge radius");
        }
        {
          auto s = prm.subsection("Fields");
          snapshots_ = prm.get_double_list("Snapshot times");
          std::sort(snapshots_.begin(), snapshots_.end());
          dem_interval_ = prm.get_positive("DEM sample interval");
        }
        crack_pattern_.parse(prm);
        analysis::ThreeWaveParameters::parse(prm, setup_);
        gauges_.rupture = analysis::GaugeRuptureParameters::parse(prm);
        if (pulse_.striker())
          {
            auto s = prm.subsection("Pulse");
            prm.fail("Shape", "a prescribed pulse: the SHPB scene loads the incident bar's free end with a stress "
                              "history (half-sine, trapezoid, smooth ramp or table); strikers are the bar_wave scene's");
          }
      }

      void run(RunContext &ctx) override;

    private:
      void write_snapshot(RunContext &ctx, const dem::Model &model, double t, unsigned index) const;
      /// The axial nodes of a bar, placed along the global x axis from `x0`
      /// (its x = 0 end), with their axial displacement and velocity.
      static void write_bar_snapshot(const std::string &path, fem::Bar &bar, double x0, double t);

      fem::BarSettings incident_, transmitted_;
      fem::PulseInput pulse_;
      grains::SpecimenSource source_;
      grains::SpecimenRecipe recipe_;
      double wall_modulus_ = 210e9, wall_ratio_ = 2.5, wall_friction_ = 0, bar_contact_factor_ = 10;
      double dt_requested_ = 0, wake_margin_ = 10e-6, specimen_time_ = 160e-6, energy_limit_ = 0.05;
      double local_damping_ = 0;
      GaugeSettings gauges_;
      double sample_interval_ = 0.1e-6, dem_interval_ = 1e-6;
      CrackPatternSettings crack_pattern_;
      std::vector<double> snapshots_;
      analysis::ThreeWaveSetup setup_;
    };

    void ShpbScene::write_snapshot(RunContext &ctx, const dem::Model &model, double t, unsigned index) const
    {
      const auto &p = model.particles();
      io::PointCloud cloud;
      cloud.x = p.x;
      cloud.y = p.y;
      std::vector<double> grain(p.size()), mineral(p.size()), velocity(2 * p.size());
      for (std::size_t i = 0; i < p.size(); ++i)
        {
          grain[i] = p.grain[i];
          mineral[i] = p.mineral[i];
          velocity[2 * i] = p.vx[i];
          velocity[2 * i + 1] = p.vy[i];
        }
      std::vector<std::pair<std::uint32_t, std::uint32_t>> bonds;
      const auto &c = model.contacts();
      for (std::size_t k = 0; k < c.size(); ++k)
        if (c.state[k] & dem::contact_bonded)
          bonds.emplace_back(c.i[k], c.j[k]);
      std::vector<double> volume(p.size());
      for (std::size_t i = 0; i < p.size(); ++i)
        volume[i] = M_PI * p.radius[i] * p.radius[i] * model.thickness();
      const auto fragments = analysis::find_fragments(volume, bonds);
      std::vector<double> fragment(fragments.fragment_of.begin(), fragments.fragment_of.end());
      std::vector<double> stress;
      for (const auto &s : dem::particle_stress(model))
        stress.insert(stress.end(), s.begin(), s.end());
      cloud.scalars = {{"radius", p.radius}, {"grain", grain}, {"mineral", mineral}, {"fragment", fragment}};
      cloud.vectors = {{"velocity", velocity}};
      cloud.tensors = {{"stress", stress}};
      const std::string name = "particles_" + std::to_string(index) + ".vtu";
      io::write_vtu((ctx.output_folder / name).string(), cloud, t);
    }

    void ShpbScene::write_bar_snapshot(const std::string &path, fem::Bar &bar, double x0, double t)
    {
      io::PointCloud cloud;
      std::vector<double> u, v;
      const auto &displacement = bar.displacement();
      const auto &velocity = bar.velocity();
      for (unsigned i = 0; i < bar.n_dofs(); ++i)
        if (bar.dof_component(i) == 0)
          {
            const auto point = bar.dof_point(i);
            cloud.x.push_back(x0 + point[0]);
            cloud.y.push_back(point[1]);
            u.push_back(displacement[i]);
            v.push_back(velocity[i]);
          }
      cloud.scalars = {{"axial_displacement", u}, {"axial_velocity", v}};
      io::write_vtu(path, cloud, t);
    }

    void ShpbScene::run(RunContext &ctx)
    {
      io::Summary &S = ctx.summary;
      double dem_seconds = 0, bar_seconds = 0, coupling_seconds = 0, output_seconds = 0, build_seconds = 0;

      // ---- the bars ---------------------------------------------------
      auto build_start = clock_type::now();
      const bool with_specimen = source_.source != "none";
      grains::DiscSpecimen disc;
      if (with_specimen)
        {
          dem::ModelOptions options;
          options.threads = ctx.threads;
          options.loading_axis = 0.0; // bars along x
          options.local_damping = local_damping_;
          disc = grains::make_disc_specimen(specimen_context(ctx), source_, recipe_, options);
        }
      dem::Model *model = disc.model.get();
      const double thickness = with_specimen ? model->thickness() : recipe_.thickness();
      incident_.thickness = transmitted_.thickness = thickness;
      incident_.end_condition[0] = fem::EndCondition::free; // the pulse, then a dashpot
      incident_.end_condition[1] = fem::EndCondition::free; // the specimen face
      incident_.loaded_end_absorbs_after_pulse = true;
      transmitted_.end_condition[0] = fem::EndCondition::free;
      transmitted_.end_condition[1] = fem::EndCondition::dashpot;
      fem::Bar incident(incident_), transmitted(transmitted_);
      incident.set_pulse(0, pulse_.pulse);
      const unsigned gauge_a = incident.add_gauge("A", gauges_.incident_position, gauges_.lateral);
      const unsigned gauge_b = transmitted.add_gauge("B", gauges_.transmitted_position, gauges_.lateral);
      S.set("bars.cross_section", incident.cross_section_description());
      S.set("bars.incident.model", fem::to_string(incident_.model));
      S.set("bars.incident.dofs", std::size_t(incident.n_dofs()));
      S.set("bars.transmitted.model", fem::to_string(transmitted_.model));
      S.set("bars.transmitted.dofs", std::size_t(transmitted.n_dofs()));
      S.set("pulse", pulse_.pulse->describe());

      // ---- the specimen between the faces ------------------------------
      std::size_t wall_in = 0, wall_out = 0;
      std::vector<dem::StrainGauge> specimen_gauges;
      const double diameter = with_specimen ? disc.diameter : 0.05;
      const dem::Vec2 disc_centre = disc.centre();
      const double flattening = source_.flattening_deg;
      if (with_specimen)
        {
          const auto &p = model->particles();
          auto face = [&](double x, double d, const std::string &name) {
            dem::WallSpec w;
            w.a = {x, -0.5 * d};
            w.b = {x, 0.5 * d};
            w.drive = dem::WallDrive::external;
            w.modulus = wall_modulus_;
            w.stiffness_ratio = wall_ratio_;
            w.friction = wall_friction_;
            w.name = name;
            return model->add_wall(w);
          };
          // The faces touch the outermost particles with no overlap.
          wall_in = face(disc.x_min, incident_.diameter, "incident face");
          wall_out = face(disc.x_max, transmitted_.diameter, "transmitted face");
          if (flattening > 0)
            {
              // Which particles each face rests on. A packed flat is a row
              // whose every disc touches the flat plane, so the face bears on
              // the whole flat at once; a flat cut through a loaded disc is
              // rough at the particle scale, and the face rests on the few
              // that stand out, often at a corner where the disc's rim layer
              // reaches the cut: the load then enters off the axis.
              double r_min = INFINITY;
              for (std::size_t i = 0; i < p.size(); ++i)
                r_min = std::min(r_min, p.radius[i]);
              const double touch_tolerance = 1e-3 * r_min; // a 1e-3 r_min overlap carries ~1e-3 of a contact's strength
              const double flat_half_width = 0.5 * diameter * std::sin(0.5 * flattening * M_PI / 180);
              for (const double side : {-1.0, 1.0})
                {
                  const std::string name = side < 0 ? "incident" : "transmitted";
                  const double plane = side < 0 ? disc.x_min : disc.x_max;
                  std::size_t touching = 0;
                  double y_lo = INFINITY, y_hi = -INFINITY;
                  for (std::size_t i = 0; i < p.size(); ++i)
                    if (std::abs(p.x[i] + side * p.radius[i] - plane) <= touch_tolerance)
                      {
                        ++touching;
                        y_lo = std::min(y_lo, p.y[i] - disc_centre.y);
                        y_hi = std::max(y_hi, p.y[i] - disc_centre.y);
                      }
                  const double span = y_hi - y_lo;
                  S.set("specimen." + name + "_face_particles", touching);
                  S.set("specimen." + name + "_face_contact_span_m", span);
                  S.set("specimen." + name + "_face_contact_centre_y_m", 0.5 * (y_lo + y_hi));
                  if (span < flat_half_width)
                    std::cout << "shpb: warning: the " << name << " face rests on " << touching
                              << " particle(s) spanning " << span * 1e3 << " mm of its " << 2e3 * flat_half_width
                              << " mm flat (at y = " << 0.5e3 * (y_lo + y_hi)
                              << " mm): the flat is rough at the particle scale (a loaded disc cut at the flats), "
                              << "so the load enters through a few particles, not the flat; build the specimen "
                              << "(Specimen source/Source = build) to pack the flats" << std::endl;
                }
            }
          for (const double x : gauges_.specimen_positions)
            specimen_gauges.emplace_back(*model, dem::Vec2{disc_centre.x + x, disc_centre.y}, gauges_.specimen_radius);
          model->compute_forces();
          model->reset_energy_account();
        }
      build_seconds = seconds_since(build_start);

      // ---- time steps -----------------------------------------------------
      const double c_in = incident.c0();
      const double t_arrival = incident_.length / c_in;
      const double t_wake = std::max(0.0, t_arrival - wake_margin_);
      const double t_specimen_end = t_arrival + specimen_time_;
      // Gauges record the faces' history L/c later.
      const double t_end = t_specimen_end + std::max((incident_.length - gauges_.incident_position) / c_in,
                                                     gauges_.transmitted_position / transmitted.c0()) +
                           2 * sample_interval_;
      const double dt_bars = std::min(incident.stable_time_step(), transmitted.stable_time_step());

      std::unique_ptr<coupling::BarSpecimenCoupling> coupled;
      std::unique_ptr<fem::StrikerImpact> direct;
      double dt_coupled = dt_bars;
      if (with_specimen)
        {
          coupled = std::make_unique<coupling::BarSpecimenCoupling>(
            *model, std::vector<coupling::FaceLink>{{&incident, 1, wall_in, "incident"},
                                                    {&transmitted, 0, wall_out, "transmitted"}});
          const double stable = coupled->stable_time_step();
          if (dt_requested_ > 0)
            {
              try
                {
                  coupled->check_time_step(dt_requested_);
                }
              catch (const core::InputError &e)
                {
                  throw core::InputError(std::string("Integration/Time step: ") + e.what());
                }
              dt_coupled = dt_requested_;
            }
          else
            dt_coupled = stable;
          S.set("integration.local_damping", local_damping_);
          S.set("time_step.coupled_s", dt_coupled);
          S.set("time_step.stable_s", stable);
          S.set("time_step.limited_by", coupled->stable_time_step_limiter());
        }
      S.set("time_step.bars_s", dt_bars);
      S.set("time.incident_front_at_specimen_s", t_arrival);
      S.set("time.end_s", t_end);
      std::cout << "shpb: "
                << (with_specimen ? std::to_string(model->particles().size()) + " particles in " +
                                      std::to_string(disc.grains) + " grains (paper 68,693 in 2,052)"
                                  : "no specimen")
                << "; bar step " << dt_bars << " s, coupled step " << dt_coupled << " s; front reaches the specimen at "
                << t_arrival * 1e6 << " us; end " << t_end * 1e6 << " us" << std::endl;

      // ---- output series ----------------------------------------------------
      auto &gauge_series = ctx.results.create_series("gauges", {{"time", "s"}, {"A", "1"}, {"B", "1"}});
      UniformSampler gauges(gauge_series, sample_interval_);
      io::TimeSeries *dem_series = nullptr, *sg_series = nullptr;
      if (with_specimen)
        {
          dem_series = &ctx.results.create_series(
            "dem", {{"time", "s"},
                    {"time_from_arrival", "s"},
                    {"force_incident_face", "N"},
                    {"force_transmitted_face", "N"},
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
          for (std::size_t g = 0; g < specimen_gauges.size(); ++g)
            sg.push_back({"SG" + std::to_string(g + 1) + "_eps_yy", "1"});
          for (std::size_t g = 0; g < specimen_gauges.size(); ++g)
            sg.push_back({"SG" + std::to_string(g + 1) + "_eps_xx", "1"});
          sg_series = &ctx.results.create_series("specimen_gauges", sg);
        }

      std::vector<std::vector<double>> sg_strain(specimen_gauges.size()), sg_strain_xx(specimen_gauges.size());
      std::vector<double> sg_time, direct_time, direct_force_in, direct_force_out;
      std::size_t crack_counts[4] = {0, 0, 0, 0};
      std::size_t cracks_seen = 0;
      auto record_dem = [&](double t) {
        const auto e = model->energies();
        const auto &cracks = model->cracks();
        for (; cracks_seen < cracks.size(); ++cracks_seen)
          ++crack_counts[(cracks[cracks_seen].transgranular ? 2 : 0) + (cracks[cracks_seen].shear ? 1 : 0)];
        const double f_in = -coupled->interfaces()[0].force, f_out = coupled->interfaces()[1].force;
        const double residual = e.residual();
        check_dem_state(e, std::isfinite(f_in) && std::isfinite(f_out), energy_limit_, t);
        dem_series->append({t, t - t_arrival, f_in, f_out, e.kinetic_translational, e.kinetic_rotational,
                            e.strain_linear, e.strain_bond, e.slip_work,
                            e.local_damping_work + e.viscous_damping_work, e.broken_bond_energy,
                            e.wall_work.at(wall_in), e.wall_work.at(wall_out), residual, double(crack_counts[0]),
                            double(crack_counts[1]), double(crack_counts[2]), double(crack_counts[3])});
        std::vector<double> row{t - t_arrival};
        for (std::size_t g = 0; g < specimen_gauges.size(); ++g)
          {
            const auto eps = specimen_gauges[g].strain(*model);
            sg_strain[g].push_back(eps[1]);
            sg_strain_xx[g].push_back(eps[0]);
            row.push_back(eps[1]);
          }
        for (std::size_t g = 0; g < specimen_gauges.size(); ++g)
          row.push_back(sg_strain_xx[g].back());
        sg_series->append(row);
        sg_time.push_back(t - t_arrival);
        direct_time.push_back(t - t_arrival);
        direct_force_in.push_back(f_in);
        direct_force_out.push_back(f_out);
      };

      // ---- phase 1: bars alone until the front nears the specimen ----------
      auto t0 = clock_type::now();
      double t = 0;
      incident.set_time_step(dt_bars);
      transmitted.set_time_step(dt_bars);
      incident.initialize(0.0);
      transmitted.initialize(0.0);
      gauges.add(0.0, {incident.gauge_strain(gauge_a), transmitted.gauge_strain(gauge_b)});
      std::unique_ptr<coupling::BarSpecimenCoupling> bars_only_stepper;
      auto step_bars = [&](double dt) {
        incident.set_time_step(dt);
        transmitted.set_time_step(dt);
        incident.step();
        transmitted.step();
        t += dt;
        gauges.add(t, {incident.gauge_strain(gauge_a), transmitted.gauge_strain(gauge_b)});
      };
      const double t_phase1_end = with_specimen ? t_wake : 0.0;
      while (t < t_phase1_end - 1e-15)
        {
          step_bars(std::min(dt_bars, t_phase1_end - t));
          RunContext::throw_if_stop_requested();
          ctx.results.flush_if_due();
        }
      bar_seconds += seconds_since(t0);

      // ---- phase 2: the coupled system -------------------------------------
      unsigned snapshot = 0;
      if (with_specimen)
        {
          incident.set_time_step(dt_coupled);
          transmitted.set_time_step(dt_coupled);
          double next_dem_sample = t;
          const auto phase2 = clock_type::now();
          try
            {
              while (t < t_specimen_end - 1e-15)
                {
                  coupled->step(dt_coupled);
                  t += dt_coupled;
                  const auto out0 = clock_type::now();
                  gauges.add(t, {incident.gauge_strain(gauge_a), transmitted.gauge_strain(gauge_b)});
                  if (t >= next_dem_sample)
                    {
                      record_dem(t);
                      next_dem_sample += dem_interval_;
                    }
                  while (snapshot < snapshots_.size() && t - t_arrival >= snapshots_[snapshot])
                    {
                      const std::string n = std::to_string(snapshot);
                      write_bar_snapshot((ctx.output_folder / ("incident_bar_" + n + ".vtu")).string(), incident,
                                         model->wall_spec(wall_in).a.x - incident_.length, t);
                      write_bar_snapshot((ctx.output_folder / ("transmitted_bar_" + n + ".vtu")).string(), transmitted,
                                         model->wall_spec(wall_out).a.x, t);
                      write_snapshot(ctx, *model, t, snapshot++);
                    }
                  RunContext::throw_if_stop_requested();
                  ctx.results.flush_if_due();
                  output_seconds += seconds_since(out0);
                }
            }
          catch (const core::RunAborted &)
            {
              model->write_cracks(ctx.results); // the cracks so far, beside the flushed series
              throw;
            }
          const double coupled_seconds = seconds_since(phase2) - output_seconds;
          const auto &timing = coupled->timing();
          dem_seconds = timing.dem;
          bar_seconds += timing.bars;
          coupling_seconds = std::max(0.0, coupled_seconds - timing.dem - timing.bars);
        }
      else
        {
          // Bars in direct contact: the incident bar's specimen end meets the
          // transmitted bar's through a penalty contact.
          const double k = bar_contact_factor_ * incident_.youngs_modulus * incident.area() / incident.cell_size()[0];
          direct = std::make_unique<fem::StrikerImpact>(incident, transmitted, 0.0, k);
          S.set("bar_contact.stiffness_N_per_m", k);
          direct->set_time_step(std::min(dt_bars, 0.9 * direct->critical_time_step()));
          direct->initialize(0.0);
          const auto phase = clock_type::now();
          double next_sample = 0;
          while (t < t_specimen_end - 1e-15)
            {
              direct->step();
              t += incident.time_step();
              gauges.add(t, {incident.gauge_strain(gauge_a), transmitted.gauge_strain(gauge_b)});
              if (t >= next_sample)
                {
                  direct_time.push_back(t - t_arrival);
                  direct_force_in.push_back(direct->contact_force());
                  direct_force_out.push_back(direct->contact_force());
                  next_sample += dem_interval_;
                }
              RunContext::throw_if_stop_requested();
              ctx.results.flush_if_due();
            }
          bar_seconds += seconds_since(phase);
        }

      // ---- phase 3: bars alone until the gauges have seen the faces' history
      t0 = clock_type::now();
      if (with_specimen)
        {
          // The faces are released: what they do from now on reaches the
          // gauges only after the analysed record.
          while (t < t_end - 1e-15)
            {
              step_bars(std::min(dt_bars, t_end - t));
              RunContext::throw_if_stop_requested();
              ctx.results.flush_if_due();
            }
        }
      else
        while (t < t_end - 1e-15)
          {
            direct->step();
            t += incident.time_step();
            gauges.add(t, {incident.gauge_strain(gauge_a), transmitted.gauge_strain(gauge_b)});
          }
      bar_seconds += seconds_since(t0);

      // ---- analysis ----------------------------------------------------------
      t0 = clock_type::now();
      analysis::GaugeRecord record{gauges.times(), gauges.column(0), gauges.column(1)};
      setup_.incident_bar = {incident_.youngs_modulus, incident_.density, incident.area()};
      setup_.transmitted_bar = {transmitted_.youngs_modulus, transmitted_.density, transmitted.area()};
      setup_.gauge_a_to_specimen = incident_.length - gauges_.incident_position;
      setup_.gauge_b_to_specimen = gauges_.transmitted_position;
      setup_.specimen_diameter = diameter;
      setup_.specimen_thickness = thickness;
      if (with_specimen)
        setup_.specimen_present_until = t_specimen_end;
      const auto waves = analysis::analyse_three_waves(record, setup_);
      analysis::write_three_wave(waves, ctx.results, S);

      // The faces' own forces: the same stress formula on the directly measured P.
      std::vector<double> disc_stress;
      for (std::size_t i = 0; i < direct_time.size(); ++i)
        disc_stress.push_back((direct_force_in[i] + direct_force_out[i]) / (M_PI * diameter * thickness));
      double interface_peak = std::nan(""), interface_peak_time = std::nan("");
      if (!direct_time.empty())
        {
          double peak = 0, at = 0;
          for (std::size_t i = 0; i < direct_time.size(); ++i)
            if (disc_stress[i] > peak)
              peak = disc_stress[i], at = direct_time[i];
          S.set("interface.peak_tensile_stress_Pa", peak);
          interface_peak = peak, interface_peak_time = at;
          S.set("interface.time_of_peak_s", at);
          // Two measurements of one quantity: the gauges' three-wave peak and
          // the faces' own forces.
          S.set("interface.peak_relative_difference_to_three_wave",
                peak > 0 ? (waves.dynamic_tensile_strength - peak) / peak : std::nan(""));
        }
      if (with_specimen)
        {
          const auto &r = coupled->interfaces();
          for (std::size_t k = 0; k < r.size(); ++k)
            {
              const std::string key = "interface." + coupled->links()[k].name;
              // Work and impulse the bar face passed into the specimen, as the
              // bar's face motion and as the DEM wall's account measure them.
              S.set(key + ".work_into_specimen_bar_side_J", -r[k].work_bar_side);
              S.set(key + ".work_into_specimen_dem_side_J", r[k].work_dem_side);
              S.set(key + ".impulse_into_specimen_bar_side_N_s", -r[k].impulse_on_bar);
              S.set(key + ".impulse_into_specimen_dem_side_N_s", r[k].impulse_on_dem);
            }
          report_energies(S, model->energies());

          ctx.results.write_scalar("/dem/clock_start_s", t_wake, "s"); // DEM time 0 in the scene's time
          // Crack times from the front's arrival (the DEM's clock starts at t_wake).
          const auto crack_report = report_cracks_and_fragments(ctx, *model, disc, crack_pattern_, t_wake - t_arrival,
                                                                specimen_time_, dem_interval_);
          const auto &cracks = model->cracks();
          const std::vector<double> &ct = crack_report.times;
          const double elastic_until = crack_report.splitting_initiation_time; // the splitting crack's start

          // Specimen gauges: rupture times, as the lab reads them off the
          // gauges' own signals, and the crack velocity SG1 -> SG2.
          const std::vector<double> &gauge_x = gauges_.specimen_positions; // from the disc centre
          const auto rupture = analysis::write_specimen_gauge_ruptures(S, gauge_x, sg_time, sg_strain, disc_stress,
                                                                       gauges_.rupture);
          // What the lab gauge cannot see: the first tensile crack inside
          // each gauge circle, the crack's true arrival, and the first bond
          // of the macro crack (the one the disc split along) there.
          const auto first_inside_gauges = [&](const std::vector<std::size_t> &which) {
            std::vector<double> first(specimen_gauges.size(), INFINITY);
            for (const std::size_t k : which)
              for (std::size_t g = 0; g < specimen_gauges.size(); ++g)
                if (std::hypot(cracks[k].x - specimen_gauges[g].centre().x,
                               cracks[k].y - specimen_gauges[g].centre().y) < gauges_.specimen_radius)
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
              const double lead = gauges_.specimen_radius / 1000.0;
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

          // The disc's elastic constants from each gauge on the axis: the
          // loading before the splitting crack starts and before the peak,
          // where the faces' forces agree (|eta| within the equilibrium
          // tolerance), as the static disc solution assumes.
          std::vector<std::size_t> window;
          {
            double peak = 0;
            std::size_t at = 0;
            for (std::size_t i = 0; i < direct_time.size(); ++i)
              if (direct_time[i] <= elastic_until && direct_force_in[i] + direct_force_out[i] > peak)
                peak = direct_force_in[i] + direct_force_out[i], at = i;
            for (std::size_t i = 0; i <= at && peak > 0; ++i)
              {
                const double sum = direct_force_in[i] + direct_force_out[i];
                const double eta = 2 * (direct_force_in[i] - direct_force_out[i]) / sum;
                if (direct_time[i] >= 0 && sum >= 0.1 * peak && std::abs(eta) <= setup_.equilibrium_tolerance)
                  window.push_back(i);
              }
          }
          const auto fit = report_gauge_elasticity(
            S, disc_gauge_stress(gauge_x, gauges_.specimen_radius, diameter, thickness, flattening), window,
            direct_force_in, direct_force_out, sg_strain_xx, sg_strain);
          if (fit.measured)
            std::cout << "shpb: disc elastic modulus " << fit.modulus / 1e9 << " GPa, Poisson's ratio " << fit.poisson
                      << " (SG1, " << fit.samples << " samples in equilibrium before cracking; "
                      << "the strain rate uses E_s = " << setup_.static_modulus / 1e9 << " GPa)" << std::endl;
        }
      output_seconds += seconds_since(t0);

      // ---- beside the paper's Test 1 (SPEC 5) -------------------------------
      S.set("paper_test1.dynamic_tensile_strength_Pa", paper_test1::strength);
      S.set("paper_test1.time_of_peak_s", paper_test1::time_of_peak);
      S.set("paper_test1.stress_rate_secant_Pa_per_s", paper_test1::stress_rate);
      S.set("paper_test1.strain_rate_secant_per_s", paper_test1::strain_rate);
      S.set("paper_test1.equilibrium_window_xi_s",
            std::vector<double>{paper_test1::xi_window_start, paper_test1::xi_window_end});
      S.set("paper_test1.crack_velocity_m_per_s", paper_test1::crack_velocity);
      S.set("paper_test1.particles", paper_test1::particles);
      S.set("paper_test1.grains", paper_test1::grains);
      S.set("fields.particle_snapshots", std::size_t(snapshot));
      S.set("wall_time_s.specimen_build", build_seconds);
      S.set("wall_time_s.dem", dem_seconds);
      S.set("wall_time_s.bars", bar_seconds);
      S.set("wall_time_s.coupling", coupling_seconds);
      S.set("wall_time_s.output_and_analysis", output_seconds);
      std::cout << "shpb: peak tensile stress " << waves.dynamic_tensile_strength / 1e6 << " MPa at "
                << waves.time_of_peak * 1e6 << " us (paper " << paper_test1::strength / 1e6 << " MPa at "
                << paper_test1::time_of_peak * 1e6 << " us); as peak over time of peak (the paper's eqs. 4-5) "
                << "stress rate " << waves.stress_rate_secant / 1e9 << " GPa/s (" << paper_test1::stress_rate / 1e9
                << "), strain rate " << waves.strain_rate_secant << " /s (" << paper_test1::strain_rate
                << "); by the 10-90 % fit " << waves.stress_rate_fit / 1e9 << " GPa/s, " << waves.strain_rate << " /s"
                << std::endl;
      if (std::isfinite(waves.xi_window_start))
        std::cout << "shpb: at the peak the faces agree: |xi| <= " << 100 * setup_.equilibrium_tolerance << " % over "
                  << waves.xi_window_start * 1e6 << "-" << waves.xi_window_end * 1e6 << " us (paper "
                  << paper_test1::xi_window_start * 1e6 << "-" << paper_test1::xi_window_end * 1e6 << " us)"
                  << std::endl;
      else
        std::cout << "shpb: at the peak the faces disagree (|xi| above " << 100 * setup_.equilibrium_tolerance
                  << " %): the strength was not measured in equilibrium" << std::endl;
      if (!waves.warning.empty())
        std::cout << "shpb: warning: " << waves.warning << std::endl;
      if (waves.waves_overlap && std::isfinite(interface_peak))
        std::cout << "shpb: the bar-gauge figures above are unreliable; the faces' own forces give a peak of "
                  << interface_peak / 1e6 << " MPa at " << interface_peak_time * 1e6
                  << " us (summary: interface.peak_tensile_stress_Pa)" << std::endl;
    }
  } // namespace

  std::unique_ptr<Scene> make_shpb_scene()
  {
    return std::make_unique<ShpbScene>();
  }
} // namespace kolsky::scenes
