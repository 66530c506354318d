#include <kolsky/core/input_error.h>
#include <kolsky/grains/specimen_file.h>

#include <hdf5.h>

#include <sstream>

namespace kolsky::grains
{
  using core::InputError;

  namespace
  {
    /// Closes an HDF5 handle on scope exit.
    struct Handle
    {
      hid_t id;
      herr_t (*close)(hid_t);
      Handle(hid_t h, herr_t (*c)(hid_t)) : id(h), close(c) {}
      ~Handle()
      {
        if (id >= 0)
          close(id);
      }
      Handle(const Handle &) = delete;
      Handle &operator=(const Handle &) = delete;
      operator hid_t() const { return id; }
    };

    template <typename T>
    hid_t type_of();
    template <> hid_t type_of<double>() { return H5T_NATIVE_DOUBLE; }
    template <> hid_t type_of<float>() { return H5T_NATIVE_FLOAT; }
    template <> hid_t type_of<std::uint32_t>() { return H5T_NATIVE_UINT32; }
    template <> hid_t type_of<std::uint8_t>() { return H5T_NATIVE_UINT8; }
    template <> hid_t type_of<std::uint64_t>() { return H5T_NATIVE_UINT64; }

    template <typename T>
    void write(hid_t file, const std::string &path, const std::vector<T> &v, const std::string &where)
    {
      const hsize_t n = v.size();
      Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
      Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
      H5Pset_create_intermediate_group(lcpl, 1);
      Handle ds(H5Dcreate2(file, path.c_str(), type_of<T>(), space, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
      if (ds < 0 || (n > 0 && H5Dwrite(ds, type_of<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0))
        throw InputError(where + ": cannot write dataset " + path);
    }

    template <typename T>
    std::vector<T> read(hid_t file, const std::string &path, const std::string &where)
    {
      if (H5Lexists(file, path.c_str(), H5P_DEFAULT) <= 0)
        throw InputError(where + ": not a specimen file (no dataset " + path + ")");
      Handle ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
      Handle space(H5Dget_space(ds), H5Sclose);
      if (H5Sget_simple_extent_ndims(space) != 1)
        throw InputError(where + ": dataset " + path + " is not one-dimensional");
      hsize_t n = 0;
      H5Sget_simple_extent_dims(space, &n, nullptr);
      std::vector<T> v(n);
      if (n > 0 && H5Dread(ds, type_of<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
        throw InputError(where + ": cannot read dataset " + path);
      return v;
    }

    template <typename T>
    void write_attr(hid_t file, const char *name, T value)
    {
      Handle space(H5Screate(H5S_SCALAR), H5Sclose);
      Handle a(H5Acreate2(file, name, type_of<T>(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
      H5Awrite(a, type_of<T>(), &value);
    }
    template <typename T>
    T read_attr(hid_t file, const char *name, const std::string &where)
    {
      if (H5Aexists(file, name) <= 0)
        throw InputError(where + ": not a specimen file (no attribute " + name + ")");
      Handle a(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
      T value{};
      if (H5Aread(a, type_of<T>(), &value) < 0)
        throw InputError(where + ": cannot read attribute " + name);
      return value;
    }
  } // namespace

  void save_specimen(const std::string &path, const SpecimenData &d)
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (file < 0)
      throw InputError(path + ": cannot create the specimen file");
    const auto &P = d.packing;
    std::vector<double> x(P.size()), y(P.size());
    for (std::size_t p = 0; p < P.size(); ++p)
      x[p] = P.centres[p].x(), y[p] = P.centres[p].y();
    write(file, "/particles/x", x, path);
    write(file, "/particles/y", y, path);
    write(file, "/particles/radius", P.radii, path);
    write(file, "/particles/grain", d.grains.particle_grain, path);
    std::vector<std::uint8_t> mineral(P.size());
    for (std::size_t p = 0; p < P.size(); ++p)
      mineral[p] = std::uint8_t(d.grains.grain_mineral.at(d.grains.particle_grain.at(p)));
    write(file, "/particles/mineral", mineral, path);
    write(file, "/grains/mineral", d.grains.grain_mineral, path);
    std::string names;
    for (const auto &n : d.grains.minerals)
      names += n + "\n";
    write(file, "/minerals/names", std::vector<std::uint8_t>(names.begin(), names.end()), path);
    write(file, "/minerals/density", d.mineral_density, path);
    write(file, "/bonds/i", d.bonds.i, path);
    write(file, "/bonds/j", d.bonds.j, path);
    write(file, "/bonds/class", d.bonds.klass, path);
    write(file, "/bonds/tensile_strength", d.bonds.tensile, path);
    write(file, "/bonds/cohesion", d.bonds.cohesion, path);
    write_attr<std::uint8_t>(file, "shape", std::uint8_t(P.shape.kind)); // 0 disc, 1 rectangle, 2 flattened disc
    write_attr(file, "radius", P.shape.radius);
    if (P.shape.kind == SpecimenShape::Kind::flattened_disc)
      write_attr(file, "flat_x", P.shape.flat_x);
    write_attr(file, "width", P.shape.width);
    write_attr(file, "height", P.shape.height);
    write_attr(file, "thickness", d.thickness);
    write_attr(file, "bond_gap", d.bond_gap);
    write_attr(file, "bond_seed", d.bond_seed);
  }

  SpecimenData load_specimen(const std::string &path)
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    if (H5Fis_hdf5(path.c_str()) <= 0)
      throw InputError(path + ": not an HDF5 file (or missing)");
    Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (file < 0)
      throw InputError(path + ": cannot open the specimen file");
    SpecimenData d;
    auto &P              = d.packing;
    const auto shape     = read_attr<std::uint8_t>(file, "shape", path);
    if (shape > 2)
      throw InputError(path + ": unknown specimen shape code " + std::to_string(shape) +
                       " (expected 0 disc, 1 rectangle, 2 flattened disc); was the file written by a newer kolsky?");
    P.shape.kind         = SpecimenShape::Kind(shape);
    P.shape.radius       = read_attr<double>(file, "radius", path);
    if (P.shape.kind == SpecimenShape::Kind::flattened_disc)
      P.shape.flat_x = read_attr<double>(file, "flat_x", path);
    P.shape.width        = read_attr<double>(file, "width", path);
    P.shape.height       = read_attr<double>(file, "height", path);
    d.thickness          = read_attr<double>(file, "thickness", path);
    d.bond_gap           = read_attr<double>(file, "bond_gap", path);
    d.bond_seed          = read_attr<std::uint64_t>(file, "bond_seed", path);
    const auto x         = read<double>(file, "/particles/x", path);
    const auto y         = read<double>(file, "/particles/y", path);
    P.radii              = read<double>(file, "/particles/radius", path);
    d.grains.particle_grain = read<std::uint32_t>(file, "/particles/grain", path);
    d.grains.grain_mineral  = read<std::uint32_t>(file, "/grains/mineral", path);
    const auto names        = read<std::uint8_t>(file, "/minerals/names", path);
    d.mineral_density       = read<double>(file, "/minerals/density", path);
    d.bonds.i               = read<std::uint32_t>(file, "/bonds/i", path);
    d.bonds.j               = read<std::uint32_t>(file, "/bonds/j", path);
    d.bonds.klass           = read<std::uint8_t>(file, "/bonds/class", path);
    d.bonds.tensile         = read<float>(file, "/bonds/tensile_strength", path);
    d.bonds.cohesion        = read<float>(file, "/bonds/cohesion", path);
    std::stringstream ss(std::string(names.begin(), names.end()));
    for (std::string line; std::getline(ss, line);)
      d.grains.minerals.push_back(line);
    const std::size_t N = x.size(), B = d.bonds.i.size();
    if (y.size() != N || P.radii.size() != N || d.grains.particle_grain.size() != N ||
        d.mineral_density.size() != d.grains.minerals.size() || d.bonds.j.size() != B || d.bonds.klass.size() != B ||
        d.bonds.tensile.size() != B || d.bonds.cohesion.size() != B)
      throw InputError(path + ": inconsistent dataset sizes in the specimen file");
    for (const auto g : d.grains.particle_grain)
      if (g >= d.grains.grain_mineral.size())
        throw InputError(path + ": a particle names a grain the file does not hold");
    for (const auto m : d.grains.grain_mineral)
      if (m >= d.grains.minerals.size())
        throw InputError(path + ": a grain names a mineral the file does not hold");
    for (std::size_t b = 0; b < B; ++b)
      if (d.bonds.i[b] >= N || d.bonds.j[b] >= N)
        throw InputError(path + ": a bond names a particle the file does not hold");
    P.centres.resize(N);
    for (std::size_t p = 0; p < N; ++p)
      P.centres[p] = Eigen::Vector2d(x[p], y[p]);
    return d;
  }
} // namespace kolsky::grains
