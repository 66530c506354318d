#include <kolsky/analysis/crack_pattern.h>
#include <kolsky/analysis/fits.h>
#include <kolsky/analysis/fragments.h>
#include <kolsky/core/input_error.h>
#include <kolsky/scenes/disc_specimen.h>

#include <algorithm>
#include <cmath>

namespace kolsky::scenes
{
  using dealii::Patterns::Double;

  void CrackPatternSettings::declare(core::ParameterSet &prm)
  {
    auto s = prm.subsection("Crack pattern");
    prm.declare("Contact zone depth", "0.1", Double(0, 0.45),
                "Depth of the zone under each loaded face, as a fraction of D, whose cracks count as contact "
                "crushing: the splitting measures (initiation, early median |x|, axial band share) leave them "
                "out.");
    prm.declare("Axial band half-width", "0.1", Double(0, 0.5),
                "Half-width of the band |y| < h D along the loading axis in which a splitting crack's tensile "
                "cracks gather; its share is set beside the band's share of the area.");
    prm.declare("Macro crack band", "1", dealii::Patterns::Integer(0, 100),
                "The macro crack is the set of broken bonds between the two largest fragments at the end; a bond "
                "counts when one end is within this many bond hops of one half and the other of the other half "
                "(0: broken straight between them; 1 also takes a particle that broke loose between them).");
  }

  void CrackPatternSettings::parse(const core::ParameterSet &prm)
  {
    auto s = prm.subsection("Crack pattern");
    contact_zone_depth = prm.get_double("Contact zone depth");
    axial_band_half_width = prm.get_positive("Axial band half-width");
    macro_crack_band = unsigned(prm.get_integer("Macro crack band"));
  }

  namespace
  {
    /// The cracks as the reports read them: times on the scene's clock and
    /// positions about the disc's centre.
    struct CrackSet
    {
      std::vector<double> radii, widths, distances;
      std::vector<analysis::CrackPoint> points;
      double first_time = INFINITY, first_distance = 0;
    };

    void report_crack_shares(io::Summary &S, const std::vector<dem::CrackRecord> &cracks)
    {
      std::size_t counts[4] = {0, 0, 0, 0}; // IG tension, IG shear, TG tension, TG shear
      for (const auto &c : cracks)
        ++counts[(c.transgranular ? 2 : 0) + (c.shear ? 1 : 0)];
      const double total = double(std::max<std::size_t>(1, cracks.size()));
      S.set("cracks.total", cracks.size());
      S.set("cracks.ig_tension_share", double(counts[0]) / total);
      S.set("cracks.ig_shear_share", double(counts[1]) / total);
      S.set("cracks.tg_tension_share", double(counts[2]) / total);
      S.set("cracks.tg_shear_share", double(counts[3]) / total);
    }

    /// Fills the report's times and tension-orientation histogram on the way.
    CrackSet collect_cracks(const std::vector<dem::CrackRecord> &cracks, dem::Vec2 centre, double time_offset,
                            CrackReport &report)
    {
      CrackSet set;
      std::vector<double> &hist = report.tension_orientation_histogram;
      hist.assign(18, 0.0);
      for (const auto &c : cracks)
        {
          report.times.push_back(c.time + time_offset);
          set.radii.push_back(c.radius);
          set.widths.push_back(c.width);
          set.points.push_back({report.times.back(), c.x - centre.x, c.y - centre.y, c.shear});
          set.distances.push_back(std::hypot(set.points.back().x, set.points.back().y));
          if (!c.shear)
            hist[std::min<std::size_t>(17, std::size_t(c.angle / 10.0))] += 1;
          if (report.times.back() < set.first_time)
            set.first_time = report.times.back(), set.first_distance = set.distances.back();
        }
      return set;
    }

    /// Damage (doc/model.md 4, eq. 13) on a uniform clock and its Weibull fit (eq. 14).
    void report_damage(RunContext &ctx, const std::vector<double> &crack_times, const CrackSet &set,
                       double damage_span, double damage_interval)
    {
      io::Summary &S = ctx.summary;
      std::vector<double> times;
      for (double s = 0; s <= damage_span; s += damage_interval)
        times.push_back(s);
      const auto omega = analysis::damage_curve(crack_times, set.radii, set.widths, times);
      ctx.results.write_vector("/dem/damage/time", times, "s");
      ctx.results.write_vector("/dem/damage/omega", omega, "1");
      try
        {
          const auto fit = analysis::fit_weibull_damage(times, omega);
          S.set("damage.weibull_a_s", fit.a);
          S.set("damage.weibull_b", fit.b);
          S.set("damage.weibull_rms", fit.rms_residual);
          if (fit.quality.supported())
            {
              S.set("damage.weibull_a_error_s", fit.a_error);
              S.set("damage.weibull_b_error", fit.b_error);
            }
          else
            S.set("damage.weibull_fit", fit.quality.caveat);
        }
      catch (const std::invalid_argument &failure)
        {
          S.set("damage.weibull_fit", std::string("not possible: ") + failure.what());
        }
    }

    /// Splitting against crushing: the tensile cracks outside the contact zones.
    void report_splitting(io::Summary &S, const CrackSet &set, const grains::DiscSpecimen &disc,
                          const CrackPatternSettings &settings, CrackReport &report)
    {
      const analysis::SplittingGeometry geometry{0.5 * disc.diameter,
                                                 std::min(disc.face_half_distance(), 0.5 * disc.diameter),
                                                 settings.contact_zone_depth * disc.diameter,
                                                 settings.axial_band_half_width * disc.diameter};
      const auto split = analysis::measure_splitting(set.points, geometry);
      S.set("cracks.contact_zone_depth_m", geometry.contact_depth);
      S.set("cracks.contact_zone_count", split.contact_zone_count);
      S.set("cracks.central_tension_count", split.central_tension_count);
      S.set("cracks.axial_band_half_width_m", geometry.band_half_width);
      S.set("cracks.axial_band_area_share", split.axial_band_area_share);
      S.set("cracks.uniform_axis_angle_deg", split.uniform_axis_angle);
      S.set("cracks.uniform_axis_elongation", split.uniform_axis_elongation);
      if (!split.initiation_found) // no tensile crack outside the contact zones
        return;
      report.splitting_initiation_time = split.initiation_time;
      S.set("cracks.axial_band_tension_share", split.axial_band_tension_share);
      S.set("cracks.axial_band_concentration", split.axial_band_tension_share / split.axial_band_area_share);
      S.set("cracks.splitting_initiation_time_s", split.initiation_time);
      S.set("cracks.splitting_initiation_x_m", split.initiation_x);
      S.set("cracks.splitting_initiation_distance_from_centre_m", std::hypot(split.initiation_x, split.initiation_y));
      S.set("cracks.splitting_early_median_abs_x_m", split.early_median_abs_x);
      S.set("cracks.splitting_early_count", split.early_count);
      if (std::isfinite(split.axis_angle)) // three or more cracks
        S.set("cracks.tension_axis_angle_deg", split.axis_angle);
      if (std::isfinite(split.axis_elongation)) // not all on one line
        S.set("cracks.tension_axis_elongation", split.axis_elongation);
    }

    /// The crack statistics that need at least one crack.
    void report_crack_field(RunContext &ctx, const grains::DiscSpecimen &disc, const CrackPatternSettings &settings,
                            double damage_span, double damage_interval, const CrackSet &set, CrackReport &report)
    {
      io::Summary &S = ctx.summary;
      const auto [early_median, early_count] = analysis::median_of_earliest(report.times, set.distances);
      S.set("cracks.early_median_distance_from_centre_m", early_median);
      S.set("cracks.early_count", early_count);
      S.set("cracks.first_time_s", set.first_time);
      S.set("cracks.first_distance_from_centre_m", set.first_distance);
      report_damage(ctx, report.times, set, damage_span, damage_interval);
      // Macro crack: the tensile cracks' spread across the loading axis.
      double sum_y2 = 0, n_t = 0;
      for (const auto &c : set.points)
        if (!c.shear)
          sum_y2 += c.y * c.y, n_t += 1;
      S.set("cracks.tension_rms_distance_from_axis_m", n_t > 0 ? std::sqrt(sum_y2 / n_t) : 0.0);
      report_splitting(S, set, disc, settings, report);
    }

    /// Fragments (particles joined by intact bonds, at the end) and the crack
    /// the disc split along, between the two largest.
    void report_fragments_and_macro_crack(RunContext &ctx, const dem::Model &model, const CrackSet &set,
                                          const CrackPatternSettings &settings, CrackReport &report)
    {
      io::Summary &S = ctx.summary;
      const auto &c = model.contacts();
      const auto bonds = analysis::intact_bond_pairs(c.i, c.j, c.state, dem::contact_bonded);
      const auto fragments =
        analysis::find_fragments(analysis::disc_volumes(model.particles().radius, model.thickness()), bonds);
      S.set("fragments.count", fragments.size.size());
      S.set("fragments.largest_m3", fragments.size.empty() ? 0.0 : fragments.size.front());
      S.set("fragments.d50_m3", fragments.d50);
      ctx.results.write_vector("/dem/fragments/sorted_size", fragments.sorted_size, "m^3");
      ctx.results.write_vector("/dem/fragments/passing_fraction", fragments.passing_fraction, "1");
      // The particles at the end with their fragment, for a map of the fragments (kolsky report).
      const auto &p = model.particles();
      ctx.results.write_vector("/dem/fragments/particle_x", p.x, "m");
      ctx.results.write_vector("/dem/fragments/particle_y", p.y, "m");
      ctx.results.write_vector("/dem/fragments/particle_radius", p.radius, "m");
      ctx.results.write_vector("/dem/fragments/fragment_of",
                               std::vector<std::int64_t>(fragments.fragment_of.begin(), fragments.fragment_of.end()),
                               "1");

      std::vector<std::uint32_t> first_particle, second_particle;
      for (const auto &crack : model.cracks())
        first_particle.push_back(crack.i), second_particle.push_back(crack.j);
      report.macro_crack = analysis::measure_macro_crack(set.points, first_particle, second_particle, bonds,
                                                         fragments.fragment_of, fragments.size,
                                                         settings.macro_crack_band);
      const auto &m = report.macro_crack;
      if (!m.found)
        {
          S.set("cracks.macro_crack", "not found: " + m.why_not);
          return;
        }
      S.set("cracks.macro_crack.count", m.count);
      S.set("cracks.macro_crack.tension_share", m.tension_share);
      S.set("cracks.macro_crack.first_time_s", m.first_time);
      S.set("cracks.macro_crack.first_x_m", m.first_x);
      S.set("cracks.macro_crack.first_y_m", m.first_y);
      S.set("cracks.macro_crack.nucleation_median_abs_x_m", m.nucleation_median_abs_x);
      S.set("cracks.macro_crack.nucleation_count", m.nucleation_count);
      S.set("cracks.macro_crack.median_abs_y_m", m.median_abs_y);
    }

    /// Fragments over the damage clock (run.h5 only): the bonds intact at
    /// each time are those intact at the end and those of later cracks.
    void report_fragment_history(RunContext &ctx, const dem::Model &model, const std::vector<double> &crack_times,
                                 double span, double interval)
    {
      const auto &c = model.contacts();
      std::vector<std::pair<std::uint32_t, std::uint32_t>> broken;
      for (const auto &crack : model.cracks())
        broken.emplace_back(crack.i, crack.j);
      std::vector<double> times;
      for (double s = 0; s <= span; s += interval)
        times.push_back(s);
      const auto h = analysis::fragment_history(analysis::disc_volumes(model.particles().radius, model.thickness()),
                                                analysis::intact_bond_pairs(c.i, c.j, c.state, dem::contact_bonded),
                                                broken, crack_times, times);
      ctx.results.write_vector("/dem/fragments/history/time", h.time, "s");
      ctx.results.write_vector("/dem/fragments/history/count", h.count, "1");
      ctx.results.write_vector("/dem/fragments/history/largest", h.largest, "m^3");
      ctx.results.write_vector("/dem/fragments/history/d50", h.d50, "m^3");
    }
  } // namespace

  CrackReport report_cracks_and_fragments(RunContext &ctx, const dem::Model &model, const grains::DiscSpecimen &disc,
                                          const CrackPatternSettings &settings, double time_offset,
                                          double damage_span, double damage_interval)
  {
    CrackReport report;
    const auto &cracks = model.cracks();
    report_crack_shares(ctx.summary, cracks);
    model.write_cracks(ctx.results);
    const CrackSet set = collect_cracks(cracks, disc.centre(), time_offset, report);
    ctx.results.write_vector("/dem/tension_crack_orientation_histogram", report.tension_orientation_histogram,
                             "count per 10 degrees from the loading axis");
    if (!cracks.empty())
      report_crack_field(ctx, disc, settings, damage_span, damage_interval, set, report);
    report_fragments_and_macro_crack(ctx, model, set, settings, report);
    report_fragment_history(ctx, model, report.times, damage_span, damage_interval);
    return report;
  }

  void report_energies(io::Summary &S, const dem::Energies &e)
  {
    S.set("energy.kinetic_J", e.kinetic_translational + e.kinetic_rotational);
    S.set("energy.strain_J", e.strain_linear + e.strain_bond);
    S.set("energy.slip_work_J", e.slip_work);
    S.set("energy.damping_work_J", e.local_damping_work + e.viscous_damping_work);
    S.set("energy.broken_bond_energy_J", e.broken_bond_energy);
    S.set("energy.input_work_J", e.input_work());
    S.set("energy.residual_J", e.residual());
    S.set("energy.per_unit_thickness_note", "energies are of the 2D model of thickness t; divide by t for J/m");
  }

  GaugeStressState disc_gauge_stress(const std::vector<double> &gauge_x, double gauge_radius, double diameter,
                                     double thickness, double flattening_deg)
  {
    GaugeStressState state;
    state.solution = flattening_deg > 0 ? "Hondros: uniform radial pressure over the loading angle of the flats"
                                        : "two opposite point loads";
    state.stress_per_force_sum = 1 / (M_PI * diameter * thickness);
    const double half_angle = 0.5 * flattening_deg * M_PI / 180;
    for (const double x : gauge_x)
      if (std::abs(x) + gauge_radius < 0.45 * diameter) // nearer a face the contact's crushing rules
        state.ratios.push_back(analysis::gauge_stress_ratios(x, 0, gauge_radius, diameter, half_angle));
      else
        state.ratios.push_back(std::nullopt);
    return state;
  }

  analysis::DiscElasticity report_gauge_elasticity(io::Summary &S, const GaugeStressState &state,
                                                   const std::vector<std::size_t> &window,
                                                   const std::vector<double> &force_a,
                                                   const std::vector<double> &force_b,
                                                   const std::vector<std::vector<double>> &eps_xx,
                                                   const std::vector<std::vector<double>> &eps_yy)
  {
    analysis::DiscElasticity first;
    first.why_not = "SG1 lies where the static solution (" + state.solution + ") does not hold";
    for (std::size_t g = 0; g < state.ratios.size(); ++g)
      {
        if (!state.ratios[g])
          continue;
        const std::string key = "specimen_gauges.SG" + std::to_string(g + 1) + ".";
        std::vector<double> sigma, exx, eyy;
        for (const std::size_t i : window)
          {
            sigma.push_back((force_a[i] + force_b[i]) * state.stress_per_force_sum);
            exx.push_back(eps_xx[g][i]);
            eyy.push_back(eps_yy[g][i]);
          }
        const auto fit = analysis::fit_disc_elasticity(sigma, exx, eyy, *state.ratios[g]);
        if (g == 0)
          first = fit;
        S.set(key + "elastic_fit_samples", fit.samples);
        if (!fit.measured)
          {
            S.set(key + "elastic_fit", "not measured: " + fit.why_not);
            continue;
          }
        S.set(key + "elastic_modulus_Pa", fit.modulus);
        S.set(key + "poisson_ratio", fit.poisson);
        S.set(key + "elastic_fit_relative_rms", fit.relative_rms);
        if (g == 0)
          {
            S.set("specimen.elastic_fit_solution", state.solution);
            S.set("specimen.elastic_modulus_Pa", fit.modulus);
            S.set("specimen.poisson_ratio", fit.poisson);
          }
      }
    return first;
  }
} // namespace kolsky::scenes
