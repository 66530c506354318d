#include <kolsky/dem/model.h>
#include <kolsky/scenes/restart.h>

#include <map>

namespace kolsky::scenes
{
  namespace
  {
    bool writes_only(const core::ParameterFile::Statement &s)
    {
      return (!s.subsections.empty() && s.subsections.front() == "Output") ||
             (s.subsections.empty() && s.entry == "Threads");
    }

    std::string path_of(const core::ParameterFile::Statement &s)
    {
      std::string path;
      for (const std::string &sub : s.subsections)
        path += sub + "/";
      return path + s.entry;
    }

    // "Sub/Entry" -> value, from checkpoint_parameters() text.
    std::map<std::string, std::string> entries(const std::string &text)
    {
      std::map<std::string, std::string> out;
      std::size_t at = 0;
      while (at < text.size())
        {
          const std::size_t end = std::min(text.find('\n', at), text.size());
          const std::string line = text.substr(at, end - at);
          const std::size_t eq = line.find(" = ");
          if (eq != std::string::npos)
            out[line.substr(0, eq)] = line.substr(eq + 3);
          at = end + 1;
        }
      return out;
    }

    // The first parameter that differs, in words, for the refusal.
    std::string first_difference(const std::string &written, const std::string &now)
    {
      const auto a = entries(written), b = entries(now);
      for (const auto &[path, value] : b)
        {
          const auto it = a.find(path);
          if (it == a.end())
            return path + " is not among the parameters it was written with";
          if (it->second != value)
            return "it was written with " + path + " = " + it->second + ", this run has " + value;
        }
      for (const auto &[path, value] : a)
        if (b.find(path) == b.end())
          return "it was written with " + path + " = " + value + ", which this run does not have";
      return "its parameter digest does not match its parameters";
    }
  } // namespace

  core::BinaryReader restore_dem_state(const core::Checkpoint &checkpoint, dem::Model &model, const std::string &what,
                                       const std::string &built)
  {
    if (checkpoint.header.particles != model.particles().size())
      throw core::InputError(what + ": a checkpoint of " + built + ", but it holds " +
                             std::to_string(checkpoint.header.particles) + " particles where this one has " +
                             std::to_string(model.particles().size()));
    model.restore_checkpoint_state(checkpoint.section("dem"), what);
    model.check_checkpoint_counts(checkpoint.header, what);
    return core::BinaryReader(checkpoint.section("scene"), what);
  }

  std::string checkpoint_parameters(const core::ParameterSet &prm, const std::vector<std::string> &free_entries)
  {
    const core::ParameterFile resolved = core::ParameterFile::from_text(prm.resolved_text(), "resolved parameters");
    std::string out;
    for (const core::ParameterFile::Statement &s : resolved.statements())
      {
        const std::string path = path_of(s);
        bool free = writes_only(s);
        for (const std::string &f : free_entries)
          free = free || f == path;
        if (!free)
          out += path + " = " + s.value + "\n";
      }
    return out;
  }

  RestartIdentity::RestartIdentity(std::string scene, const core::ParameterSet &prm,
                                   const std::vector<std::string> &free_entries)
    : scene_(std::move(scene))
    , parameters_(checkpoint_parameters(prm, free_entries))
    , digest_(core::fnv1a_64(parameters_))
  {}

  core::Checkpoint RestartIdentity::new_checkpoint(const core::CheckpointHeader &counts) const
  {
    core::Checkpoint c;
    c.header                   = counts;
    c.header.scene             = scene_;
    c.header.parameters_digest = digest_;
    c.add("parameters", parameters_);
    return c;
  }

  core::Checkpoint RestartIdentity::read(const core::ParameterSet &prm, const std::string &entry,
                                         const std::string &path) const
  {
    core::Checkpoint c;
    try
      {
        c = core::read_checkpoint(path);
      }
    catch (const core::CheckpointError &e)
      {
        prm.fail(entry, "a checkpoint of this run, but " + e.reason());
      }
    catch (const core::InputError &e) // a checksum that matches bytes this build does not read
      {
        prm.fail(entry, std::string("a checkpoint of this run, but ") + e.what());
      }
    if (c.header.scene != scene_)
      prm.fail(entry, "a checkpoint of scene '" + scene_ + "', but it was written by '" + c.header.scene + "'");
    if (c.header.parameters_digest != digest_)
      {
        std::string written;
        for (const auto &[name, bytes] : c.sections)
          if (name == "parameters")
            written = bytes;
        prm.fail(entry, "a checkpoint of a run with these parameters, but " + first_difference(written, parameters_));
      }
    return c;
  }
} // namespace kolsky::scenes
