#include <kolsky/core/input_error.h>
#include <kolsky/dem/stable_step.h>

#include <cmath>
#include <vector>

namespace kolsky::dem
{
  namespace
  {
    // Stiffness sums contact c adds to its particles: k_n + k_s, and the
    // rotational k_s d^2 + k_rot at i and at j.
    void contact_stiffness(const StepLimitInput &in, std::size_t c, double &kt, double &kr_i, double &kr_j)
    {
      const Particles &p = in.particles;
      const Contacts &cs = in.contacts;
      const std::uint32_t i = cs.i[c], j = cs.j[c];
      const ClassCoefficients &k = in.coefficients[cs.klass[c]];
      const double ri = p.radius[i], rj = p.radius[j];
      const double g = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) - ri - rj;
      const double di = ri + 0.5 * g, dj = rj + 0.5 * g;
      const double kn = pfc_normal_stiffness(k.e_lin, ri, rj, in.thickness);
      double kn_sum = kn, ks_sum = kn * k.inv_ratio_lin, krot = 0;
      if (cs.state[c] & contact_bonded)
        {
          const BondProperties b = bond_properties(cs, p, k, c, in.thickness, in.beta);
          kn_sum += b.kn;
          ks_sum += b.ks;
          krot = b.krot;
        }
      kt   = kn_sum + ks_sum;
      kr_i = ks_sum * di * di + krot;
      kr_j = ks_sum * dj * dj + krot;
    }

    // The limiting class at the limiting particle: the class (or wall) that
    // contributes most to its stiffness sum.
    void find_limiting_class(const StepLimitInput &in, StepLimit &best)
    {
      const Contacts &cs = in.contacts;
      std::vector<double> by_class(in.classes, 0.0);
      for (std::size_t c = 0; c < cs.size(); ++c)
        if (cs.i[c] == best.particle || cs.j[c] == best.particle)
          {
            double t = 0, ri = 0, rj = 0;
            contact_stiffness(in, c, t, ri, rj);
            by_class[cs.klass[c]] += best.rotational ? (cs.i[c] == best.particle ? ri : rj) : t;
          }
      double top = -1;
      for (std::size_t k = 0; k < by_class.size(); ++k)
        if (by_class[k] > top)
          top = by_class[k], best.limiting_class = int(k);
      for (std::size_t k = 0; k < in.walls.candidate_count(); ++k)
        if (in.walls.candidate_particle(k) == best.particle)
          {
            double t = 0, r = 0;
            in.walls.candidate_stiffness(k, in.particles, in.thickness, t, r);
            const double v = best.rotational ? r : t;
            if (v > top)
              top = v, best.limiting_class = -1, best.wall_id = in.walls.candidate_wall(k);
          }
    }
  } // namespace

  StepLimit stable_step_limit(const StepLimitInput &in)
  {
    const Particles &p = in.particles;
    const Contacts &cs = in.contacts;
    const std::size_t n = p.size();
    std::vector<double> kt(n, 0.0), kr(n, 0.0);
    for (std::size_t c = 0; c < cs.size(); ++c)
      {
        double t = 0, ri = 0, rj = 0;
        contact_stiffness(in, c, t, ri, rj);
        kt[cs.i[c]] += t;
        kt[cs.j[c]] += t;
        kr[cs.i[c]] += ri;
        kr[cs.j[c]] += rj;
      }
    for (std::size_t k = 0; k < in.walls.candidate_count(); ++k)
      {
        double t = 0, r = 0;
        in.walls.candidate_stiffness(k, p, in.thickness, t, r);
        kt[in.walls.candidate_particle(k)] += t;
        kr[in.walls.candidate_particle(k)] += r;
      }
    StepLimit best;
    for (std::size_t q = 0; q < n; ++q)
      {
        if ((p.fixity[q] & (fix_x | fix_y)) != (fix_x | fix_y) && kt[q] > 0)
          {
            const double dt = std::sqrt(p.mass[q] / kt[q]);
            if (dt < best.dt)
              best.dt = dt, best.particle = q, best.rotational = false;
          }
        if (!(p.fixity[q] & fix_rotation) && kr[q] > 0)
          {
            const double dt = std::sqrt(p.inertia[q] / kr[q]);
            if (dt < best.dt)
              best.dt = dt, best.particle = q, best.rotational = true;
          }
      }
    if (std::isfinite(best.dt))
      find_limiting_class(in, best);
    return best;
  }

  std::string describe_step_limit(const StepLimit &l, const StepLimitInput &in,
                                  const std::vector<std::string> &class_names)
  {
    if (!std::isfinite(l.dt))
      return "no particle has a contact";
    std::string cls;
    if (l.limiting_class == -1)
      cls = "wall '" + in.walls.spec(l.wall_id).name + "' contacts";
    else if (l.limiting_class == 0)
      cls = "IG contacts";
    else
      cls = "TG (" + class_names.at(std::size_t(l.limiting_class)) + ") contacts";
    return std::string(l.rotational ? "rotational" : "translational") + " limit sqrt(" +
           (l.rotational ? "I" : "m") + "/sum k) of particle " + std::to_string(l.particle) +
           " (radius " + core::message_number(in.particles.radius[l.particle]) + " m), dominated by its " + cls;
  }
} // namespace kolsky::dem
