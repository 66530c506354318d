#include <kolsky/io/vtu.h>

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace kolsky::io
{
  void write_vtu(const std::string &path, const PointCloud &c, double time)
  {
    const std::size_t n = c.x.size();
    auto check = [&](const std::string &name, std::size_t size, std::size_t per_point) {
      if (size != n * per_point)
        throw std::runtime_error("field '" + name + "' of " + path + " has " + std::to_string(size) +
                                 " values for " + std::to_string(n) + " points");
    };
    for (const auto &[name, v] : c.scalars)
      check(name, v.size(), 1);
    for (const auto &[name, v] : c.vectors)
      check(name, v.size(), 2);
    for (const auto &[name, v] : c.tensors)
      check(name, v.size(), 3);

    // Written under another name and renamed, so that a file of this name
    // is always whole (a series index lists it once it exists).
    const std::string partial = path + ".partial";
    std::ofstream out(partial);
    if (!out)
      throw std::runtime_error("cannot write '" + partial + "'");
    out << std::setprecision(9);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "<UnstructuredGrid>\n<FieldData><DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">"
        // all 17 digits: the time the series index lists, to the bit
        << std::setprecision(17) << time << std::setprecision(9) << "</DataArray></FieldData>\n"
        << "<Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n<Points>\n"
        << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      out << c.x[i] << ' ' << c.y[i] << " 0\n";
    out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      out << i << '\n';
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      out << i + 1 << '\n';
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < n; ++i)
      out << "1\n"; // VTK_VERTEX
    out << "</DataArray>\n</Cells>\n<PointData>\n";
    for (const auto &[name, v] : c.scalars)
      {
        out << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
        for (const double value : v)
          out << value << '\n';
        out << "</DataArray>\n";
      }
    for (const auto &[name, v] : c.vectors)
      {
        out << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
        for (std::size_t i = 0; i < n; ++i)
          out << v[2 * i] << ' ' << v[2 * i + 1] << " 0\n";
        out << "</DataArray>\n";
      }
    for (const auto &[name, v] : c.tensors)
      {
        // Full 3x3 in row order, the in-plane tensor with zero out-of-plane parts.
        out << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"9\" format=\"ascii\">\n";
        for (std::size_t i = 0; i < n; ++i)
          out << v[3 * i] << ' ' << v[3 * i + 2] << " 0 " << v[3 * i + 2] << ' ' << v[3 * i + 1] << " 0 0 0 0\n";
        out << "</DataArray>\n";
      }
    out << "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    out.close();
    if (!out)
      throw std::runtime_error("writing '" + partial + "' failed (disk full?)");
    if (std::rename(partial.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename '" + partial + "' to '" + path + "'");
  }
} // namespace kolsky::io
