#pragma once

// The specimen of the coupling tests: a bonded, unbreakable 8 x 8 square
// block of 0.5 mm particles whose right column touches x = -1e-6 m, moving
// at v0 in +x.
#include <kolsky/dem/model.h>

#include <memory>

namespace kolsky::test_specimens
{
  inline std::unique_ptr<dem::Model> bonded_block(double v0, double y_offset = 0.0)
  {
    dem::ModelOptions options;
    options.thickness = 0.015;
    dem::ContactParameters contacts;
    contacts.intergranular.linear_modulus = contacts.transgranular[0].linear_modulus = 20e9;
    contacts.intergranular.bond_modulus = contacts.transgranular[0].bond_modulus = 20e9;
    contacts.intergranular.tensile_mean = contacts.transgranular[0].tensile_mean = 1e12; // unbreakable
    contacts.intergranular.cohesion_mean = contacts.transgranular[0].cohesion_mean = 1e12;
    auto model = std::make_unique<dem::Model>(options, contacts);
    const double r = 0.5e-3;
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j)
        model->add_particle(-r - 1e-6 - 2 * r * i, (j - 3.5) * 2 * r + y_offset, r, 2700.0);
    model->bond_touching_pairs(1e-9, 1);
    for (std::size_t p = 0; p < model->particles().size(); ++p)
      model->particles().vx[p] = v0;
    return model;
  }
} // namespace kolsky::test_specimens
