#include <kolsky/io/pvd.h>

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace kolsky::io
{
  namespace
  {
    /// The characters an XML attribute value cannot hold as they are.
    std::string xml_escaped(const std::string &text)
    {
      std::string out;
      for (const char c : text)
        switch (c)
          {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
          }
      return out;
    }

    std::string xml_unescaped(const std::string &text)
    {
      std::string out;
      for (std::size_t i = 0; i < text.size(); ++i)
        {
          if (text[i] != '&')
            {
              out += text[i];
              continue;
            }
          const std::size_t end = text.find(';', i);
          const std::string name = text.substr(i + 1, end - i - 1);
          out += name == "amp" ? '&' : name == "lt" ? '<' : name == "gt" ? '>' : '"';
          i = end;
        }
      return out;
    }

    std::string attribute(const std::string &element, const std::string &name)
    {
      const std::string key = " " + name + "=\"";
      const std::size_t from = element.find(key);
      if (from == std::string::npos)
        return {};
      const std::size_t start = from + key.size(), end = element.find('"', start);
      return xml_unescaped(element.substr(start, end - start));
    }
  } // namespace

  void write_pvd(const std::string &path, const std::vector<PvdEntry> &entries)
  {
    const std::string partial = path + ".partial";
    {
      std::ofstream out(partial);
      if (!out)
        throw std::runtime_error("cannot write '" + partial + "'");
      // 17 digits: the times read back as the doubles written
      out << std::setprecision(17);
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
          << "<Collection>\n";
      for (const PvdEntry &e : entries)
        out << "<DataSet timestep=\"" << e.time << "\" group=\"\" part=\"0\" file=\"" << xml_escaped(e.file)
            << "\"/>\n";
      out << "</Collection>\n</VTKFile>\n";
      out.flush();
      if (!out)
        throw std::runtime_error("writing '" + partial + "' failed (disk full?)");
    }
    if (std::rename(partial.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename '" + partial + "' to '" + path + "'");
  }

  std::vector<PvdEntry> read_pvd(const std::string &path)
  {
    std::ifstream in(path);
    if (!in)
      throw std::runtime_error("cannot read '" + path + "'");
    std::stringstream text;
    text << in.rdbuf();
    const std::string xml = text.str();
    if (xml.find("type=\"Collection\"") == std::string::npos || xml.find("</VTKFile>") == std::string::npos)
      throw std::runtime_error("'" + path + "' is not a whole VTK collection (.pvd)");
    std::vector<PvdEntry> entries;
    for (std::size_t at = xml.find("<DataSet"); at != std::string::npos; at = xml.find("<DataSet", at + 1))
      {
        const std::string element = xml.substr(at, xml.find("/>", at) - at);
        entries.push_back({std::stod(attribute(element, "timestep")), attribute(element, "file")});
      }
    return entries;
  }
} // namespace kolsky::io
