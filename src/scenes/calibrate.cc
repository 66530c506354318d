#include <kolsky/analysis/calibration.h>
#include <kolsky/core/input_error.h>
#include <kolsky/core/interrupt.h>
#include <kolsky/core/parameters.h>
#include <kolsky/io/results_folder.h>
#include <kolsky/io/summary.h>
#include <kolsky/scenes/calibrate.h>
#include <kolsky/scenes/cases.h>
#include <kolsky/scenes/frame.h>
#include <kolsky/version.h>

#include <deal.II/base/mpi.h>

#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace kolsky::scenes
{
  namespace fs = std::filesystem;
  using cases::number_text;
  using cases::split_list;
  using cases::trim;

  namespace
  {
    /// A number as the calibration writes it into a scene: six significant
    /// digits, so that the calibrated file reproduces its runs exactly.
    std::string value_text(double v)
    {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.6g", v);
      return buffer;
    }

    double rounded(double v) { return std::strtod(value_text(v).c_str(), nullptr); }

    bool parse_number(const std::string &text, double &v)
    {
      const std::string t = trim(text);
      if (t.empty())
        return false;
      char *end = nullptr;
      v = std::strtod(t.c_str(), &end);
      return end == t.c_str() + t.size() && std::isfinite(v);
    }

    bool parse_numbers(const std::string &text, std::vector<double> &values)
    {
      values.clear();
      for (const auto &item : split_list(text))
        {
          double v = 0;
          if (!parse_number(item, v))
            return false;
          values.push_back(v);
        }
      return !values.empty();
    }

    std::string percent(double relative)
    {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%+.1f %%", 100 * relative);
      return buffer;
    }

    std::string short_number(double v)
    {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.4g", v);
      return buffer;
    }
  } // namespace

  // ------------------------------------------------------------------------
  // The calibration file.

  CalibrationSpec read_calibration_file(const std::string &path)
  {
    const core::ParameterFile file = core::ParameterFile::read(path);
    CalibrationSpec spec;
    spec.file = path;
    auto where = [&](const core::ParameterFile::Statement &s) {
      std::string name;
      for (const auto &sub : s.subsections)
        name += sub + "/";
      return file.name() + ":" + std::to_string(s.line) + ": " + name + s.entry + " = '" + s.value + "'";
    };
    auto number = [&](const core::ParameterFile::Statement &s, const std::string &expected) {
      double v = 0;
      if (!parse_number(s.value, v))
        throw core::InputError(where(s) + ": expected " + expected);
      return v;
    };
    auto whole = [&](const core::ParameterFile::Statement &s, unsigned largest, const std::string &expected) {
      const bool digits = !s.value.empty() && s.value.size() < 6 &&
                          s.value.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || std::stoul(s.value) > largest)
        throw core::InputError(where(s) + ": expected " + expected);
      return unsigned(std::stoul(s.value));
    };

    std::map<std::string, CalibrationScene *> scenes;
    std::map<std::string, CalibrationParameter *> parameters;
    std::map<std::string, std::set<std::string>> seen; // owner -> entries set
    const core::ParameterFile::Statement *seeds_statement = nullptr;
    // The statements grouped by their item, so that the items can be
    // checked whole.
    std::vector<std::string> scene_order, parameter_order, target_order;
    std::map<std::string, std::vector<const core::ParameterFile::Statement *>> scene_st, parameter_st, target_st;

    for (const auto &s : file.statements())
      {
        const auto &sub = s.subsections;
        if (sub.empty())
          {
            if (!seen["/"].insert(s.entry).second)
              throw core::InputError(where(s) + ": " + s.entry + " is set twice");
            if (s.entry == "Folder")
              {
                if (s.value.empty())
                  throw core::InputError(where(s) + ": expected the calibration's results folder");
                spec.folder = fs::absolute(s.value).lexically_normal().string();
              }
            else if (s.entry == "Maximum iterations")
              spec.maximum_iterations = whole(s, 100, "a whole number of iterations from 1 to 100");
            else if (s.entry == "Largest step")
              {
                spec.largest_step = number(s, "a factor above 1 (the most a parameter changes in one iteration)");
                if (!(spec.largest_step > 1))
                  throw core::InputError(where(s) + ": expected a factor above 1 (the most a parameter changes in "
                                                    "one iteration)");
              }
            else if (s.entry == "Seed entry")
              spec.seed_entry = s.value;
            else if (s.entry == "Seeds")
              seeds_statement = &s;
            else if (s.entry == "Jobs")
              spec.jobs = whole(s, 9999, "a whole number of runs at once, 0 for every core");
            else
              throw core::InputError(file.name() + ":" + std::to_string(s.line) + ": '" + s.entry +
                                     "' is not a calibration entry; expected Folder, Maximum iterations, Largest "
                                     "step, Seed entry, Seeds, Jobs or the subsections Scenes, Parameters, "
                                     "Targets (doc/calibrate.md)");
            continue;
          }
        const bool grouped = sub.size() == 2 && (sub[0] == "Scenes" || sub[0] == "Parameters" || sub[0] == "Targets");
        if (!grouped)
          throw core::InputError(where(s) + ": a calibration file has top-level entries and the subsections "
                                            "Scenes, Parameters and Targets, each holding one subsection an item "
                                            "(doc/calibrate.md)");
        auto &order = sub[0] == "Scenes" ? scene_order : sub[0] == "Parameters" ? parameter_order : target_order;
        auto &st = sub[0] == "Scenes" ? scene_st : sub[0] == "Parameters" ? parameter_st : target_st;
        if (!st.count(sub[1]))
          order.push_back(sub[1]);
        st[sub[1]].push_back(&s);
        if (!seen[sub[0] + "/" + sub[1]].insert(s.entry).second)
          throw core::InputError(where(s) + ": " + s.entry + " is set twice");
      }

    // Scenes.
    spec.scenes.reserve(scene_order.size());
    for (const auto &label : scene_order)
      {
        CalibrationScene scene;
        scene.label = label;
        for (char c : label)
          if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.')
            throw core::InputError(where(*scene_st[label].front()) + ": the scene's name '" + label +
                                   "' names its runs' folders: use letters, digits, '_', '-' and '.'");
        std::string calibrated;
        for (const auto *s : scene_st[label])
          {
            if (s->entry == "Parameter file")
              {
                fs::path p = s->value;
                if (p.is_relative())
                  p = file.directory() / p;
                std::error_code ec;
                if (s->value.empty() || !fs::is_regular_file(p, ec))
                  throw core::InputError(where(*s) + ": no such file '" + p.string() + "'");
                scene.parameter_file = fs::absolute(p).lexically_normal().string();
                scene.line = s->line;
              }
            else if (s->entry == "Calibrated file")
              {
                if (s->value.empty())
                  throw core::InputError(where(*s) + ": expected the path of the calibrated parameter file");
                calibrated = s->value;
              }
            else if (s->entry == "Overrides")
              {
                for (const auto &item : split_list(s->value, ';'))
                  {
                    const auto equals = item.find('=');
                    if (equals == std::string::npos || trim(item.substr(0, equals)).empty())
                      throw core::InputError(where(*s) + ": '" + item +
                                             "': expected Sub/Entry = VALUE items separated by ';'");
                    scene.overrides.emplace_back(trim(item.substr(0, equals)), trim(item.substr(equals + 1)));
                  }
              }
            else
              throw core::InputError(where(*s) + ": not an entry of a scene; expected Parameter file, Calibrated "
                                                 "file or Overrides");
          }
        if (scene.parameter_file.empty())
          throw core::InputError(file.name() + ":" + std::to_string(scene_st[label].front()->line) + ": Scenes/" +
                                 label + ": no 'set Parameter file = ...': name the scene's parameter file");
        scene.calibrated_file = calibrated;
        spec.scenes.push_back(std::move(scene));
      }
    if (spec.folder.empty())
      spec.folder = fs::absolute(fs::path("results") / fs::path(path).stem()).lexically_normal().string();
    for (auto &scene : spec.scenes)
      {
        fs::path p = scene.calibrated_file.empty() ? fs::path(spec.folder) / fs::path(scene.parameter_file).filename()
                                                   : fs::path(scene.calibrated_file);
        scene.calibrated_file = fs::absolute(p).lexically_normal().string();
        if (scene.calibrated_file == scene.parameter_file)
          throw core::InputError(file.name() + ":" + std::to_string(scene.line) + ": Scenes/" + scene.label +
                                 ": the calibrated file would replace the scene's own file '" + scene.parameter_file +
                                 "': set Calibrated file to another path");
        scenes[scene.label] = &scene;
      }

    // Parameters.
    spec.parameters.reserve(parameter_order.size());
    for (const auto &name : parameter_order)
      {
        CalibrationParameter p;
        p.name = name;
        p.line = parameter_st[name].front()->line;
        const core::ParameterFile::Statement *bounds = nullptr, *start = nullptr;
        for (const auto *s : parameter_st[name])
          {
            if (s->entry == "Start")
              {
                p.start = number(*s, "a number above 0");
                start = s;
              }
            else if (s->entry == "Bounds")
              {
                std::vector<double> b;
                if (!parse_numbers(s->value, b) || b.size() != 2 || !(b[0] > 0) || !(b[1] > b[0]))
                  throw core::InputError(where(*s) + ": expected two numbers 0 < lower < upper");
                p.lower = b[0], p.upper = b[1];
                bounds = s;
              }
            else if (s->entry == "Multiplies" || s->entry == "Sets")
              {
                for (const auto &entry : split_list(s->value))
                  {
                    if (entry.empty())
                      throw core::InputError(where(*s) + ": expected a comma-separated list of scene entries "
                                                         "(Sub/Entry)");
                    p.uses.push_back({entry, s->entry == "Multiplies", s->line});
                  }
              }
            else
              throw core::InputError(where(*s) + ": not an entry of a parameter; expected Start, Bounds, "
                                                 "Multiplies or Sets");
          }
        if (p.uses.empty())
          throw core::InputError(file.name() + ":" + std::to_string(p.line) + ": Parameters/" + name +
                                 ": no 'set Multiplies = ...' or 'set Sets = ...': name the scene entries it acts on");
        if (!bounds)
          throw core::InputError(file.name() + ":" + std::to_string(p.line) + ": Parameters/" + name +
                                 ": no 'set Bounds = lower, upper': give the range it may take");
        if (!(p.start > 0))
          throw core::InputError(where(*start) + ": expected a number above 0 (the steps are in ln p)");
        if (p.start < p.lower || p.start > p.upper)
          throw core::InputError(where(*bounds) + ": the bounds exclude the start " + value_text(p.start) +
                                 " (Parameters/" + name + "/Start): expected lower <= start <= upper");
        spec.parameters.push_back(std::move(p));
      }
    for (auto &p : spec.parameters)
      parameters[p.name] = &p;
    std::map<std::string, std::string> used_by;
    for (const auto &p : spec.parameters)
      for (const auto &u : p.uses)
        if (!used_by.emplace(u.entry, p.name).second)
          throw core::InputError(file.name() + ":" + std::to_string(u.line) + ": Parameters/" + p.name + ": " +
                                 u.entry + " is also acted on by Parameters/" + used_by[u.entry] +
                                 ": give each entry to one parameter");

    // Targets.
    spec.targets.reserve(target_order.size());
    for (const auto &name : target_order)
      {
        CalibrationTarget t;
        t.name = name;
        t.line = target_st[name].front()->line;
        bool has_value = false, has_tolerance = false;
        for (const auto *s : target_st[name])
          {
            if (s->entry == "Scene")
              {
                if (!scenes.count(s->value))
                  {
                    std::string labels;
                    for (const auto &sc : spec.scenes)
                      labels += (labels.empty() ? "" : ", ") + sc.label;
                    throw core::InputError(where(*s) + ": expected one of the scenes of subsection Scenes: " +
                                           (labels.empty() ? std::string("there are none") : labels));
                  }
                t.scene = s->value;
              }
            else if (s->entry == "Key")
              {
                if (s->value.empty())
                  throw core::InputError(where(*s) + ": expected a summary key of the scene");
                t.key = s->value;
                t.key_line = s->line;
              }
            else if (s->entry == "Value")
              {
                t.value = number(*s, "a number above 0");
                if (!(t.value > 0))
                  throw core::InputError(where(*s) + ": expected a number above 0 (the steps are in ln y)");
                has_value = true;
              }
            else if (s->entry == "Tolerance")
              {
                t.tolerance = number(*s, "a relative tolerance between 0 and 1");
                if (!(t.tolerance > 0 && t.tolerance < 1))
                  throw core::InputError(where(*s) + ": expected a relative tolerance between 0 and 1");
                has_tolerance = true;
              }
            else if (s->entry == "Initial exponents")
              {
                for (const auto &item : split_list(s->value))
                  {
                    const auto colon = item.rfind(':');
                    double v = 0;
                    if (colon == std::string::npos || !parse_number(item.substr(colon + 1), v))
                      throw core::InputError(where(*s) + ": '" + item +
                                             "': expected PARAMETER: EXPONENT items separated by commas");
                    const std::string parameter = trim(item.substr(0, colon));
                    if (!parameters.count(parameter))
                      throw core::InputError(where(*s) + ": '" + parameter +
                                             "' is not a parameter of subsection Parameters");
                    t.exponents.emplace_back(parameter, v);
                  }
              }
            else
              throw core::InputError(where(*s) + ": not an entry of a target; expected Scene, Key, Value, "
                                                 "Tolerance or Initial exponents");
          }
        const std::string here = file.name() + ":" + std::to_string(t.line) + ": Targets/" + name + ": ";
        if (t.scene.empty())
          throw core::InputError(here + "no 'set Scene = ...': name the scene whose summary has the key");
        if (t.key.empty())
          throw core::InputError(here + "no 'set Key = ...': name the summary key to reach");
        if (!has_value)
          throw core::InputError(here + "no 'set Value = ...': give the value to reach");
        if (!has_tolerance)
          throw core::InputError(here + "no 'set Tolerance = ...': give the relative tolerance that counts as "
                                        "reached");
        spec.targets.push_back(std::move(t));
      }

    if (spec.scenes.empty() || spec.parameters.empty() || spec.targets.empty())
      throw core::InputError(file.name() + ": a calibration needs subsections Scenes, Parameters and Targets, each "
                                           "with at least one item (doc/calibrate.md)");
    // The first step needs each parameter to move some target.
    for (const auto &p : spec.parameters)
      {
        bool named = false;
        for (const auto &t : spec.targets)
          for (const auto &[parameter, exponent] : t.exponents)
            named = named || (parameter == p.name && exponent != 0);
        if (!named)
          throw core::InputError(file.name() + ":" + std::to_string(p.line) + ": Parameters/" + p.name +
                                 ": no target's Initial exponents gives it a non-zero exponent: the first step "
                                 "would not move it (doc/calibrate.md)");
      }

    if (seeds_statement)
      {
        if (spec.seed_entry.empty())
          throw core::InputError(where(*seeds_statement) +
                                 ": name the scenes' seed with 'set Seed entry = Sub/Entry' (e.g. Specimen/Seed)");
        spec.seeds = split_list(seeds_statement->value);
        spec.seeds_line = seeds_statement->line;
        if (spec.seeds.empty() ||
            std::any_of(spec.seeds.begin(), spec.seeds.end(), [](const auto &v) { return v.empty(); }))
          throw core::InputError(where(*seeds_statement) + ": expected a comma-separated list of seeds");
        if (used_by.count(spec.seed_entry))
          throw core::InputError(where(*seeds_statement) + ": the seed entry " + spec.seed_entry +
                                 " is a parameter's entry");
      }
    else if (!spec.seed_entry.empty())
      throw core::InputError(file.name() + ": a Seed entry without 'set Seeds = ...'");
    return spec;
  }

  namespace
  {
    // ----------------------------------------------------------------------
    // The scenes' values.

    /// Each scene's resolved entries, checked against what the parameters
    /// act on.
    struct Scenes
    {
      std::vector<std::map<std::string, std::string>> entries; // one a scene of the spec
    };

    std::string location(const CalibrationSpec &spec, unsigned line)
    {
      return core::ParameterFile::read(spec.file).name() + ":" + std::to_string(line);
    }

    Scenes resolve_scenes(const CalibrationSpec &spec)
    {
      Scenes out;
      const std::string name = core::ParameterFile::read(spec.file).name();
      for (const auto &scene : spec.scenes)
        {
          Invocation invocation;
          invocation.parameter_file = scene.parameter_file;
          for (const auto &[entry, value] : scene.overrides)
            invocation.overrides.push_back(entry + "=" + value);
          try
            {
              out.entries.push_back(resolved_entries(invocation));
            }
          catch (const core::InputError &e)
            {
              throw core::InputError(name + ":" + std::to_string(scene.line) + ": Scenes/" + scene.label +
                                     "/Parameter file = '" + scene.parameter_file + "': " + e.what());
            }
        }
      for (const auto &p : spec.parameters)
        for (const auto &u : p.uses)
          {
            const std::string where = name + ":" + std::to_string(u.line) + ": Parameters/" + p.name + "/" +
                                      (u.multiplies ? "Multiplies" : "Sets") + ": " + u.entry;
            bool found = false;
            for (std::size_t k = 0; k < spec.scenes.size(); ++k)
              {
                const auto it = out.entries[k].find(u.entry);
                if (it == out.entries[k].end())
                  continue;
                found = true;
                std::vector<double> values;
                if (!parse_numbers(it->second, values))
                  throw core::InputError(where + ": scene " + spec.scenes[k].label + " gives it '" + it->second +
                                         "', not a number or a list of numbers");
                for (const auto &[entry, value] : spec.scenes[k].overrides)
                  if (entry == u.entry)
                    throw core::InputError(where + ": Scenes/" + spec.scenes[k].label +
                                           "/Overrides sets it too: give it to one of them");
              }
            if (!found)
              {
                std::string scenes;
                for (const auto &s : spec.scenes)
                  scenes += (scenes.empty() ? "" : " or ") + s.label + " (" + s.parameter_file + ")";
                throw core::InputError(where + ": not an entry of scene " + scenes +
                                       "; `kolsky --print-params SCENE` lists the entries");
              }
          }
      if (!spec.seed_entry.empty())
        for (std::size_t k = 0; k < spec.scenes.size(); ++k)
          if (!out.entries[k].count(spec.seed_entry))
            throw core::InputError(name + ":" + std::to_string(spec.seeds_line) + ": Seed entry " + spec.seed_entry +
                                   ": not an entry of scene " + spec.scenes[k].label);
      return out;
    }

    /// The entries a run of scene k takes at parameters p (each rounded as
    /// value_text writes it): the parameters' entries it has.
    std::vector<std::pair<std::string, std::string>> parameter_values(const CalibrationSpec &spec,
                                                                      const Scenes &scenes, std::size_t k,
                                                                      const std::vector<double> &p)
    {
      std::vector<std::pair<std::string, std::string>> values;
      for (std::size_t j = 0; j < spec.parameters.size(); ++j)
        for (const auto &u : spec.parameters[j].uses)
          {
            const auto it = scenes.entries[k].find(u.entry);
            if (it == scenes.entries[k].end())
              continue;
            std::vector<double> base;
            parse_numbers(it->second, base);
            std::string text;
            for (double b : base)
              text += (text.empty() ? "" : ", ") + value_text(u.multiplies ? b * p[j] : p[j]);
            values.emplace_back(u.entry, text);
          }
      return values;
    }

    cases::Case scene_case(const CalibrationSpec &spec, const Scenes &scenes, std::size_t k,
                           const std::vector<double> &p, const std::string &prefix, const std::string &seed)
    {
      cases::Case c;
      c.parameter_file = spec.scenes[k].parameter_file;
      c.values = spec.scenes[k].overrides;
      for (auto &v : parameter_values(spec, scenes, k, p))
        c.values.push_back(std::move(v));
      if (!seed.empty())
        c.values.emplace_back(spec.seed_entry, seed);
      c.name = prefix + spec.scenes[k].label;
      return c;
    }

    // ----------------------------------------------------------------------
    // The record of the iterations.

    struct Iteration
    {
      std::vector<double> values;   ///< the parameters
      std::vector<double> measured; ///< one a target
      analysis::Matrix jacobian;    ///< the J the step after it used
      std::vector<std::string> runs;
    };

    double relative_error(const CalibrationTarget &t, double measured) { return measured / t.value - 1; }

    bool within(const CalibrationTarget &t, double measured)
    {
      return std::abs(relative_error(t, measured)) <= t.tolerance;
    }

    struct Spread
    {
      std::vector<std::string> seeds;
      std::vector<std::vector<double>> values; // one a target, one a seed
      std::vector<double> mean, std;         ///< over the seeds that gave the target
      std::vector<std::size_t> count;         ///< those seeds
      std::vector<std::string> left_out;      ///< a seed's target not measured, and why
    };

    std::string json_number(double v)
    {
      const std::string n = number_text(v);
      return n.empty() ? "null" : n;
    }

    std::string calibration_json(const CalibrationSpec &spec, const std::string &command,
                                 const std::vector<Iteration> &iterations, bool reached,
                                 const std::vector<std::pair<std::string, std::string>> &unreached,
                                 const Spread &spread)
    {
      std::ostringstream j;
      j << "{\n  \"calibration_file\": " << io::json_string(fs::absolute(spec.file).string())
        << ",\n  \"command\": " << io::json_string(command) << ",\n  \"kolsky\": "
        << io::json_string(std::string(KOLSKY_VERSION) + " (" + KOLSKY_GIT_REVISION + ")")
        << ",\n  \"method\": \"quasi-Newton in ln p and ln y: J from the Initial exponents, Broyden updates, "
           "steps weighted by 1/ln(1 + tolerance), at most Largest step a parameter, held at bounds "
           "(doc/calibrate.md)\",\n  \"scenes\": [";
      for (std::size_t k = 0; k < spec.scenes.size(); ++k)
        {
          const auto &s = spec.scenes[k];
          j << (k ? "," : "") << "\n    {\"label\": " << io::json_string(s.label)
            << ", \"parameter_file\": " << io::json_string(s.parameter_file)
            << ", \"calibrated_file\": " << io::json_string(s.calibrated_file) << ", \"overrides\": {";
          for (std::size_t o = 0; o < s.overrides.size(); ++o)
            j << (o ? ", " : "") << io::json_string(s.overrides[o].first) << ": "
              << io::json_string(s.overrides[o].second);
          j << "}}";
        }
      j << "\n  ],\n  \"parameters\": [";
      for (std::size_t p = 0; p < spec.parameters.size(); ++p)
        {
          const auto &par = spec.parameters[p];
          j << (p ? "," : "") << "\n    {\"name\": " << io::json_string(par.name) << ", \"start\": "
            << json_number(par.start) << ", \"lower\": " << json_number(par.lower)
            << ", \"upper\": " << json_number(par.upper) << ", \"multiplies\": [";
          bool first = true;
          for (const auto &u : par.uses)
            if (u.multiplies)
              j << (first ? "" : ", ") << io::json_string(u.entry), first = false;
          j << "], \"sets\": [";
          first = true;
          for (const auto &u : par.uses)
            if (!u.multiplies)
              j << (first ? "" : ", ") << io::json_string(u.entry), first = false;
          j << "]}";
        }
      j << "\n  ],\n  \"targets\": [";
      for (std::size_t t = 0; t < spec.targets.size(); ++t)
        {
          const auto &tar = spec.targets[t];
          j << (t ? "," : "") << "\n    {\"name\": " << io::json_string(tar.name) << ", \"scene\": "
            << io::json_string(tar.scene) << ", \"key\": " << io::json_string(tar.key)
            << ", \"value\": " << json_number(tar.value) << ", \"tolerance\": " << json_number(tar.tolerance)
            << "}";
        }
      j << "\n  ],\n  \"iterations\": [";
      for (std::size_t i = 0; i < iterations.size(); ++i)
        {
          const auto &it = iterations[i];
          j << (i ? "," : "") << "\n    {\"iteration\": " << i << ", \"parameters\": {";
          for (std::size_t p = 0; p < spec.parameters.size(); ++p)
            j << (p ? ", " : "") << io::json_string(spec.parameters[p].name) << ": " << json_number(it.values[p]);
          j << "},\n     \"measured\": {";
          for (std::size_t t = 0; t < spec.targets.size(); ++t)
            j << (t ? ", " : "") << io::json_string(spec.targets[t].name) << ": " << json_number(it.measured[t]);
          j << "},\n     \"errors\": {";
          for (std::size_t t = 0; t < spec.targets.size(); ++t)
            j << (t ? ", " : "") << io::json_string(spec.targets[t].name) << ": "
              << json_number(relative_error(spec.targets[t], it.measured[t]));
          j << "},\n     \"within_tolerance\": {";
          for (std::size_t t = 0; t < spec.targets.size(); ++t)
            j << (t ? ", " : "") << io::json_string(spec.targets[t].name) << ": "
              << (within(spec.targets[t], it.measured[t]) ? "true" : "false");
          j << "},\n     \"jacobian\": [";
          for (std::size_t r = 0; r < it.jacobian.size(); ++r)
            {
              j << (r ? ", " : "") << "[";
              for (std::size_t c = 0; c < it.jacobian[r].size(); ++c)
                j << (c ? ", " : "") << json_number(it.jacobian[r][c]);
              j << "]";
            }
          j << "],\n     \"runs\": [";
          for (std::size_t r = 0; r < it.runs.size(); ++r)
            j << (r ? ", " : "") << io::json_string(it.runs[r]);
          j << "]}";
        }
      j << "\n  ],\n  \"reached\": " << (reached ? "true" : "false") << ",\n  \"unreached\": [";
      for (std::size_t u = 0; u < unreached.size(); ++u)
        j << (u ? ", " : "") << "{\"target\": " << io::json_string(unreached[u].first)
          << ", \"why\": " << io::json_string(unreached[u].second) << "}";
      j << "],\n  \"calibrated\": {";
      if (!iterations.empty())
        for (std::size_t p = 0; p < spec.parameters.size(); ++p)
          j << (p ? ", " : "") << io::json_string(spec.parameters[p].name) << ": "
            << json_number(iterations.back().values[p]);
      j << "},\n  \"seeds\": {\"entry\": " << io::json_string(spec.seed_entry) << ", \"values\": [";
      for (std::size_t s = 0; s < spread.seeds.size(); ++s)
        j << (s ? ", " : "") << io::json_string(spread.seeds[s]);
      j << "], \"targets\": {";
      for (std::size_t t = 0; t < spread.values.size(); ++t)
        {
          j << (t ? ", " : "") << "\n    " << io::json_string(spec.targets[t].name) << ": {\"values\": [";
          for (std::size_t s = 0; s < spread.values[t].size(); ++s)
            j << (s ? ", " : "") << json_number(spread.values[t][s]);
          j << "], \"mean\": " << json_number(spread.mean[t]) << ", \"std\": " << json_number(spread.std[t])
            << ", \"seeds_measured\": " << spread.count[t] << "}";
        }
      j << "},\n    \"left_out\": [";
      for (std::size_t l = 0; l < spread.left_out.size(); ++l)
        j << (l ? ", " : "") << io::json_string(spread.left_out[l]);
      j << "]}\n}\n";
      return j.str();
    }

    // ----------------------------------------------------------------------
    // The calibrated scene files.

    std::string utc_date()
    {
      const std::time_t now = std::time(nullptr);
      char buffer[32];
      std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
      return buffer;
    }

    /// The scene file with the parameters' entries at their calibrated
    /// values (a line the file sets is rewritten, an entry it leaves at its
    /// default is added at the end), headed by a comment that states the
    /// calibration.
    std::string calibrated_text(const CalibrationSpec &spec, const Scenes &scenes, std::size_t k,
                                const std::vector<double> &p, const std::string &header)
    {
      const auto &scene = spec.scenes[k];
      const core::ParameterFile file = core::ParameterFile::read(scene.parameter_file);
      std::vector<std::string> lines;
      {
        std::istringstream in(file.text());
        std::string line;
        while (std::getline(in, line))
          lines.push_back(line);
      }
      std::vector<bool> removed(lines.size(), false);
      std::vector<std::pair<std::vector<std::string>, std::pair<std::string, std::string>>> added;
      for (const auto &[entry, value] : parameter_values(spec, scenes, k, p))
        {
          std::vector<std::string> path;
          {
            std::istringstream parts(entry);
            std::string part;
            while (std::getline(parts, part, '/'))
              path.push_back(part);
          }
          const std::string last = path.back();
          path.pop_back();
          const core::ParameterFile::Statement *set = nullptr;
          for (const auto &s : file.statements())
            if (s.subsections == path && s.entry == last)
              set = &s;
          if (!set)
            {
              added.push_back({path, {last, value}});
              continue;
            }
          std::size_t i = set->line - 1;
          const std::string &line = lines[i];
          const std::string indent = line.substr(0, line.find_first_not_of(" \t"));
          lines[i] = indent + "set " + last + " = " + value;
          // A statement continued over lines by a trailing backslash ends
          // where its continuation does.
          std::string body = line.substr(0, line.find('#'));
          while (!trim(body).empty() && trim(body).back() == '\\' && i + 1 < lines.size())
            {
              removed[++i] = true;
              body = lines[i].substr(0, lines[i].find('#'));
            }
        }
      std::ostringstream out;
      out << header;
      for (std::size_t i = 0; i < lines.size(); ++i)
        if (!removed[i])
          out << lines[i] << "\n";
      if (!added.empty())
        {
          out << "# The calibrated entries this file left at their defaults (the defaults times the scales):\n";
          // One block a subsection, in the order the entries come.
          std::vector<bool> written(added.size(), false);
          for (std::size_t a = 0; a < added.size(); ++a)
            {
              if (written[a])
                continue;
              const auto &path = added[a].first;
              std::string indent;
              for (const auto &sub : path)
                out << indent << "subsection " << sub << "\n", indent += "  ";
              for (std::size_t b = a; b < added.size(); ++b)
                if (!written[b] && added[b].first == path)
                  {
                    out << indent << "set " << added[b].second.first << " = " << added[b].second.second << "\n";
                    written[b] = true;
                  }
              for (std::size_t d = path.size(); d-- > 0;)
                out << std::string(2 * d, ' ') << "end\n";
            }
        }
      return out.str();
    }

    std::string header_text(const CalibrationSpec &spec, std::size_t k, const std::string &command,
                            const std::vector<Iteration> &iterations, bool reached,
                            const std::vector<std::pair<std::string, std::string>> &unreached, const Spread &spread)
    {
      const auto &scene = spec.scenes[k];
      const Iteration &last = iterations.back();
      std::ostringstream h;
      h << "# Calibrated by `" << command << "` (kolsky " << KOLSKY_VERSION << ", " << KOLSKY_GIT_REVISION << ", "
        << utc_date() << ")\n# from " << scene.parameter_file << ":\n";
      for (std::size_t j = 0; j < spec.parameters.size(); ++j)
        {
          const auto &par = spec.parameters[j];
          std::string m, s;
          for (const auto &u : par.uses)
            (u.multiplies ? m : s) += std::string((u.multiplies ? m : s).empty() ? "" : ", ") + u.entry;
          h << "#   " << par.name << " = " << value_text(last.values[j]);
          if (!m.empty())
            h << " (multiplies " << m << (s.empty() ? ")" : ";");
          if (!s.empty())
            h << (m.empty() ? " (" : " ") << "sets " << s << ")";
          h << "\n";
        }
      h << "# Targets " << (reached ? "reached" : "NOT reached") << " after " << iterations.size()
        << (iterations.size() == 1 ? " iteration" : " iterations");
      if (!spec.seed_entry.empty())
        h << " (" << spec.seed_entry << " as each scene file sets it)";
      h << ":\n";
      for (std::size_t t = 0; t < spec.targets.size(); ++t)
        {
          const auto &tar = spec.targets[t];
          h << "#   " << tar.name << ": " << tar.scene << " " << tar.key << " = " << short_number(last.measured[t])
            << ", target " << short_number(tar.value) << " +- " << short_number(100 * tar.tolerance) << " % ("
            << percent(relative_error(tar, last.measured[t])) << ")\n";
        }
      for (const auto &[target, why] : unreached)
        h << "#   not reached: " << target << ": " << why << "\n";
      for (const auto &s : spec.scenes)
        if (!s.overrides.empty())
          {
            h << "# The " << s.label << " runs had";
            for (const auto &[entry, value] : s.overrides)
              h << " --set " << entry << "=" << value;
            h << ".\n";
          }
      if (!spread.seeds.empty())
        {
          h << "# Over " << spec.seed_entry << " =";
          for (const auto &s : spread.seeds)
            h << " " << s;
          h << " (mean, standard deviation):\n";
          for (std::size_t t = 0; t < spec.targets.size(); ++t)
            h << "#   " << spec.targets[t].name << ": " << short_number(spread.mean[t]) << ", "
              << short_number(spread.std[t]) << " (" << short_number(100 * spread.std[t] / std::abs(spread.mean[t]))
              << " %)" << (spread.count[t] < spread.seeds.size() ? " over " + std::to_string(spread.count[t]) + " seeds" : "")
              << "\n";
          for (const auto &l : spread.left_out)
            h << "#   left out: " << l << "\n";
        }
      h << "# Every iteration: " << (fs::path(spec.folder) / "calibration.json").string() << "\n";
      return h.str();
    }

    // ----------------------------------------------------------------------
    // Running.

    /// The summary's numeric keys that share a word with `key`, for a
    /// message about a key a scene does not give.
    std::string keys_like(const cases::Record &r, const std::string &key)
    {
      std::vector<std::string> words;
      std::string word;
      for (char c : key + ".")
        if (c == '.' || c == '_')
          {
            if (word.size() >= 4)
              words.push_back(word);
            word.clear();
          }
        else
          word += char(std::tolower(static_cast<unsigned char>(c)));
      std::string out;
      std::size_t shown = 0;
      for (const auto &[k, v] : r.numbers)
        {
          std::string lower;
          for (char c : k)
            lower += char(std::tolower(static_cast<unsigned char>(c)));
          const bool like = std::any_of(words.begin(), words.end(),
                                        [&](const std::string &w) { return lower.find(w) != std::string::npos; });
          if (like && shown++ < 6)
            out += (out.empty() ? "" : ", ") + k;
        }
      return out;
    }

    struct Calibration
    {
      const CalibrationSpec &spec;
      const Scenes &scenes;
      MPI_Comm comm;
      unsigned jobs;
      int rank = 0;
      std::string command;

      /// Runs one batch; RunAborted when a signal stopped it, runtime_error
      /// when a run failed.
      std::vector<cases::Record> run(const std::vector<cases::Case> &batch, const std::string &what)
      {
        bool stopped = false;
        auto records = cases::run_batch(batch, {spec.folder, jobs, "calibrate"}, comm, stopped);
        if (stopped)
          throw core::RunAborted("stopped by signal during " + what +
                                 "; the finished runs are kept: run the same command again to go on");
        for (const auto &r : records)
          if (r.status != "finished")
            throw std::runtime_error(what + ": the run " + batch[r.index].name + " failed (exit " +
                                     std::to_string(r.exit_code) + "): " + r.reason +
                                     "; its folder holds its stderr");
        return records;
      }

      /// The targets' values in the records of one run of each scene; NaN
      /// for a target its run does not give, with the reason in `why`. A key
      /// the first iteration lacks is bad input.
      std::vector<double> measure(const std::vector<cases::Record> &records, const std::vector<cases::Case> &batch,
                                  bool first, std::vector<std::string> &why)
      {
        std::vector<double> y;
        for (const auto &t : spec.targets)
          {
            std::size_t k = 0;
            while (spec.scenes[k].label != t.scene)
              ++k;
            const cases::Record &r = records[k];
            const std::string run = "the run " + batch[k].name;
            if (r.exit_code != core::exit_ok)
              {
                why.push_back(t.name + ": " + run + " stopped early: " + r.reason);
                y.push_back(std::nan(""));
                continue;
              }
            if (!r.has(t.key) && first)
              {
                const std::string like = keys_like(r, t.key);
                throw core::InputError(location(spec, t.key_line) + ": Targets/" + t.name + "/Key = '" + t.key +
                                       "': scene " + t.scene + " gives no such summary key (" +
                                       (fs::path(spec.folder) / batch[k].name / "summary.json").string() + ")" +
                                       (like.empty() ? std::string() : "; keys like it: " + like));
              }
            const double v = r.value(t.key);
            if (!r.has(t.key))
              why.push_back(t.name + ": " + run + " gives no " + t.key + " (its stdout.txt says why)");
            else if (!(v > 0))
              why.push_back(t.name + ": " + run + " gives " + t.key + " = " + short_number(v) +
                            ": the steps are in ln y and need a value above 0");
            y.push_back(v > 0 ? v : std::nan(""));
          }
        return y;
      }

      /// measure(), or runtime_error when a target is not measured.
      std::vector<double> measure_all(const std::vector<cases::Record> &records,
                                      const std::vector<cases::Case> &batch, bool first, const std::string &what)
      {
        std::vector<std::string> why;
        const auto y = measure(records, batch, first, why);
        if (!why.empty())
          {
            std::string text;
            for (const auto &w : why)
              text += (text.empty() ? "" : "; ") + w;
            throw std::runtime_error(what + ": " + text);
          }
        return y;
      }

      std::string describe(const std::vector<double> &p, const std::vector<double> &y) const
      {
        std::ostringstream line;
        for (std::size_t j = 0; j < p.size(); ++j)
          line << (j ? ", " : "") << spec.parameters[j].name << " " << value_text(p[j]);
        line << " ->";
        for (std::size_t t = 0; t < y.size(); ++t)
          line << (t ? "," : "") << " " << spec.targets[t].name << " " << short_number(y[t]) << " ("
               << percent(relative_error(spec.targets[t], y[t])) << ")";
        return line.str();
      }
    };

    /// Every scene through its own --validate at the start values.
    void validate_scenes(const CalibrationSpec &spec, const Scenes &scenes, const std::vector<double> &start,
                         unsigned jobs, const fs::path &scratch)
    {
      const cases::ScratchFolder cleanup(scratch);
      const std::string exe = cases::self_executable();
      std::vector<std::vector<std::string>> commands;
      for (std::size_t k = 0; k < spec.scenes.size(); ++k)
        {
          const auto c = scene_case(spec, scenes, k, start, "start_", spec.seeds.empty() ? "" : spec.seeds.front());
          commands.push_back(cases::case_command(c, scratch / c.name, exe));
        }
      const auto codes = cases::validate_commands(commands, scratch, jobs);
      for (std::size_t k = 0; k < codes.size(); ++k)
        if (codes[k] != 0)
          throw core::InputError(location(spec, spec.scenes[k].line) + ": Scenes/" + spec.scenes[k].label +
                                 " at the start values: " +
                                 cases::error_line(scratch / ("validate-" + std::to_string(k) + ".err")));
    }

    int calibrate(const std::string &file, unsigned jobs_option, bool validate_only, const std::string &command,
                  MPI_Comm comm)
    {
      int rank = 0;
      MPI_Comm_rank(comm, &rank);
      install_stop_handlers();

      // Every rank reads the file and the scenes (the same on each); rank 0
      // alone reports, validates through the scenes and holds the folder.
      CalibrationSpec spec;
      Scenes scenes;
      std::vector<double> start;
      std::unique_ptr<io::FolderLock> lock;
      unsigned jobs = 1;
      int verdict = cases::exit_code_of_set_up(
        [&] {
          spec = read_calibration_file(file);
          scenes = resolve_scenes(spec);
          for (const auto &p : spec.parameters)
            start.push_back(rounded(p.start));
          jobs = jobs_option ? jobs_option : spec.jobs ? spec.jobs : cases::default_jobs(comm);
          if (rank == 0)
            {
              const fs::path scratch =
                validate_only ? fs::temp_directory_path() / ("kolsky-calibrate-validate-" + std::to_string(::getpid()))
                              : fs::path(spec.folder) / ".validate";
              if (!validate_only)
                {
                  fs::create_directories(spec.folder);
                  try
                    {
                      lock = std::make_unique<io::FolderLock>(spec.folder);
                    }
                  catch (const io::FolderBusy &e)
                    {
                      throw core::InputError(file + ": Folder '" + spec.folder +
                                             "' is in use by the process with pid " + std::to_string(e.owner().pid) +
                                             ": wait until it ends, or choose another");
                    }
                }
              validate_scenes(spec, scenes, start, jobs, scratch);
              if (validate_only)
                std::cout << file << ": a valid calibration of " << spec.parameters.size() << " parameters against "
                          << spec.targets.size() << " targets in " << spec.scenes.size() << " scenes"
                          << (spec.seeds.empty() ? "" : ", then " + std::to_string(spec.seeds.size()) + " seeds")
                          << std::endl;
            }
        },
        "calibrate", rank);
      MPI_Request request;
      MPI_Ibcast(&verdict, 1, MPI_INT, 0, comm, &request);
      cases::wait_asleep(request);
      if (verdict != core::exit_ok || validate_only)
        return verdict;
      if (rank == 0)
        {
          cases::write_atomically(fs::path(spec.folder) / "calibration.prm", cases::read_text(file));
          std::cerr << "kolsky: calibrate " << spec.parameters.size() << " parameters against "
                    << spec.targets.size() << " targets into " << spec.folder << ", at most "
                    << spec.maximum_iterations << " iterations, " << jobs << " runs at once" << std::endl;
        }

      Calibration cal{spec, scenes, comm, jobs, rank, command};
      const std::size_t n = spec.parameters.size(), m = spec.targets.size();
      std::vector<double> lower, upper, targets, tolerances;
      for (const auto &p : spec.parameters)
        lower.push_back(p.lower), upper.push_back(p.upper);
      for (const auto &t : spec.targets)
        targets.push_back(t.value), tolerances.push_back(t.tolerance);
      analysis::Matrix jacobian(m, std::vector<double>(n, 0.0));
      for (std::size_t i = 0; i < m; ++i)
        for (const auto &[parameter, exponent] : spec.targets[i].exponents)
          for (std::size_t j = 0; j < n; ++j)
            if (spec.parameters[j].name == parameter)
              jacobian[i][j] = exponent;

      const analysis::Matrix prior = jacobian;
      std::vector<Iteration> iterations;
      std::vector<std::pair<std::string, std::string>> unreached;
      Spread spread;
      bool reached = false;
      int code = core::exit_ok;
      std::vector<double> p = start;
      std::vector<cases::Record> last_records;
      std::vector<bool> pressed(n, false); // held at a bound by the last step
      try
        {
          for (unsigned it = 0; it < spec.maximum_iterations; ++it)
            {
              char prefix[16];
              std::snprintf(prefix, sizeof prefix, "it%02u_", it);
              std::vector<cases::Case> batch;
              for (std::size_t k = 0; k < spec.scenes.size(); ++k)
                {
                  batch.push_back(scene_case(spec, scenes, k, p, prefix, ""));
                  batch.back().index = k;
                }
              last_records = cal.run(batch, "iteration " + std::to_string(it));
              const std::vector<double> y =
                cal.measure_all(last_records, batch, it == 0, "iteration " + std::to_string(it));
              if (!iterations.empty())
                {
                  // Broyden's update from the step the last iteration made.
                  std::vector<double> dx(n), dy(m);
                  for (std::size_t j = 0; j < n; ++j)
                    dx[j] = std::log(p[j]) - std::log(iterations.back().values[j]);
                  for (std::size_t i = 0; i < m; ++i)
                    dy[i] = std::log(y[i]) - std::log(iterations.back().measured[i]);
                  analysis::broyden_update(jacobian, dx, dy);
                }
              Iteration record{p, y, jacobian, {}};
              for (const auto &c : batch)
                record.runs.push_back(c.name);
              iterations.push_back(record);
              if (rank == 0)
                std::cerr << "kolsky: calibrate: iteration " << it << ": " << cal.describe(p, y) << std::endl;
              reached = true;
              for (std::size_t i = 0; i < m; ++i)
                reached = reached && within(spec.targets[i], y[i]);
              if (reached || it + 1 == spec.maximum_iterations)
                break;
              const auto step = analysis::log_newton_step(jacobian, p, y, targets, tolerances, lower, upper,
                                                          spec.largest_step);
              std::vector<double> next(n);
              for (std::size_t j = 0; j < n; ++j)
                next[j] = rounded(step.values[j]);
              pressed = step.at_bound;
              if (next == p)
                break; // held at the bounds: another run would measure the same
              // A target whose parameters (those its Initial exponents name)
              // all stand at bounds the step presses against cannot be
              // reached; the other parameters would only trade the reached
              // targets for it.
              bool blocked = false;
              for (std::size_t i = 0; i < m; ++i)
                {
                  if (within(spec.targets[i], y[i]))
                    continue;
                  bool all_held = true;
                  for (std::size_t j = 0; j < n; ++j)
                    all_held = all_held && (prior[i][j] == 0 || (pressed[j] && next[j] == p[j]));
                  blocked = blocked || all_held;
                }
              if (blocked)
                break;
              p = next;
            }

          // Why a target was not reached.
          const Iteration &last = iterations.back();
          if (!reached)
            for (std::size_t i = 0; i < m; ++i)
              if (!within(spec.targets[i], last.measured[i]))
                {
                  std::string why;
                  for (std::size_t j = 0; j < n; ++j)
                    if (pressed[j] && prior[i][j] != 0)
                      why += std::string(why.empty() ? "" : "; ") + "Parameters/" + spec.parameters[j].name +
                             " is held at its bound " +
                             value_text(p[j] <= spec.parameters[j].lower * (1 + 1e-9) ? spec.parameters[j].lower
                                                                                      : spec.parameters[j].upper);
                  if (why.empty())
                    why = "still " + percent(relative_error(spec.targets[i], last.measured[i])) + " off after " +
                          std::to_string(iterations.size()) +
                          " iterations: raise Maximum iterations, or the scatter of one seed may exceed the "
                          "tolerance";
                  unreached.emplace_back(spec.targets[i].name, why);
                }

          // The spread over the seeds at the values reached.
          if (!spec.seeds.empty())
            {
              std::vector<cases::Case> batch;
              std::vector<std::pair<std::size_t, std::size_t>> reused; // (seed, scene) from the last iteration
              for (std::size_t s = 0; s < spec.seeds.size(); ++s)
                for (std::size_t k = 0; k < spec.scenes.size(); ++k)
                  {
                    if (scenes.entries[k].at(spec.seed_entry) == spec.seeds[s])
                      {
                        reused.emplace_back(s, k);
                        continue;
                      }
                    batch.push_back(scene_case(spec, scenes, k, p, "seed" + spec.seeds[s] + "_", spec.seeds[s]));
                    batch.back().index = batch.size() - 1;
                  }
              for (auto &c : batch)
                for (char &ch : c.name)
                  if (!std::isalnum(static_cast<unsigned char>(ch)) && !std::strchr("._=+-", ch))
                    ch = '-';
              const auto records = batch.empty() ? std::vector<cases::Record>{} : cal.run(batch, "the seeds");
              spread.seeds = spec.seeds;
              spread.values.assign(m, std::vector<double>(spec.seeds.size(), std::nan("")));
              std::size_t next_record = 0;
              for (std::size_t s = 0; s < spec.seeds.size(); ++s)
                {
                  std::vector<cases::Record> per_scene(spec.scenes.size());
                  std::vector<cases::Case> named(spec.scenes.size());
                  for (std::size_t k = 0; k < spec.scenes.size(); ++k)
                    {
                      const bool kept = std::find(reused.begin(), reused.end(), std::make_pair(s, k)) != reused.end();
                      if (kept)
                        {
                          per_scene[k] = last_records[k];
                          named[k].name = last.runs[k];
                        }
                      else
                        {
                          per_scene[k] = records[next_record];
                          named[k] = batch[next_record++];
                        }
                    }
                  std::vector<std::string> why;
                  const auto y = cal.measure(per_scene, named, false, why);
                  for (std::size_t i = 0; i < m; ++i)
                    spread.values[i][s] = y[i];
                  for (const auto &w : why)
                    spread.left_out.push_back(spec.seed_entry + " = " + spec.seeds[s] + ": " + w);
                }
              for (std::size_t i = 0; i < m; ++i)
                {
                  // Over the seeds that gave the target.
                  double sum = 0, squares = 0, count = 0;
                  for (double v : spread.values[i])
                    if (std::isfinite(v))
                      sum += v, ++count;
                  const double mean = count > 0 ? sum / count : std::nan("");
                  for (double v : spread.values[i])
                    if (std::isfinite(v))
                      squares += (v - mean) * (v - mean);
                  spread.mean.push_back(mean);
                  spread.std.push_back(count > 1 ? std::sqrt(squares / (count - 1)) : std::nan(""));
                  spread.count.push_back(std::size_t(count));
                }
            }
        }
      catch (const core::InputError &e)
        {
          if (rank == 0)
            std::cerr << "kolsky: error: " << e.what() << std::endl;
          return core::exit_input_error;
        }
      catch (const core::RunAborted &e)
        {
          if (rank == 0)
            std::cerr << "kolsky: calibrate " << e.what() << std::endl;
          return core::exit_run_aborted;
        }
      catch (const std::exception &e)
        {
          if (rank == 0)
            std::cerr << "kolsky: error: calibrate: " << e.what() << std::endl;
          code = core::exit_internal;
        }
      if (rank != 0)
        return code == core::exit_ok && !reached ? core::exit_run_aborted : code;

      try
        {
          cases::write_atomically(fs::path(spec.folder) / "calibration.json",
                                  calibration_json(spec, command, iterations, reached, unreached, spread));
          if (code == core::exit_ok)
            for (std::size_t k = 0; k < spec.scenes.size(); ++k)
              {
                const auto &scene = spec.scenes[k];
                fs::create_directories(fs::path(scene.calibrated_file).parent_path());
                cases::write_atomically(
                  scene.calibrated_file,
                  calibrated_text(spec, scenes, k, p, header_text(spec, k, command, iterations, reached, unreached, spread)));
              }
        }
      catch (const std::exception &e)
        {
          std::cerr << "kolsky: error: calibrate: writing the results: " << e.what() << std::endl;
          return core::exit_internal;
        }
      if (code != core::exit_ok)
        return code;

      std::ostringstream report;
      report << "kolsky: calibrate: " << (reached ? "targets reached" : "targets NOT reached") << " after "
             << iterations.size() << (iterations.size() == 1 ? " iteration" : " iterations") << ":";
      for (std::size_t j = 0; j < n; ++j)
        report << (j ? "," : "") << " " << spec.parameters[j].name << " = " << value_text(p[j]);
      report << "\n";
      for (const auto &[target, why] : unreached)
        report << "kolsky: calibrate: not reached: " << target << ": " << why << "\n";
      for (const auto &l : spread.left_out)
        report << "kolsky: calibrate: left out of the spread: " << l << "\n";
      for (std::size_t i = 0; i < spread.mean.size(); ++i)
        report << "kolsky: calibrate: over " << spread.count[i] << " of " << spread.seeds.size() << " seeds: " << spec.targets[i].name << " "
               << short_number(spread.mean[i]) << " +- " << short_number(spread.std[i]) << " (target "
               << short_number(spec.targets[i].value) << ")\n";
      for (const auto &scene : spec.scenes)
        report << "kolsky: calibrate: wrote " << scene.calibrated_file << "\n";
      std::cerr << report.str() << std::flush;
      return reached ? core::exit_ok : core::exit_run_aborted;
    }
  } // namespace

  int run_calibrate(int argc, char **argv)
  {
    cases::CasesCommandLine line;
    if (!cases::read_cases_command_line(argc, argv, "calibrate", "calibration file", "CALIBRATION.prm", line))
      return core::exit_input_error;
    std::string command = "kolsky";
    for (int i = 1; i < argc; ++i)
      command += " " + std::string(argv[i]);
    // One thread: the calibration only waits for its runs.
    dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
    return calibrate(line.file, line.jobs, line.validate_only, command, MPI_COMM_WORLD);
  }
} // namespace kolsky::scenes
