// Stepping a bar: velocity Verlet with the dashpots in the closing kick, the
// loads on its end faces, the gauges and the energy account.

#include "bar_discretisation.h"

#include <kolsky/core/binary_record.h>
#include <kolsky/fem/sums.h>

#include <algorithm>
#include <stdexcept>

namespace kolsky::fem
{
  using dealii::Vector;

  BarState::BarState(unsigned n_dofs, const FaceTrace (&traces)[2])
  {
    for (Vector<double> *x : {&u, &v, &a, &f, &ku})
      x->reinit(n_dofs);
    for (unsigned e = 0; e < 2; ++e)
      {
        const unsigned nn = traces[e].n_nodes();
        FaceLoad &face = faces[e];
        for (std::vector<double> *x : {&face.pending, &face.du_axial, &face.du_lateral, &face.fext_prev,
                                       &face.fd_axial_prev, &face.fd_lateral_prev})
          x->assign(nn, 0.0);
      }
  }

  void Bar::set_pulse(unsigned face, std::shared_ptr<const Pulse> pulse)
  {
    check_face(face);
    state_->faces[face].pulse = std::move(pulse);
  }

  namespace
  {
    // A loaded face turns into a dashpot once the load window [t - dt, t + dt]
    // of compute_forces() has left the pulse entirely, so that load and
    // dashpot never act together.
    bool dashpot_active(const BarSettings &s, const BarState::FaceLoad &face, unsigned e, double t, double dt)
    {
      if (face.pulse)
        {
          const bool over = t - dt >= face.pulse->end_time();
          return over && (s.loaded_end_absorbs_after_pulse || s.end_condition[e] == EndCondition::dashpot);
        }
      return s.end_condition[e] == EndCondition::dashpot;
    }

    constexpr unsigned no_dof = dealii::numbers::invalid_unsigned_int;
  } // namespace

  void Bar::initialize(double t)
  {
    if (!(dt_ > 0.0))
      throw std::logic_error("bar '" + name() + "': set_time_step() before initialize()");
    time_ = t;
    compute_forces(t);
    // the accelerations of the opening kick, with the dashpots at the initial velocity
    const BarDiscretisation &m = *mesh_;
    BarState &s = *state_;
    for (unsigned i = 0; i < s.u.size(); ++i)
      s.a[i] = m.constrained[i] ? 0.0 : s.f[i] / m.mass[i];
    for (unsigned e = 0; e < 2; ++e)
      {
        if (!dashpot_active(settings_, s.faces[e], e, t, dt_))
          continue;
        const FaceTrace &trace = m.faces[e];
        for (unsigned k = 0; k < trace.n_nodes(); ++k)
          {
            const unsigned i = trace.node(k).axial_dof;
            if (!m.constrained[i])
              s.a[i] -= m.dashpots[e].axial[k] * s.v[i] / m.mass[i];
            if (trace.node(k).lateral_dof != no_dof)
              {
                const unsigned j = trace.node(k).lateral_dof;
                if (!m.constrained[j])
                  s.a[j] -= m.dashpots[e].lateral[k] * s.v[j] / m.mass[j];
              }
          }
      }
    s.forces_fresh = false;
  }

  void Bar::half_kick(double dt)
  {
    const BarDiscretisation &m = *mesh_;
    BarState &s = *state_;
    const unsigned n = s.u.size();
    if (!s.forces_fresh)
      {
        for (unsigned i = 0; i < n; ++i)
          s.v[i] += 0.5 * dt * s.a[i];
        return;
      }
    // closing kick: interior dofs explicit, dashpot dofs trapezoidal
    for (unsigned i = 0; i < n; ++i)
      if (!m.constrained[i])
        {
          s.a[i] = s.f[i] / m.mass[i];
          s.v[i] += 0.5 * dt * s.a[i];
        }
    for (unsigned e = 0; e < 2; ++e)
      {
        BarState::FaceLoad &face = s.faces[e];
        const FaceTrace &trace = m.faces[e];
        const bool active = dashpot_active(settings_, face, e, time_, dt_);
        auto damp = [&](unsigned i, double c, double &fd_prev, double du) {
          if (m.constrained[i])
            return;
          double fd = 0.0;
          if (active && c > 0.0)
            {
              s.v[i] /= 1.0 + 0.5 * dt * c / m.mass[i];
              fd = c * s.v[i];
              s.a[i] = (s.f[i] - fd) / m.mass[i];
            }
          s.dashpot_work += 0.5 * (fd_prev + fd) * du;
          fd_prev = fd;
        };
        for (unsigned k = 0; k < trace.n_nodes(); ++k)
          {
            damp(trace.node(k).axial_dof, m.dashpots[e].axial[k], face.fd_axial_prev[k], face.du_axial[k]);
            if (trace.node(k).lateral_dof != no_dof)
              damp(trace.node(k).lateral_dof, m.dashpots[e].lateral[k], face.fd_lateral_prev[k],
                   face.du_lateral[k]);
            face.du_axial[k] = face.du_lateral[k] = 0.0;
          }
      }
    s.forces_fresh = false;
  }

  void Bar::drift(double dt)
  {
    BarState &s = *state_;
    for (unsigned e = 0; e < 2; ++e)
      {
        const FaceTrace &trace = mesh_->faces[e];
        BarState::FaceLoad &face = s.faces[e];
        for (unsigned k = 0; k < trace.n_nodes(); ++k)
          {
            face.du_axial[k] = dt * s.v[trace.node(k).axial_dof];
            face.du_lateral[k] = trace.node(k).lateral_dof != no_dof ? dt * s.v[trace.node(k).lateral_dof] : 0.0;
          }
      }
    s.u.add(dt, s.v);
    time_ += dt;
  }

  void Bar::compute_forces(double t)
  {
    const BarDiscretisation &m = *mesh_;
    BarState &s = *state_;
    m.apply_stiffness(s.u, s.ku);
    s.f.equ(-1.0, s.ku);
    for (unsigned e = 0; e < 2; ++e)
      {
        BarState::FaceLoad &face = s.faces[e];
        const FaceTrace &trace = m.faces[e];
        const double sign = e == 0 ? 1.0 : -1.0; // a compressive pressure pushes into the bar
        double pressure = 0.0;
        if (face.pulse && t - dt_ < face.pulse->end_time())
          pressure = face.pulse->average(t - dt_, t + dt_);
        face.applied_total = 0.0;
        for (unsigned k = 0; k < trace.n_nodes(); ++k)
          {
            const double fk = sign * pressure * trace.node(k).area + face.pending[k];
            face.applied_total += fk;
            face.pending[k] = 0.0;
            const unsigned i = trace.node(k).axial_dof;
            if (!m.constrained[i])
              s.f[i] += fk;
            s.external_work += 0.5 * (face.fext_prev[k] + fk) * face.du_axial[k];
            face.fext_prev[k] = fk;
          }
      }
    for (unsigned i = 0; i < s.u.size(); ++i)
      if (m.constrained[i])
        s.f[i] = 0.0;
    s.forces_fresh = true;
  }

  void Bar::step()
  {
    half_kick(dt_);
    drift(dt_);
    compute_forces(time_);
    half_kick(dt_);
  }

  // ---------------------------------------------------------------- faces
  const FaceTrace &Bar::face_trace(unsigned face) const
  {
    check_face(face);
    return mesh_->faces[face];
  }
  unsigned Bar::face_n_nodes(unsigned face) const { return face_trace(face).n_nodes(); }
  double Bar::face_node_mass(unsigned face, unsigned k) const
  {
    return mesh_->mass[face_trace(face).node(k).axial_dof];
  }
  double Bar::face_node_area(unsigned face, unsigned k) const { return face_trace(face).node(k).area; }
  double Bar::face_node_displacement(unsigned face, unsigned k) const
  {
    return state_->u[face_trace(face).node(k).axial_dof];
  }
  double Bar::face_node_velocity(unsigned face, unsigned k) const
  {
    return state_->v[face_trace(face).node(k).axial_dof];
  }
  double Bar::face_mean_displacement(unsigned face) const { return face_trace(face).mean(state_->u); }
  void Bar::add_face_force(unsigned face, double lateral, double force)
  {
    const FaceTrace &trace = face_trace(face);
    std::vector<double> &pending = state_->faces[face].pending;
    for (const auto &[k, phi] : trace.shape_values(lateral))
      pending[k] += force * phi;
  }
  void Bar::add_face_uniform_force(unsigned face, double force)
  {
    const FaceTrace &trace = face_trace(face);
    for (unsigned k = 0; k < trace.n_nodes(); ++k)
      state_->faces[face].pending[k] += force * trace.node(k).area / mesh_->area;
  }
  double Bar::face_applied_force(unsigned face) const
  {
    check_face(face);
    return state_->faces[face].applied_total;
  }

  // ---------------------------------------------------------------- gauges
  unsigned Bar::add_gauge(const std::string &gname, double x, double lateral)
  {
    if (x < 0.0 || x > settings_.length)
      throw std::invalid_argument("bar '" + name() + "': gauge '" + gname + "' at x = " + std::to_string(x) +
                                  " m lies outside the bar");
    const double half = settings_.model == BarModel::fem1d ? 0.0 : 0.5 * settings_.diameter;
    const double lo = settings_.model == BarModel::fem2d ? -half : 0.0;
    if (lateral < lo - 1e-12 || lateral > half + 1e-12)
      throw std::invalid_argument("bar '" + name() + "': gauge '" + gname + "' lateral coordinate " +
                                  std::to_string(lateral) + " m lies outside the cross-section");
    state_->gauges.push_back(mesh_->locate(x, lateral));
    return state_->gauges.size() - 1;
  }
  unsigned Bar::n_gauges() const { return state_->gauges.size(); }

  namespace
  {
    double gauge_sum(const std::vector<double> &weights, const BarDiscretisation::Stencil &st, const Vector<double> &x)
    {
      double s = 0.0;
      for (unsigned i = 0; i < st.dofs.size(); ++i)
        s += weights[i] * x[st.dofs[i]];
      return s;
    }
  } // namespace

  double Bar::gauge_strain(unsigned g) const
  {
    const auto &st = state_->gauges[g];
    return gauge_sum(st.dx, st, state_->u);
  }
  double Bar::gauge_displacement(unsigned g) const
  {
    const auto &st = state_->gauges[g];
    return gauge_sum(st.value, st, state_->u);
  }
  double Bar::gauge_velocity(unsigned g) const
  {
    const auto &st = state_->gauges[g];
    return gauge_sum(st.value, st, state_->v);
  }

  // ---------------------------------------------------------------- energy
  BarEnergy Bar::energy() const
  {
    const BarState &s = *state_;
    BarEnergy e;
    Vector<double> ku(s.u.size());
    mesh_->apply_stiffness(s.u, ku);
    e.strain = 0.5 * dot(s.u, ku);
    for (unsigned i = 0; i < s.u.size(); ++i)
      e.kinetic += 0.5 * mesh_->mass[i] * s.v[i] * s.v[i];
    e.dashpot_absorbed = s.dashpot_work;
    e.external_work = s.external_work;
    return e;
  }

  double Bar::shadow_energy() const
  {
    const BarState &s = *state_;
    Vector<double> ku(s.u.size());
    mesh_->apply_stiffness(s.u, ku);
    double sum = 0.5 * dot(s.u, ku), c = 0.0;
    for (unsigned i = 0; i < s.u.size(); ++i)
      {
        sum += 0.5 * mesh_->mass[i] * s.v[i] * s.v[i];
        if (!mesh_->constrained[i])
          c += ku[i] * ku[i] / mesh_->mass[i];
      }
    return sum - dt_ * dt_ / 8.0 * c;
  }

  // ----------------------------------------------------------- checkpoints
  namespace
  {
    void write_vector(core::BinaryWriter &out, const Vector<double> &x)
    {
      out.vec(std::vector<double>(x.begin(), x.end()));
    }

    void read_vector(core::BinaryReader &in, Vector<double> &x)
    {
      std::vector<double> values(x.size());
      in.vec_of_size(values);
      std::copy(values.begin(), values.end(), x.begin());
    }
  } // namespace

  void Bar::save_state(core::BinaryWriter &out) const
  {
    const BarState &s = *state_;
    for (const Vector<double> *x : {&s.u, &s.v, &s.a, &s.f, &s.ku})
      write_vector(out, *x);
    for (const BarState::FaceLoad &face : s.faces)
      {
        out.vec(face.pending), out.pod(face.applied_total), out.vec(face.du_axial), out.vec(face.du_lateral);
        out.vec(face.fext_prev), out.vec(face.fd_axial_prev), out.vec(face.fd_lateral_prev);
      }
    out.pod(s.forces_fresh), out.pod(s.dashpot_work), out.pod(s.external_work);
    out.pod(dt_), out.pod(time_);
  }

  void Bar::restore_state(core::BinaryReader &in)
  {
    BarState &s = *state_;
    for (Vector<double> *x : {&s.u, &s.v, &s.a, &s.f, &s.ku})
      read_vector(in, *x);
    for (BarState::FaceLoad &face : s.faces)
      {
        in.vec_of_size(face.pending), in.pod(face.applied_total), in.vec_of_size(face.du_axial);
        in.vec_of_size(face.du_lateral), in.vec_of_size(face.fext_prev), in.vec_of_size(face.fd_axial_prev);
        in.vec_of_size(face.fd_lateral_prev);
      }
    in.pod(s.forces_fresh), in.pod(s.dashpot_work), in.pod(s.external_work);
    in.pod(dt_), in.pod(time_);
  }
} // namespace kolsky::fem
