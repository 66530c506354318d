#pragma once

#include <kolsky/grains/grains.h>

#include <cstdint>
#include <string>
#include <vector>

namespace kolsky::grains
{
  /// Everything that defines a built specimen, as plain data: what the
  /// specimen HDF5 file holds. The DEM model is rebuilt from it (particles
  /// with their mineral and grain, bonds made with the same gap tolerance and
  /// seed); the drawn bond strengths are stored too, so that a reader can
  /// check that the rebuild drew the same ones and analyses can use them.
  struct SpecimenData
  {
    Packing packing;
    GrainMap grains;
    std::vector<double> mineral_density; ///< kg/m^3, by mineral id
    double thickness        = 0;         ///< m
    double bond_gap         = 0;         ///< m, gap tolerance the bonds were made with
    std::uint64_t bond_seed = 0;
    struct Bonds
    {
      std::vector<std::uint32_t> i, j;
      std::vector<std::uint8_t> klass; ///< 0 = IG, 1 + m = TG of mineral m
      std::vector<float> tensile;      ///< Pa
      std::vector<float> cohesion;     ///< Pa
      std::size_t size() const { return i.size(); }
    } bonds;
  };

  /// Layout: /particles/{x,y,radius} (m), /particles/{grain,mineral};
  /// /grains/mineral; /minerals/{names (text, one a line), density}; /bonds/{i,j,
  /// class,tensile_strength,cohesion}; root attributes shape, radius, width,
  /// height, thickness, bond_gap, bond_seed. InputError naming the path on
  /// failure (unwritable, unreadable, missing dataset, inconsistent sizes).
  void save_specimen(const std::string &path, const SpecimenData &data);
  SpecimenData load_specimen(const std::string &path);
} // namespace kolsky::grains
