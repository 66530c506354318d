#pragma once

#include <string>
#include <utility>
#include <vector>

namespace kolsky::io
{
  /// A cloud of points with fields, as a VTK XML unstructured grid (.vtu) of
  /// vertex cells that ParaView opens (Point Gaussian shows disks scaled by a
  /// radius field). Scalars are one value a point; vectors two (z = 0).
  struct PointCloud
  {
    std::vector<double> x, y; // m
    std::vector<std::pair<std::string, std::vector<double>>> scalars;
    std::vector<std::pair<std::string, std::vector<double>>> vectors; // interleaved (x0, y0, x1, y1, ...)
    std::vector<std::pair<std::string, std::vector<double>>> tensors; // xx, yy, xy per point
  };

  /// Writes the file (replacing it); std::runtime_error naming the path on
  /// failure or on a field whose length does not match the points.
  void write_vtu(const std::string &path, const PointCloud &cloud, double time);
} // namespace kolsky::io
