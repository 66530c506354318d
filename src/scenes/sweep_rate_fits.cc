#include <kolsky/io/flat_json.h>
#include <kolsky/io/results_file.h>
#include <kolsky/io/summary.h>
#include <kolsky/scenes/cases.h>
#include <kolsky/scenes/sweep_rate_fits.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace kolsky::scenes
{
  namespace fs = std::filesystem;
  using cases::read_text;

  namespace
  {
    bool read_figures(const fs::path &summary, analysis::RunFigures &figures)
    {
      std::error_code ec;
      if (!fs::is_regular_file(summary, ec))
        return false;
      std::vector<std::pair<std::string, double>> numbers;
      std::map<std::string, std::string> strings;
      try
        {
          io::flatten_json(read_text(summary), numbers, strings);
        }
      catch (const std::exception &)
        {
          return false;
        }
      for (const auto &[key, value] : numbers)
        figures[key] = value;
      return true;
    }

    /// JSON of a number: null when it is not finite
    std::string number(double v)
    {
      if (!std::isfinite(v))
        return "null";
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.17g", v);
      return buffer;
    }

    std::string numbers(const std::vector<double> &v)
    {
      std::string out = "[";
      for (std::size_t i = 0; i < v.size(); ++i)
        out += (i ? ", " : "") + number(v[i]);
      return out + "]";
    }

    std::string pairs(const std::vector<std::pair<std::string, double>> &v)
    {
      std::string out = "{";
      for (std::size_t i = 0; i < v.size(); ++i)
        out += (i ? ", " : "") + io::json_string(v[i].first) + ": " + number(v[i].second);
      return out + "}";
    }
  } // namespace

  std::vector<analysis::RunFigures> read_static_results(const SweepRateFits &fits, std::ostream &warnings)
  {
    std::vector<analysis::RunFigures> runs;
    for (const std::string &folder : fits.static_results)
      {
        analysis::RunFigures figures;
        if (read_figures(fs::path(folder) / "summary.json", figures))
          {
            runs.push_back(std::move(figures));
            continue;
          }
        std::error_code ec;
        std::vector<fs::path> cases;
        if (fs::is_directory(folder, ec))
          for (const auto &entry : fs::directory_iterator(folder, ec))
            if (entry.is_directory() && fs::is_regular_file(entry.path() / "case.json"))
              cases.push_back(entry.path());
        std::sort(cases.begin(), cases.end());
        std::size_t found = 0;
        for (const auto &c : cases)
          {
            std::vector<std::pair<std::string, double>> numbers;
            std::map<std::string, std::string> strings;
            try
              {
                io::flatten_json(read_text(c / "case.json"), numbers, strings);
              }
            catch (const std::exception &)
              {
                continue;
              }
            analysis::RunFigures case_figures;
            if (strings["state"] == "finished" && read_figures(c / "summary.json", case_figures))
              runs.push_back(std::move(case_figures)), ++found;
          }
        if (found == 0)
          warnings << "kolsky: sweep: Rate fits: no static results in " << folder
                   << " (neither a run's summary.json nor a sweep's finished cases); the fits that need them say "
                      "so"
                   << std::endl;
      }
    return runs;
  }

  std::string rate_study_json(const analysis::RateStudy &study, const SweepRateFits &fits)
  {
    std::ostringstream out;
    out << "{\n  \"x_key\": " << io::json_string(fits.strain_rate_key)
        << ",\n  \"strength_key\": " << io::json_string(fits.strength_key)
        << ",\n  \"static_strength_key\": " << io::json_string(fits.static_strength_key)
        << ",\n  \"static_results\": [";
    for (std::size_t i = 0; i < fits.static_results.size(); ++i)
      out << (i ? ", " : "") << io::json_string(fits.static_results[i]);
    out << "],\n  \"static\": {";
    for (std::size_t i = 0; i < study.statics.size(); ++i)
      {
        const auto &s = study.statics[i];
        out << (i ? "," : "") << "\n    " << io::json_string(s.key) << ": {\"mean\": " << number(s.mean)
            << ", \"standard_deviation\": " << number(s.standard_deviation) << ", \"runs\": " << s.runs << "}";
      }
    out << "\n  },\n  \"fits\": {";
    for (std::size_t i = 0; i < study.fits.size(); ++i)
      {
        const auto &f = study.fits[i];
        out << (i ? "," : "") << "\n    " << io::json_string(f.name) << ": {\n      \"law\": " << io::json_string(f.law)
            << ", \"y_key\": " << io::json_string(f.y_key) << ", \"y_unit\": " << io::json_string(f.y_unit)
            << ",\n      \"fitted\": " << (f.fitted ? "true" : "false")
            << ", \"supported\": " << (f.fitted && f.caveat.empty() ? "true" : "false")
            << ", \"caveat\": " << io::json_string(f.caveat) << ",\n      \"parameters\": " << pairs(f.parameters)
            << ",\n      \"standard_errors\": " << pairs(f.standard_errors) << ",\n      \"x\": " << numbers(f.x)
            << ",\n      \"y\": " << numbers(f.y) << ",\n      \"curve\": {\"x\": " << numbers(f.curve_x)
            << ", \"y\": " << numbers(f.curve_y) << "}\n    }";
      }
    out << "\n  }\n}\n";
    return out.str();
  }

  void write_rate_study(io::ResultsFile &file, const analysis::RateStudy &study)
  {
    for (const auto &s : study.statics)
      {
        file.write_vector("/fits/static/" + s.key, std::vector<double>{s.mean, s.standard_deviation, double(s.runs)},
                          "");
        file.write_attribute("/fits/static/" + s.key, "columns", "mean, standard deviation, runs");
      }
    for (const auto &f : study.fits)
      {
        const std::string g = "/fits/" + f.name + "/";
        file.write_vector(g + "x", f.x, "");
        file.write_vector(g + "y", f.y, f.y_unit);
        file.write_vector(g + "curve_x", f.curve_x, "1/s");
        file.write_vector(g + "curve_y", f.curve_y, f.y_unit);
        file.write_text(g + "law", f.law);
        file.write_text(g + "y_key", f.y_key);
        file.write_text(g + "caveat", f.caveat);
        for (const auto &[name, value] : f.parameters)
          file.write_scalar(g + "parameters/" + name, value, "");
        for (const auto &[name, value] : f.standard_errors)
          file.write_scalar(g + "standard_errors/" + name, value, "");
      }
  }
} // namespace kolsky::scenes
