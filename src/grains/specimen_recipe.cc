// The specimen recipe: parameters, then packing, grains (tessellation or
// image) and bonds. doc/model.md 2.1-2.3.
#include <kolsky/core/input_error.h>
#include <kolsky/core/interrupt.h>
#include <kolsky/dem/contact_class_input.h>
#include <kolsky/grains/image_grains.h>
#include <kolsky/grains/specimen_recipe.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace kolsky::grains
{
  using core::InputError;

  SpecimenData::Bonds bonds_of(const dem::Model &model)
  {
    SpecimenData::Bonds b;
    const dem::Contacts &c = model.contacts();
    for (std::size_t k = 0; k < c.size(); ++k)
      if (c.state[k] & dem::contact_bonded)
        {
          b.i.push_back(c.i[k]);
          b.j.push_back(c.j[k]);
          b.klass.push_back(c.klass[k]);
          b.tensile.push_back(c.tensile[k]);
          b.cohesion.push_back(c.cohesion[k]);
        }
    return b;
  }

  std::size_t build_specimen_model(const SpecimenData &d, const dem::ContactParameters &parameters,
                                   dem::Model &model)
  {
    if (parameters.transgranular.size() < d.grains.minerals.size())
      throw InputError("specimen: " + std::to_string(d.grains.minerals.size()) + " minerals but " +
                       std::to_string(parameters.transgranular.size()) + " transgranular parameter sets");
    const auto &P = d.packing;
    for (std::size_t p = 0; p < P.size(); ++p)
      {
        if (p % 65536 == 0)
          core::throw_if_stop_requested("building the specimen's particles");
        const std::uint32_t g = d.grains.particle_grain[p];
        const std::uint32_t m = d.grains.grain_mineral[g];
        model.add_particle(P.centres[p].x(), P.centres[p].y(), P.radii[p], d.mineral_density.at(m),
                           std::uint8_t(m), std::int32_t(g));
      }
    const std::size_t n = model.bond_touching_pairs(d.bond_gap, parameters, d.bond_seed);
    if (!d.bonds.i.empty())
      {
        const auto b = bonds_of(model);
        if (b.i != d.bonds.i || b.j != d.bonds.j || b.klass != d.bonds.klass || b.tensile != d.bonds.tensile ||
            b.cohesion != d.bonds.cohesion)
          throw InputError("specimen: the bonds made again (" + std::to_string(b.size()) +
                           ") differ from the specimen file's (" + std::to_string(d.bonds.size()) +
                           "): other contact parameters or another DEM version");
      }
    return n;
  }

  using dealii::Patterns::Anything;
  using dealii::Patterns::Double;
  using dealii::Patterns::Integer;
  using dealii::Patterns::Selection;

  struct SpecimenRecipe::Impl
  {
    static void declare(core::ParameterSet &prm)
    {
      declare_specimen(prm);
      declare_grains(prm);
      declare_minerals(prm);
      declare_intergranular(prm);
    }

    static void declare_specimen(core::ParameterSet &prm)
    {
      auto s = prm.subsection("Specimen");
      prm.declare("Shape", "disc", Selection("disc|rectangle"), "Outline of the specimen, centred at the origin.");
      prm.declare("Diameter", "0.05", Double(0), "Disc diameter, m (doc/model.md 2.1: 50 mm).");
      prm.declare("Width", "0.05", Double(0), "Rectangle width (x), m.");
      prm.declare("Height", "0.05", Double(0), "Rectangle height (y), m.");
      prm.declare("Thickness", "0.025", Double(0), "Out-of-plane thickness t, m.");
      prm.declare("Minimum radius", "0.08e-3", Double(0), "R_min of the truncated Gaussian, m.");
      prm.declare("Radius ratio", "1.66", Double(1), "R_max / R_min.");
      prm.declare("Radius mean", "0.1064e-3", Double(0),
                  "Mean of the Gaussian before truncation to [R_min, R_max], m; the default is the window's "
                  "centre (46,000 particles in the 50 mm disc at area fraction 0.82). 0.085e-3 with std "
                  "0.01e-3 gives the paper's count more nearly (62,600 of 68,693) at area fraction 0.815.");
      prm.declare("Radius std", "0.02e-3", Double(0), "Standard deviation of the Gaussian before truncation, m.");
      prm.declare("Seed", "1", Integer(0), "Seed of the packing, the grains and the bond strengths.");
      prm.declare("Front origin", "0, 0", dealii::Patterns::List(Double(), 2, 2),
                  "x, y where the packing's advancing front starts (specimen centre at 0, 0), m, at least "
                  "four maximum radii inside the edge. The discs around the start are more ordered and "
                  "better coordinated, so that spot is stiffer (a centre gauge of the 50 mm disc reads E "
                  "= 65 GPa there, against 37 GPa elsewhere) and breaks by stretch last. A disc loaded "
                  "across its centre should start the front near the rim, off the loading axis, as the "
                  "main job does (0, 0.023 on its 50 mm disc).");
      prm.declare("Bond gap", "1e-7", Double(0),
                  "Pairs whose surfaces are at most this far apart are bonded (and count as contacts in the "
                  "packing statistics), m.");
      prm.declare("Reference modulus", "95e9", Double(0),
                  "E of the linear contact law that turns the largest residual overlap into a force, Pa.");
    }

    static void declare_grains(core::ParameterSet &prm)
    {
      auto s = prm.subsection("Grains");
      prm.declare("Source", "synthetic", Selection("synthetic|image"),
                  "synthetic: a power-diagram tessellation with the mineral fractions and grain sizes of "
                  "subsection Minerals; image: grains read from an image.");
      prm.declare("Fraction tolerance", "0.01", Double(0, 1),
                  "synthetic: largest |achieved - target| area fraction accepted for any mineral.");
      prm.declare("Image", "", Anything(), "image: a colour image (thin section), relative to this file.");
      prm.declare("Element maps", "", Anything(),
                  "image: instead of Image, grey images of one size read as the channels of one image (comma list).");
      prm.declare("Classifier", "thresholds", Selection("thresholds|kmeans"),
                  "thresholds: windows per channel from the Mineral table (first matching row wins); kmeans: "
                  "k-means in CIELAB with one cluster a name of Cluster minerals.");
      prm.declare("Mineral table", "", Anything(), "thresholds: the CSV table of windows (see MineralTable).");
      prm.declare("Cluster minerals", "", Anything(),
                  "kmeans: mineral names, darkest cluster first (by mean L*).");
      prm.declare("Void phases", "", Anything(),
                  "Classes of the table or cluster list that are not minerals (mount, holes): their pixels are gaps.");
      prm.declare("Blur pixels", "0", Integer(0), "kmeans: median filter aperture before clustering (0 = none).");
      prm.declare("Morphology pixels", "3", Integer(0), "Opening and closing disc width per class, pixels.");
      prm.declare("Minimum grain pixels", "30", Integer(1), "Patches and grains smaller than this are absorbed.");
      prm.declare("Image width", "0", Double(0),
                  "Physical width of the whole image, m; 0 fits the specimen into the image (shorter side).");
    }

    static void declare_minerals(core::ParameterSet &prm)
    {
      auto s = prm.subsection("Minerals");
      prm.declare("Names", "quartz, feldspar, biotite, others", Anything(), "Mineral names; TG set m is name m.");
      prm.declare("Fractions", "0.279, 0.498, 0.196, 0.027", Anything(), "Area (volume) fractions, Table 3.");
      prm.declare("Mean grain sizes", "1.43e-3, 2.42e-3, 0.98e-3, 1.17e-3", Anything(),
                  "Mean grain diameters, m (Table 3).");
      prm.declare("Size spreads", "3.2, 5.4, 2.6, 3.7", Anything(),
                  "d_max / d_min of the grain diameters (Table 1; Table 3 for others).");
      prm.declare("Densities", "2650, 2600, 3050, 1650", Anything(), "kg/m^3 (Table 3).");
      prm.declare("Moduli", "95e9, 35e9, 32e9, 5.8e9", Anything(), "E of the linear part and of the TG bond, Pa.");
      prm.declare("Stiffness ratios", "1.0, 1.8, 2.0, 4.0", Anything(), "k_n / k_s of both parts.");
      prm.declare("Frictions", "0.13, 0.16, 0.31, 0.44", Anything(), "Coulomb coefficient mu.");
      prm.declare("Friction angles", "7.5, 9.2, 17.3, 23.7", Anything(), "phi of the TG shear envelope, degrees.");
      prm.declare("Cohesions", "196e6, 142e6, 116e6, 25e6", Anything(), "Mean TG cohesion, Pa.");
      prm.declare("Cohesion stds", "42e6, 28e6, 22e6, 0", Anything(), "Std of TG cohesion, Pa.");
      prm.declare("Tensile strengths", "105e6, 90e6, 72e6, 12e6", Anything(), "Mean TG tensile strength, Pa.");
      prm.declare("Tensile strength stds", "22e6, 18e6, 14e6, 0", Anything(), "Std of TG tensile strength, Pa.");
    }

    static void declare_intergranular(core::ParameterSet &prm)
    {
      auto s = prm.subsection("Intergranular");
      // Table 3's intergranular values.
      dem::ContactClassInput::declare(prm, {"0.2e9", "1.5", "0.8", "0.2e9", "3.0", "38.6", "50e6", "0", "23e6", "0"});
      dem::ContactClassInput::declare_bond_law(
        prm,
        "Weight of the bending moment in the bond stress of every bond, intergranular and transgranular "
        "(doc/model.md 2.3): 1 is PFC's parallel bond, 0 the paper's force-only eqs. 6-8.",
        "Every bonded contact, intergranular and transgranular: true lets the linear part slide at "
                  "mu |F_n| under its intact bond (PFC's linear parallel bond); false, the paper's eq. 9, makes "
                  "mu the residual friction of the broken contact, so that a bonded contact is elastic in shear. "
                  "Sliding under the bond raises the granite's Poisson's ratio from 0.22 to 0.42 (with 30 GPa "
                  "grain boundaries).");
    }

    // The front's first discs must clear the rim row the front grows out to meet.
    std::string front_origin_expectation() const
    {
      std::ostringstream text;
      text << "expected a start at least four maximum radii (" << std::setprecision(3) << 4e3 * pack_.radii.r_max
           << " mm) inside the specimen's edge";
      return text.str();
    }

    void parse(const core::ParameterSet &prm_in)
    {
      auto &prm = const_cast<core::ParameterSet &>(prm_in);
      parse_specimen(prm);
      parse_minerals(prm);
      parse_intergranular(prm);
      parse_grains(prm);
      if (synthetic_)
        check_grain_count(prm);
    }

    void parse_specimen(core::ParameterSet &prm)
    {
      auto s = prm.subsection("Specimen");
      auto &S = pack_.shape;
      S.kind  = prm.get("Shape") == "disc" ? SpecimenShape::Kind::disc : SpecimenShape::Kind::rectangle;
      S.radius = 0.5 * prm.get_double("Diameter");
      S.width  = prm.get_double("Width");
      S.height = prm.get_double("Height");
      thickness_ = prm.get_double("Thickness");
      auto &D    = pack_.radii;
      D.r_min    = prm.get_double("Minimum radius");
      D.r_max    = D.r_min * prm.get_double("Radius ratio");
      D.mean     = prm.get_double("Radius mean");
      D.std      = prm.get_double("Radius std");
      seed_      = std::uint64_t(prm.get_integer("Seed"));
      pack_.seed = seed_;
      const auto origin = prm.get_double_list("Front origin");
      pack_.front_origin = Eigen::Vector2d(origin[0], origin[1]);
      gap_       = prm.get_double("Bond gap");
      ref_modulus_ = prm.get_double("Reference modulus");
      prm.require(thickness_ > 0, "Thickness", "a positive thickness in m");
      prm.require(D.r_min > 0, "Minimum radius", "a positive radius in m");
      prm.require(D.std > 0, "Radius std", "a positive standard deviation in m");
      const double extent = S.kind == SpecimenShape::Kind::disc ? 2 * S.radius : std::min(S.width, S.height);
      prm.require(extent > 10 * D.r_max, S.kind == SpecimenShape::Kind::disc ? "Diameter" : "Width",
                  "a specimen at least 10 maximum radii across");
      // The truncated law needs mass inside the window.
      const double z_lo = (D.r_min - D.mean) / D.std, z_hi = (D.r_max - D.mean) / D.std;
      prm.require(std::erf(z_hi / std::sqrt(2.0)) - std::erf(z_lo / std::sqrt(2.0)) > 1e-3, "Radius mean",
                  "a Gaussian with at least 0.1 % of its mass inside [R_min, R_max]");
      prm.require(S.holds(pack_.front_origin, 4 * D.r_max), "Front origin", front_origin_expectation());
      const double n = S.area() * 0.85 / (M_PI * D.truncated_mean_square());
      expected_particles_ = n;
      prm.require(n < 2e7, "Minimum radius", "at most 20 million particles in the specimen (about " +
                                               std::to_string(std::llround(n)) + " now)");
    }

    void parse_minerals(core::ParameterSet &prm)
    {
      auto s = prm.subsection("Minerals");
      names_ = prm.get_list("Names");
      prm.require(!names_.empty() && names_.size() < 250, "Names", "1 to 249 mineral names");
      auto list = [&](const char *entry) {
        const auto v = prm.get_double_list(entry);
        prm.require(v.size() == names_.size(), entry,
                    std::to_string(names_.size()) + " values, one for each of Names");
        for (const double x : v)
          prm.require(x >= 0, entry, "non-negative values");
        return v;
      };
      const auto fr = list("Fractions"), sz = list("Mean grain sizes"), sp = list("Size spreads"),
                 rho = list("Densities"), E = list("Moduli"), kr = list("Stiffness ratios"), mu = list("Frictions"),
                 phi = list("Friction angles"), c = list("Cohesions"), cs = list("Cohesion stds"),
                 t = list("Tensile strengths"), ts = list("Tensile strength stds");
      double sum = 0;
      for (const double f : fr)
        sum += f;
      prm.require(std::abs(sum - 1) < 0.01, "Fractions", "fractions that add up to 1 (they add up to " +
                                                           std::to_string(sum) + ")");
      targets_.clear();
      density_ = rho;
      params_.transgranular.clear();
      for (std::size_t m = 0; m < names_.size(); ++m)
        {
          prm.require(sz[m] > 0, "Mean grain sizes", "positive sizes in m");
          prm.require(sp[m] >= 1, "Size spreads", "spreads d_max/d_min of at least 1");
          prm.require(rho[m] > 0, "Densities", "positive densities in kg/m^3");
          prm.require(E[m] > 0 && kr[m] > 0, E[m] > 0 ? "Stiffness ratios" : "Moduli", "positive values");
          prm.require(phi[m] < 89, "Friction angles", "angles below 89 degrees");
          targets_.push_back({names_[m], fr[m], sz[m], sp[m]});
          params_.transgranular.push_back(
            {names_[m], E[m], kr[m], mu[m], E[m], kr[m], phi[m], c[m], cs[m], t[m], ts[m]});
        }
    }

    void parse_intergranular(core::ParameterSet &prm)
    {
      auto s = prm.subsection("Intergranular");
      params_.intergranular = dem::ContactClassInput::parse(prm, "IG");
      dem::ContactClassInput::parse_bond_law(prm, params_);
    }

    void parse_grains(core::ParameterSet &prm)
    {
      auto s = prm.subsection("Grains");
      synthetic_ = prm.get("Source") == "synthetic";
      tolerance_ = prm.get_double("Fraction tolerance");
      kmeans_    = prm.get("Classifier") == "kmeans";
      blur_      = int(prm.get_integer("Blur pixels"));
      cleaning_  = {int(prm.get_integer("Morphology pixels")), int(prm.get_integer("Minimum grain pixels"))};
      image_width_ = prm.get_double("Image width");
      voids_       = prm.get_list("Void phases");
      if (!synthetic_)
        parse_image_grains(prm);
    }

    /// The tessellation draws grains until they cover the specimen: grains
    /// smaller than the particles would hold none, and sizes far too small
    /// would draw grains without end. Counted here from the mean grain area
    /// of each mineral's uniform law of diameters in [d_min, d_max].
    void check_grain_count(core::ParameterSet &prm) const
    {
      double fraction_sum = 0, grains = 0;
      for (const auto &t : targets_)
        fraction_sum += t.fraction;
      for (const auto &t : targets_)
        {
          const double d_min = 2 * t.mean_size / (1 + t.spread), d_max = t.spread * d_min;
          const double mean_area = M_PI / 4 * (d_min * d_min + d_min * d_max + d_max * d_max) / 3;
          grains += t.fraction / fraction_sum * pack_.shape.area() / mean_area;
        }
      if (grains <= expected_particles_)
        return;
      auto minerals = prm.subsection("Minerals");
      prm.fail("Mean grain sizes", "expected grains larger than the particles: these sizes make about " +
                                     core::message_number(grains) + " grains for about " +
                                     core::message_number(expected_particles_) + " particles");
    }

    /// Grains from an image: its files, the classifier and what its classes
    /// map to (inside subsection Grains).
    void parse_image_grains(core::ParameterSet &prm)
    {
      image_ = prm.get_input_file("Image", true);
      maps_.clear();
      const auto listed = prm.get_list("Element maps");
      if (!listed.empty())
        {
          prm.require(image_.empty(), "Element maps", "either Image or Element maps, not both");
          for (const auto &f : listed)
            {
              std::filesystem::path p(f);
              if (p.is_relative() && prm.file())
                p = prm.file()->directory() / p;
              prm.require(std::filesystem::is_regular_file(p), "Element maps",
                          "existing image files ('" + p.string() + "' is not one)");
              maps_.push_back(p.string());
            }
        }
      prm.require(!image_.empty() || !maps_.empty(), "Image", "an image file (or Element maps) for Source = image");
      // Decoded whole here, so that a file a run cannot use fails --validate too.
      if (!image_.empty())
        if (const std::string problem = image_problem(image_); !problem.empty())
          prm.fail("Image", "expected an image file OpenCV can decode: " + problem);
      for (const auto &f : maps_)
        if (const std::string problem = image_problem(f); !problem.empty())
          prm.fail("Element maps", "expected image files OpenCV can decode ('" + f + "': " + problem + ")");
      std::vector<std::string> classes;
      if (kmeans_)
        {
          prm.require(maps_.empty(), "Classifier", "thresholds for element maps (kmeans needs a colour Image)");
          cluster_names_ = prm.get_list("Cluster minerals");
          prm.require(!cluster_names_.empty(), "Cluster minerals", "the mineral names of the clusters");
          classes = cluster_names_;
        }
      else
        {
          const std::string table = prm.get_input_file("Mineral table");
          table_      = prm.read_referenced("Mineral table", [&] { return MineralTable::read(table); });
          classes     = table_.minerals;
          const int channels = maps_.empty() ? 3 : int(maps_.size());
          prm.require(int(table_.channels.size()) == channels, "Mineral table",
                      "expected a table of " + std::to_string(channels) + " channels, one for each of the image's; it has " +
                        std::to_string(table_.channels.size()));
        }
      std::vector<std::string> used;
      for (const auto &c : classes)
        if (std::find(voids_.begin(), voids_.end(), c) == voids_.end())
          used.push_back(c);
      require_mineral_parameters(
        used, names_, kmeans_ ? prm.location("Cluster minerals") : table_.source);
      // The class -> mineral id map (voids: unclassified).
      class_mineral_.clear();
      for (const auto &c : classes)
        {
          const auto it = std::find(names_.begin(), names_.end(), c);
          class_mineral_.push_back(std::find(voids_.begin(), voids_.end(), c) != voids_.end() || it == names_.end()
                                     ? unclassified
                                     : std::uint8_t(it - names_.begin()));
        }
    }

    SpecimenData build(const SpecimenContext &ctx)
    {
      SpecimenData d;
      d.packing = pack(ctx.summary);
      if (ctx.check_stop)
        ctx.check_stop();
      d.grains = make_grains(ctx, d.packing);
      if (ctx.check_stop)
        ctx.check_stop();
      make_bonds(ctx, d);
      return d;
    }

  private:
    using clock = std::chrono::steady_clock;

    Packing pack(io::Summary &S) const
    {
      const auto t0         = clock::now();
      Packing packing       = build_packing(pack_);
      const double t_pack   = std::chrono::duration<double>(clock::now() - t0).count();
      const auto ps         = packing_statistics(packing, gap_, ref_modulus_, thickness_);
      S.set("packing.particles", ps.particles);
      S.set("packing.area_fraction", ps.area_fraction);
      S.set("packing.coordination_number", ps.coordination_number);
      S.set("packing.fabric_anisotropy", ps.fabric_anisotropy);
      S.set("packing.max_overlap_m", ps.max_overlap);
      S.set("packing.max_overlap_force_N", ps.max_overlap_force);
      S.set("packing.relaxation_sweeps", int(packing.relaxation_sweeps));
      double mean_r = 0;
      for (const double r : packing.radii)
        mean_r += r / double(packing.size());
      S.set("packing.radius_mean_m", mean_r);
      S.set("packing.radius_law_mean_m", pack_.radii.truncated_mean());
      S.set("packing.build_time_s", t_pack);
      return packing;
    }

    GrainMap make_grains(const SpecimenContext &ctx, const Packing &packing) const
    {
      io::Summary &S = ctx.summary;
      const auto t1  = clock::now();
      GrainMap map;
      if (synthetic_)
        {
          TessellationParameters T;
          T.minerals           = targets_;
          T.seed               = seed_ + 1;
          T.fraction_tolerance = tolerance_;
          TessellationReport rep;
          try
            {
              map = synthetic_grains(packing, T, &rep);
            }
          catch (const core::RunAborted &)
            {
              throw; // a stop asked for, not a tessellation that failed
            }
          catch (const std::runtime_error &e)
            {
              throw core::RunAborted(std::string(e.what()) + " (specimen too small for its grains?)");
            }
          S.set("grains.iterations", int(rep.iterations));
        }
      else
        map = grains_from_image(ctx, packing);
      S.set("grains.build_time_s", std::chrono::duration<double>(clock::now() - t1).count());
      const auto gs = grain_statistics(packing, map);
      S.set("grains.count", gs.grains);
      S.set("grains.mean_size_m", gs.mean_size);
      S.set("grains.particles_per_grain", gs.particles_per_grain);
      S.set("grains.min_particles", gs.min_particles);
      S.set("grains.max_particles", gs.max_particles);
      for (std::size_t m = 0; m < gs.minerals.size(); ++m)
        {
          const auto &M       = gs.minerals[m];
          const std::string k = "grains." + M.name;
          S.set(k + ".fraction", M.fraction);
          if (synthetic_)
            S.set(k + ".target_fraction", targets_[m].fraction);
          S.set(k + ".count", M.grains);
          S.set(k + ".mean_size_m", M.mean_size);
          S.set(k + ".max_size_m", M.max_size);
          S.set(k + ".particles_per_grain", M.particles_per_grain);
        }
      return map;
    }

    /// Bonds, through the DEM engine's own bonding rule.
    void make_bonds(const SpecimenContext &ctx, SpecimenData &d) const
    {
      io::Summary &S    = ctx.summary;
      d.mineral_density = density_;
      d.thickness       = thickness_;
      d.bond_gap        = gap_;
      d.bond_seed       = seed_ + 2;
      dem::ModelOptions o;
      o.thickness = thickness_;
      o.threads   = ctx.threads;
      dem::Model model(o, params_);
      core::throw_if_stop_requested("bonding the specimen");
      build_specimen_model(d, params_, model);
      d.bonds        = bonds_of(model);
      std::size_t ig = 0;
      for (const auto k : d.bonds.klass)
        ig += k == 0;
      S.set("bonds.count", d.bonds.size());
      S.set("bonds.intergranular", ig);
      S.set("bonds.transgranular", d.bonds.size() - ig);
      S.set("bonds.per_particle", 2.0 * double(d.bonds.size()) / double(d.packing.size()));
    }

    GrainMap grains_from_image(const SpecimenContext &ctx, const Packing &packing) const
    {
      io::Summary &S   = ctx.summary;
      const cv::Mat im = maps_.empty() ? read_image(image_) : read_channels(maps_);
      cv::Mat classes  = kmeans_ ? classify_kmeans(im, cluster_names_.size(), seed_, blur_)
                                 : classify_thresholds(im, table_);
      // Classes to mineral ids of Names; void phases become gaps.
      cv::Mat labels(classes.size(), CV_8U);
      for (int y = 0; y < classes.rows; ++y)
        for (int x = 0; x < classes.cols; ++x)
          {
            const std::uint8_t c = classes.at<std::uint8_t>(y, x);
            labels.at<std::uint8_t>(y, x) = c == unclassified ? c : class_mineral_.at(c);
          }
      S.set("image.unclassified_fraction", double(cv::countNonZero(labels == unclassified)) / double(labels.total()));
      labels = clean_labels(labels, cleaning_);
      SegmentationParameters seg;
      seg.min_grain_pixels = cleaning_.min_grain_pixels;
      const ImageGrains G = segment_grains(labels, seg);
      S.set("image.grains", G.grains.size());
      S.set("image.width_px", im.cols);
      S.set("image.height_px", im.rows);
      for (std::size_t m = 0; m < names_.size(); ++m)
        S.set("image." + names_[m] + ".pixel_fraction",
              double(cv::countNonZero(labels == int(m))) / double(labels.total()));
      write_mineral_png(labels, (ctx.output_folder / "image_minerals.png").string());
      write_grain_png(G.grain_labels, (ctx.output_folder / "image_grains.png").string());
      const double width = image_width_ > 0 ? image_width_
                                            : fitting_image_width(pack_.shape, im.cols, im.rows);
      std::size_t gaps = 0;
      auto map = map_grains_to_particles(packing, G, names_, width, &gaps);
      S.set("image.width_m", width);
      S.set("image.particles_in_gaps", gaps);
      return map;
    }

  public: // read by SpecimenRecipe
    PackingParameters pack_;
    double thickness_ = 0, gap_ = 0, ref_modulus_ = 0, tolerance_ = 0.01, image_width_ = 0;
    double expected_particles_ = 0; ///< of the packing, from the area and the radius law
    std::uint64_t seed_ = 1;
    std::vector<std::string> names_, voids_, cluster_names_, maps_;
    std::vector<MineralTarget> targets_;
    std::vector<double> density_;
    dem::ContactParameters params_;
    bool synthetic_ = true, kmeans_ = false;
    int blur_ = 0;
    CleaningParameters cleaning_;
    MineralTable table_;
    std::vector<std::uint8_t> class_mineral_;
    std::string image_;
  };

  SpecimenRecipe::SpecimenRecipe() : impl_(std::make_unique<Impl>()) {}
  SpecimenRecipe::~SpecimenRecipe() = default;
  void SpecimenRecipe::declare(core::ParameterSet &prm) { Impl::declare(prm); }
  void SpecimenRecipe::parse(const core::ParameterSet &prm) { impl_->parse(prm); }
  void SpecimenRecipe::flatten(double loading_angle_deg, const std::string &setting)
  {
    auto &shape = impl_->pack_.shape;
    if (shape.kind != SpecimenShape::Kind::disc)
      throw InputError(setting + ": a flattened Brazilian disc is cut from a disc; set Specimen/Shape = disc or "
                                 "Flattening angle = 0");
    shape = SpecimenShape::flattened(shape.radius, loading_angle_deg);
    if (!shape.holds(impl_->pack_.front_origin, 4 * impl_->pack_.radii.r_max))
      throw InputError("Specimen/Front origin: " + impl_->front_origin_expectation() + ", here of the flattened disc (" +
                       setting + ")");
  }
  SpecimenData SpecimenRecipe::build(const SpecimenContext &ctx) const { return impl_->build(ctx); }
  const dem::ContactParameters &SpecimenRecipe::contact_parameters() const { return impl_->params_; }
  double SpecimenRecipe::thickness() const { return impl_->thickness_; }
} // namespace kolsky::grains
