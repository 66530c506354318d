// Checkpoints of the DEM model.
#include <kolsky/core/binary_record.h>
#include <kolsky/core/checkpoint_file.h>
#include <kolsky/core/input_error.h>
#include <kolsky/dem/model.h>

#include <sstream>

namespace kolsky::dem
{
  namespace
  {
    template <class IO, class P>
    void class_fields(IO &io, P &c)
    {
      io.str(c.name);
      io.pod(c.linear_modulus);
      io.pod(c.linear_stiffness_ratio);
      io.pod(c.friction);
      io.pod(c.bond_modulus);
      io.pod(c.bond_stiffness_ratio);
      io.pod(c.friction_angle);
      io.pod(c.cohesion_mean);
      io.pod(c.cohesion_std);
      io.pod(c.tensile_mean);
      io.pod(c.tensile_std);
    }
  } // namespace

  // Every member the future depends on, in one order for writing and reading.
  template <class IO, class M>
  void Model::serialize(IO &io, M &m)
  {
    io.pod(m.opt_.thickness);
    io.pod(m.opt_.skin);
    io.pod(m.opt_.local_damping);
    io.pod(m.opt_.viscous_damping);
    io.pod(m.opt_.safety);
    io.pod(m.opt_.loading_axis);
    class_fields(io, m.params_.intergranular);
    std::uint64_t nt = m.params_.transgranular.size();
    io.pod(nt);
    m.params_.transgranular.resize(nt);
    for (auto &c : m.params_.transgranular)
      class_fields(io, c);
    io.pod(m.params_.beta);
    io.pod(m.params_.bonded_contacts_slide);

    Particles &p = m.p_;
    io.vec(p.x), io.vec(p.y), io.vec(p.vx), io.vec(p.vy), io.vec(p.rotation), io.vec(p.omega);
    io.vec(p.fx), io.vec(p.fy), io.vec(p.moment), io.vec(p.radius), io.vec(p.mass), io.vec(p.inertia);
    io.vec(p.mineral), io.vec(p.grain), io.vec(p.fixity);

    Contacts &c = m.c_;
    io.vec(c.i), io.vec(c.j), io.vec(c.state), io.vec(c.klass), io.vec(c.fs_linear), io.vec(c.fs_bond);
    io.vec(c.m_bond), io.vec(c.gap_bond), io.vec(c.tensile), io.vec(c.cohesion);
    io.vec(c.fx), io.vec(c.fy), io.vec(c.mi), io.vec(c.mj);
    NeighbourList &list = m.list_;
    io.vec(list.first_i_), io.vec(list.first_j_), io.vec(list.by_j_);
    Walls &walls = m.walls_;
    io.vec(walls.wc_wall_), io.vec(walls.wc_particle_), io.vec(walls.wc_fs_), io.vec(walls.wc_fx_),
      io.vec(walls.wc_fy_), io.vec(walls.wc_m_);

    std::uint64_t nw = walls.walls_.size();
    io.pod(nw);
    walls.walls_.resize(nw);
    for (Walls::Wall &w : walls.walls_)
      {
        io.pod(w.spec.a), io.pod(w.spec.b), io.pod(w.spec.drive), io.pod(w.spec.modulus);
        io.pod(w.spec.stiffness_ratio), io.pod(w.spec.friction), io.str(w.spec.name);
        io.pod(w.offset), io.pod(w.velocity), io.pod(w.force), io.pod(w.offset_at_forces);
        io.pod(w.moment_origin), io.pod(w.work), io.pod(w.travel);
        io.pod(w.direction), io.vec(w.station), io.vec(w.shape_u), io.vec(w.shape_v);
        io.vec(w.shape_u_at_forces), io.vec(w.station_force), io.vec(w.station_force_old);
      }
    io.vec(m.cracks_.records_);
    io.pod(m.time_), io.pod(m.steps_), io.pod(m.rebuilds_), io.pod(list.travel_), io.pod(list.valid_);
    io.pod(m.forces_valid_), io.pod(list.skin_);
    EnergyAccount &a = m.account_;
    io.pod(a.slip), io.pod(a.local_damping), io.pod(a.viscous_damping), io.pod(a.broken), io.pod(a.initial);
    io.pod(a.held_work), io.pod(a.external_work), io.pod(m.last_dt_), io.pod(a.started);
    io.vec(a.held_), io.vec(a.held_fx_), io.vec(a.held_fy_), io.vec(a.held_m_);
  }

  std::string Model::checkpoint_state() const
  {
    core::BinaryWriter w;
    serialize(w, const_cast<Model &>(*this));
    std::ostringstream rng;
    rng << rng_;
    w.str(rng.str());
    return w.bytes();
  }

  void Model::restore_checkpoint_state(const std::string &bytes, const std::string &what)
  {
    const unsigned threads = opt_.threads, min_blocks = opt_.min_parallel_blocks;
    core::BinaryReader r(bytes, what);
    serialize(r, *this);
    std::string rng;
    r.str(rng);
    r.expect_end();
    std::istringstream(rng) >> rng_;
    opt_.threads             = threads;
    opt_.min_parallel_blocks = min_blocks;
    update_coefficients();
  }

  core::CheckpointHeader Model::checkpoint_header(const std::string &scene) const
  {
    core::CheckpointHeader h;
    h.scene     = scene;
    h.particles = p_.size();
    h.contacts  = c_.i.size();
    h.step      = steps_;
    h.time      = time_;
    return h;
  }

  void Model::check_checkpoint_counts(const core::CheckpointHeader &header, const std::string &what) const
  {
    if (header.particles != p_.size() || header.contacts != c_.i.size())
      throw core::InputError(what + ": its header records " + std::to_string(header.particles) + " particles and " +
                             std::to_string(header.contacts) + " contacts, its DEM state holds " +
                             std::to_string(p_.size()) + " and " + std::to_string(c_.i.size()));
  }

  void Model::save_checkpoint(const std::string &path) const
  {
    core::Checkpoint c;
    c.header = checkpoint_header("dem model");
    c.add("dem", checkpoint_state());
    core::write_checkpoint(path, c);
  }

  void Model::load_checkpoint(const std::string &path)
  {
    const core::Checkpoint c = core::read_checkpoint(path);
    const std::string what = "checkpoint '" + path + "'";
    restore_checkpoint_state(c.section("dem"), what);
    check_checkpoint_counts(c.header, what);
  }
} // namespace kolsky::dem
