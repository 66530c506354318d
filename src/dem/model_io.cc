// Checkpoints of the DEM model.
#include <kolsky/core/input_error.h>
#include <kolsky/dem/model.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>

namespace kolsky::dem
{
  namespace
  {
    constexpr char magic[] = "KOLSKY-DEM-CHECKPOINT-2";

    class Writer
    {
    public:
      explicit Writer(std::ostream &o) : out(o) {}
      template <class T>
      void pod(const T &v)
      {
        static_assert(std::is_trivially_copyable_v<T>);
        out.write(reinterpret_cast<const char *>(&v), sizeof(T));
      }
      template <class T>
      void vec(const std::vector<T> &v)
      {
        pod(std::uint64_t(v.size()));
        if (!v.empty())
          out.write(reinterpret_cast<const char *>(v.data()), std::streamsize(v.size() * sizeof(T)));
      }
      void str(const std::string &s)
      {
        pod(std::uint64_t(s.size()));
        out.write(s.data(), std::streamsize(s.size()));
      }
      std::ostream &out;
    };

    class Reader
    {
    public:
      Reader(std::istream &i, std::string p) : in(i), path(std::move(p)) {}
      void check()
      {
        if (!in)
          throw core::InputError("DEM checkpoint '" + path + "': the file is truncated or unreadable");
      }
      template <class T>
      void pod(T &v)
      {
        in.read(reinterpret_cast<char *>(&v), sizeof(T));
        check();
      }
      template <class T>
      void vec(std::vector<T> &v)
      {
        std::uint64_t n = 0;
        pod(n);
        if (n > (std::uint64_t(1) << 40) / sizeof(T))
          throw core::InputError("DEM checkpoint '" + path + "': an array length is implausible");
        v.resize(n);
        if (n)
          in.read(reinterpret_cast<char *>(v.data()), std::streamsize(n * sizeof(T)));
        check();
      }
      void str(std::string &s)
      {
        std::uint64_t n = 0;
        pod(n);
        if (n > (1u << 24))
          throw core::InputError("DEM checkpoint '" + path + "': a string length is implausible");
        s.resize(n);
        in.read(s.data(), std::streamsize(n));
        check();
      }
      std::istream &in;
      std::string path;
    };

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
      }
    io.vec(m.cracks_.records_);
    io.pod(m.time_), io.pod(m.steps_), io.pod(m.rebuilds_), io.pod(list.travel_), io.pod(list.valid_);
    io.pod(m.forces_valid_), io.pod(list.skin_);
    EnergyAccount &a = m.account_;
    io.pod(a.slip), io.pod(a.local_damping), io.pod(a.viscous_damping), io.pod(a.broken), io.pod(a.initial);
    io.pod(a.held_work), io.pod(m.last_dt_), io.pod(a.started);
    io.vec(a.held_), io.vec(a.held_fx_), io.vec(a.held_fy_), io.vec(a.held_m_);
  }

  void Model::save_checkpoint(const std::string &path) const
  {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out)
        throw core::InputError("DEM checkpoint '" + path + "': cannot be created");
      Writer w(out);
      out.write(magic, sizeof(magic));
      serialize(w, const_cast<Model &>(*this));
      std::ostringstream rng;
      rng << rng_;
      w.str(rng.str());
      out.write(magic, sizeof(magic));
      if (!out)
        throw core::InputError("DEM checkpoint '" + path + "': writing failed (disk full?)");
    }
    // rename so that a crash never leaves half a checkpoint under the real name
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw core::InputError("DEM checkpoint '" + path + "': cannot be renamed into place");
  }

  void Model::load_checkpoint(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw core::InputError("DEM checkpoint '" + path + "': cannot be opened");
    char head[sizeof(magic)] = {};
    in.read(head, sizeof(magic));
    if (!in || std::memcmp(head, magic, sizeof(magic)) != 0)
      throw core::InputError("DEM checkpoint '" + path + "': not a Kolsky DEM checkpoint (bad header)");
    const unsigned threads = opt_.threads, min_blocks = opt_.min_parallel_blocks;
    Reader r(in, path);
    serialize(r, *this);
    std::string rng;
    r.str(rng);
    std::istringstream(rng) >> rng_;
    in.read(head, sizeof(magic));
    if (!in || std::memcmp(head, magic, sizeof(magic)) != 0)
      throw core::InputError("DEM checkpoint '" + path + "': the trailer is missing (truncated file)");
    opt_.threads             = threads;
    opt_.min_parallel_blocks = min_blocks;
    update_coefficients();
  }
} // namespace kolsky::dem
