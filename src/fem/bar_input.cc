#include <kolsky/fem/bar_input.h>

#include <sstream>

namespace kolsky::fem
{
  namespace
  {
    using dealii::Patterns::Anything;
    using dealii::Patterns::Bool;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    using dealii::Patterns::Selection;

    std::string number(double v)
    {
      std::ostringstream out;
      out << v;
      return out.str();
    }

    /// A mesh neither too coarse to mean anything nor too large to hold:
    /// at least min_bar_cells_along cells along the bar and at most
    /// max_bar_cells in all, counted before any is made.
    void check_mesh_size(const core::ParameterSet &prm, const BarSettings &bar)
    {
      const BarCellCount count = bar_cell_count(bar);
      prm.require(count.along >= min_bar_cells_along, "Element size",
                  "expected a size that gives at least " + number(min_bar_cells_along) +
                    " cells along the bar's length " + number(bar.length) + " m; this one gives " +
                    number(count.along));
      if (count.total() <= max_bar_cells)
        return;
      const std::string size =
        (bar.model == BarModel::fem1d ? "" : number(count.along) + " x " + number(count.across) + " = ") +
        number(count.total()) + " cells";
      const bool lateral_too_many = bar.lateral_cells > 0 && count.along <= max_bar_cells;
      prm.fail(lateral_too_many ? "Lateral cells" : "Element size",
               "expected a mesh of at most " + number(max_bar_cells) + " cells for the bar of length " +
                 number(bar.length) + " m; this gives " + size);
    }
  } // namespace

  void BarInput::declare(core::ParameterSet &prm, const std::string &subsection, const BarSettings &d,
                         const Options &options)
  {
    auto s = prm.subsection(subsection);
    const std::string models = "fem1d|fem2d|axisymmetric" + (options.other_models.empty() ? "" : "|" + options.other_models);
    prm.declare("Model", to_string(d.model), Selection(models),
                "fem1d: elementary rod on a 1D mesh; fem2d: plane-stress strip of width = diameter "
                "(Rayleigh-Lamb dispersion); axisymmetric: round bar in r-z (Pochhammer-Chree dispersion)" +
                  (options.other_models_help.empty() ? std::string(".") : "; " + options.other_models_help + "."));
    prm.declare("Cross section", to_string(d.cross_section), Selection("strip|round"),
                "Area convention: strip, A = diameter x thickness; round, A = pi d^2/4 (for fem2d the strip "
                "then has the equivalent thickness pi d/4; axisymmetric is always round).");
    prm.declare("Length", number(d.length), Double(0), "Bar length, m (paper: incident 1.5 m, transmitted 0.75 m).");
    prm.declare("Diameter", number(d.diameter), Double(0), "Bar diameter (fem2d: strip width), m.");
    if (options.thickness)
      prm.declare("Thickness", number(d.thickness), Double(0), "Out-of-plane thickness t of the strip convention, m.");
    prm.declare("Young's modulus", number(d.youngs_modulus), Double(0), "E, Pa.");
    prm.declare("Density", number(d.density), Double(0), "rho, kg/m^3.");
    prm.declare("Poisson ratio", number(d.poisson_ratio), Double(-0.99, 0.4999), "nu.");
    prm.declare("Element order", std::to_string(d.degree), Integer(1, 4), "p of the FE_Q elements on Gauss-Lobatto points.");
    prm.declare("Element size", number(d.element_size), Double(0), "Target element edge length, m.");
    prm.declare("Lateral cells", std::to_string(d.lateral_cells), Integer(0),
                "Cells across the width (fem2d) or the radius (axisymmetric); 0 takes them from the element size.");
    if (options.end_conditions)
      {
        prm.declare("Far end", to_string(d.end_condition[1]), Selection("dashpot|free|fixed"),
                    "The end at x = length: dashpot (non-reflecting), free or fixed.");
        prm.declare("Loaded end absorbs after pulse", d.loaded_end_absorbs_after_pulse ? "true" : "false", Bool(),
                    "The loaded end becomes a dashpot once the prescribed pulse is over.");
      }
    prm.declare("Dashpot normal speed", d.dashpot_uses_p_wave_speed ? "p-wave" : "bar", Selection("bar|p-wave"),
                "2D models: normal dashpot rho c per unit area with c = c0 (bar: impedance of the fundamental "
                "mode) or c = c_P (Lysmer-Kuhlemeyer body-wave value); the tangential one uses c_S.");
    prm.declare("Safety factor", number(d.safety_factor), Double(0, 1),
                "dt_stable = safety x 2/sqrt(lambda_max(M^-1 K)).");
    // `auto` follows preferred_stiffness_operator(), the choice `kolsky bench fem` measured.
    prm.declare("Stiffness operator", to_string(d.stiffness_operator), Selection("auto|sparse matrix|matrix-free"),
                "How K u is computed: sparse matrix (assembled once), matrix-free (cell by cell from the element "
                "matrices, no global matrix) or auto, the faster of the two for the model and order as measured "
                "by `kolsky bench fem` (examples/wave-fidelity/README.md). Both give the same product to round-off.");
  }

  BarSettings BarInput::parse(const core::ParameterSet &prm, const std::string &subsection, const std::string &name,
                              const Options &options)
  {
    auto s = prm.subsection(subsection);
    BarSettings bar;
    bar.name = name;
    bar.model = parse_bar_model(prm.get("Model"));
    bar.cross_section = parse_cross_section(prm.get("Cross section"));
    if (bar.model == BarModel::axisymmetric && bar.cross_section == CrossSection::strip)
      prm.fail("Cross section", "round for the axisymmetric model (a round bar)");
    bar.length = prm.get_positive("Length");
    bar.diameter = prm.get_positive("Diameter");
    if (options.thickness)
      bar.thickness = prm.get_positive("Thickness");
    bar.youngs_modulus = prm.get_positive("Young's modulus");
    bar.density = prm.get_positive("Density");
    bar.poisson_ratio = prm.get_double("Poisson ratio");
    bar.degree = unsigned(prm.get_integer("Element order"));
    bar.element_size = prm.get_positive("Element size");
    bar.lateral_cells = unsigned(prm.get_integer("Lateral cells"));
    check_mesh_size(prm, bar);
    if (options.end_conditions)
      {
        bar.end_condition[0] = EndCondition::free;
        bar.end_condition[1] = parse_end_condition(prm.get("Far end"));
        bar.loaded_end_absorbs_after_pulse = prm.get_bool("Loaded end absorbs after pulse");
      }
    bar.dashpot_uses_p_wave_speed = prm.get("Dashpot normal speed") == "p-wave";
    bar.safety_factor = prm.get_positive("Safety factor");
    bar.stiffness_operator = parse_stiffness_operator(prm.get("Stiffness operator"));
    return bar;
  }

  void PulseInput::declare(core::ParameterSet &prm)
  {
    auto s = prm.subsection("Pulse");
    prm.declare("Shape", "half-sine", Selection("half-sine|trapezoid|smooth ramp|table|striker"),
                "Stress history at x = 0 (compression positive): half-sine (Amplitude, Duration); trapezoid "
                "and smooth ramp (Amplitude, Rise, Plateau, Fall; the smooth ramp uses raised cosines); table "
                "(Table file: CSV time [s], stress [Pa]); striker (a 1D striker bar of the same material and "
                "area hitting the end at Striker velocity through a penalty contact).");
    prm.declare("Amplitude", "100e6", Double(), "Peak compressive stress, Pa.");
    prm.declare("Duration", "100e-6", Double(0), "Half-sine duration, s.");
    prm.declare("Rise", "20e-6", Double(0), "Rise time of trapezoid / smooth ramp, s.");
    prm.declare("Plateau", "60e-6", Double(0), "Plateau time, s.");
    prm.declare("Fall", "20e-6", Double(0), "Fall time, s.");
    prm.declare("Delay", "0", Double(0), "Start of the pulse, s.");
    prm.declare("Table file", "", Anything(), "CSV pulse table (time [s], stress [Pa]), relative to this file.");
    prm.declare("Table scale", "1", Double(), "Factor applied to the table's stresses.");
    prm.declare("Striker length", "0.3", Double(0), "Striker bar length, m (pulse lasts 2 L_s / c0).");
    prm.declare("Striker velocity", "10", Double(0), "Impact velocity, m/s (stress rho c0 v / 2).");
    prm.declare("Contact stiffness", "0", Double(0),
                "Penalty stiffness of the striker contact, N/m; 0: E A / h of the bar's elements.");
  }

  PulseInput PulseInput::parse(const core::ParameterSet &prm)
  {
    auto s = prm.subsection("Pulse");
    PulseInput in;
    in.shape = prm.get("Shape");
    const double amp = prm.get_double("Amplitude"), delay = prm.get_double("Delay");
    if (in.shape == "half-sine")
      in.pulse = make_half_sine(amp, prm.get_positive("Duration"), delay);
    else if (in.shape == "trapezoid" || in.shape == "smooth ramp")
      {
        prm.require(prm.get_double("Rise") > 0.0, "Rise", "a positive rise time");
        prm.require(prm.get_double("Fall") > 0.0, "Fall", "a positive fall time");
        in.pulse = in.shape == "trapezoid"
                     ? make_trapezoid(amp, prm.get_double("Rise"), prm.get_double("Plateau"), prm.get_double("Fall"), delay)
                     : make_smooth_ramp(amp, prm.get_double("Rise"), prm.get_double("Plateau"), prm.get_double("Fall"),
                                        delay);
      }
    else if (in.shape == "table")
      {
        const std::string table = prm.get_input_file("Table file");
        const double scale = prm.get_double("Table scale");
        in.pulse = prm.read_referenced("Table file", [&] { return read_pulse_table(table, scale, delay); });
      }
    else
      {
        in.striker_length = prm.get_positive("Striker length");
        in.striker_velocity = prm.get_positive("Striker velocity");
        in.contact_stiffness = prm.get_double("Contact stiffness");
      }
    return in;
  }
} // namespace kolsky::fem
