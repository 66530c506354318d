#include <kolsky/dem/blocks.h>
#include <kolsky/dem/crack_log.h>
#include <kolsky/io/results_file.h>

#include <algorithm>
#include <cmath>

namespace kolsky::dem
{
  double crack_angle(double nx, double ny, double axis)
  {
    double a = std::atan2(nx, -ny) - axis;
    a        = std::fmod(a * 180.0 / M_PI, 180.0);
    if (a < 0)
      a += 180.0;
    if (a >= 180.0)
      a -= 180.0;
    return a;
  }

  CrackRecord CrackLog::record_of(const Contacts &cs, const Particles &p, std::size_t c, const BondProperties &bp,
                                  double time, double axis) const
  {
    const std::uint32_t i = cs.i[c], j = cs.j[c];
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    const double d = std::sqrt(dx * dx + dy * dy), nx = dx / d, ny = dy / d;
    const double g  = d - p.radius[i] - p.radius[j];
    const double fn = bp.kn * (g - double(cs.gap_bond[c]));
    CrackRecord r;
    r.time          = time;
    r.x             = p.x[i] + (p.radius[i] + 0.5 * g) * nx;
    r.y             = p.y[i] + (p.radius[i] + 0.5 * g) * ny;
    r.angle         = crack_angle(nx, ny, axis);
    r.transgranular = cs.klass[c] != 0;
    r.shear         = (cs.state[c] & contact_broke_shear) != 0;
    r.radius        = bp.geometry.radius;
    r.width         = 2 * bp.geometry.radius;
    r.energy        = bond_energy(bp, fn, cs.fs_bond[c], cs.m_bond[c]);
    r.i             = i;
    r.j             = j;
    return r;
  }

  void CrackLog::log_breaks(Contacts &cs, const Particles &p, const std::vector<double> &breaks_per_block,
                            const ClassCoefficients *coefficients, double thickness, double beta, double time,
                            double loading_axis_deg, double &broken_energy)
  {
    const double axis = loading_axis_deg * M_PI / 180.0;
    for (std::size_t b = 0; b < breaks_per_block.size(); ++b)
      {
        if (breaks_per_block[b] == 0)
          continue;
        const std::size_t lo = b * block, hi = std::min(cs.size(), lo + block);
        for (std::size_t c = lo; c < hi; ++c)
          {
            if (!(cs.state[c] & contact_broke_now))
              continue;
            const BondProperties bp = bond_properties(cs, p, coefficients[cs.klass[c]], c, thickness, beta);
            records_.push_back(record_of(cs, p, c, bp, time, axis));
            broken_energy += records_.back().energy;
            cs.fs_bond[c] = 0;
            cs.m_bond[c]  = 0;
            cs.state[c] &= std::uint8_t(~(contact_broke_now | contact_broke_shear));
          }
      }
  }

  void CrackLog::write(io::ResultsFile &file, const std::string &group, double loading_axis_deg) const
  {
    std::vector<double> t, x, y, a, w, r, e;
    std::vector<std::int64_t> tg, sh, i, j;
    for (const CrackRecord &c : records_)
      {
        t.push_back(c.time);
        x.push_back(c.x);
        y.push_back(c.y);
        a.push_back(c.angle);
        w.push_back(c.width);
        r.push_back(c.radius);
        e.push_back(c.energy);
        tg.push_back(c.transgranular ? 1 : 0);
        sh.push_back(c.shear ? 1 : 0);
        i.push_back(c.i);
        j.push_back(c.j);
      }
    file.write_vector(group + "/time", t, "s");
    file.write_vector(group + "/x", x, "m");
    file.write_vector(group + "/y", y, "m");
    file.write_vector(group + "/angle", a, "deg");
    file.write_vector(group + "/width", w, "m");
    file.write_vector(group + "/radius", r, "m");
    file.write_vector(group + "/energy", e, "J");
    file.write_vector(group + "/transgranular", tg, "1");
    file.write_vector(group + "/shear", sh, "1");
    file.write_vector(group + "/particle_i", i, "1");
    file.write_vector(group + "/particle_j", j, "1");
    file.write_attribute(group + "/angle", "measured_from",
                         "crack line (perpendicular to the bond axis) from the loading axis at " +
                           std::to_string(loading_axis_deg) + " deg from x");
  }
} // namespace kolsky::dem
