#include <kolsky/analysis/fragments.h>
#include <kolsky/analysis/particle_damage.h>
#include <kolsky/dem/measurement.h>
#include <kolsky/scenes/particle_snapshots.h>

namespace kolsky::scenes
{
  io::PointCloud particle_cloud(const dem::Model &model)
  {
    const dem::Particles &p = model.particles();
    const dem::Contacts &c = model.contacts();
    const std::size_t n = p.size();
    io::PointCloud cloud;
    cloud.x = p.x;
    cloud.y = p.y;
    std::vector<double> grain(n), mineral(n), velocity(2 * n);
    for (std::size_t i = 0; i < n; ++i)
      {
        grain[i] = p.grain[i];
        mineral[i] = p.mineral[i];
        velocity[2 * i] = p.vx[i];
        velocity[2 * i + 1] = p.vy[i];
      }
    const auto intact = analysis::intact_bond_pairs(c.i, c.j, c.state, dem::contact_bonded);
    const auto fragments = analysis::find_fragments(analysis::disc_volumes(p.radius, model.thickness()), intact);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> broken;
    for (const dem::CrackRecord &r : model.cracks())
      broken.emplace_back(r.i, r.j);
    const analysis::ParticleDamage damage = analysis::particle_damage(n, intact, broken);
    std::vector<double> stress;
    stress.reserve(3 * n);
    for (const auto &s : dem::particle_stress(model))
      stress.insert(stress.end(), s.begin(), s.end());
    cloud.scalars = {{"radius", p.radius},
                     {"grain", grain},
                     {"mineral", mineral},
                     {"fragment", std::vector<double>(fragments.fragment_of.begin(), fragments.fragment_of.end())},
                     {"damage", damage.share},
                     {"broken_bonds", damage.broken}};
    cloud.vectors = {{"velocity", velocity}};
    cloud.tensors = {{"stress", stress}};
    return cloud;
  }

  io::PointCloud crack_cloud(const dem::Model &model, double clock_offset)
  {
    io::PointCloud cloud;
    std::vector<double> tg, shear, time, angle, width, energy;
    for (const dem::CrackRecord &r : model.cracks())
      {
        cloud.x.push_back(r.x);
        cloud.y.push_back(r.y);
        tg.push_back(r.transgranular);
        shear.push_back(r.shear);
        time.push_back(r.time + clock_offset);
        angle.push_back(r.angle);
        width.push_back(r.width);
        energy.push_back(r.energy);
      }
    cloud.scalars = {{"transgranular", tg}, {"shear", shear}, {"time", time},
                     {"angle", angle},      {"width", width}, {"energy", energy}};
    return cloud;
  }

  void add_dem_series(Snapshots &snapshots, const dem::Model &model, double crack_clock_offset)
  {
    snapshots.add_series("particles",
                         [&model](const std::string &path, double t) { io::write_vtu(path, particle_cloud(model), t); });
    snapshots.add_series("cracks", [&model, crack_clock_offset](const std::string &path, double t) {
      io::write_vtu(path, crack_cloud(model, crack_clock_offset), t);
    });
  }
} // namespace kolsky::scenes
