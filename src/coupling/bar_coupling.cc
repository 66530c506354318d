#include <kolsky/core/binary_record.h>
#include <kolsky/core/input_error.h>
#include <kolsky/coupling/bar_coupling.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace kolsky::coupling
{
  namespace
  {
    /// Distinct bars of the links, in link order (a bar with both faces
    /// coupled is stepped once).
    std::vector<fem::Bar *> distinct_bars(const std::vector<FaceLink> &links)
    {
      std::vector<fem::Bar *> bars;
      for (const auto &l : links)
        if (std::find(bars.begin(), bars.end(), l.bar) == bars.end())
          bars.push_back(l.bar);
      return bars;
    }

    /// Lateral points and weights at which a face force enters a bar whose
    /// face stays flat for the DEM. The 2D disc touches the bar face along a
    /// line through the thickness t of the specimen, centred on the axis: for
    /// the axisymmetric bar that line covers r in [0, t/2] with a uniform load
    /// per unit length; for the rod there is one node. (The plane-stress
    /// strip's face bends under the disc: its wall is flexible, see
    /// flexible_face.)
    std::vector<std::pair<double, double>> load_points(const FaceLink &link, double thickness)
    {
      if (link.bar->settings().model == fem::BarModel::axisymmetric)
        {
          const int n = 8;
          const double half = std::min(thickness / 2, link.bar->settings().diameter / 2);
          std::vector<std::pair<double, double>> points;
          for (int k = 0; k < n; ++k)
            points.emplace_back(half * (k + 0.5) / n, 1.0 / n);
          return points;
        }
      return {{0.0, 1.0}};
    }

    /// The plane-stress strip lies in the disc's plane: its face is the line
    /// the disc touches, and it bends where the disc presses it. Its wall
    /// follows every face node, so that a contact meets the face where it is.
    bool flexible_face(const FaceLink &link) { return link.bar->settings().model == fem::BarModel::fem2d; }

    /// Displacement and velocity of the face where the load acts: the load
    /// points' weighted sum of the face trace's interpolation. Moving the
    /// rigid wall with exactly this motion makes the wall's work F du equal
    /// to the work of the nodal forces add_face_force() spreads with the same
    /// shape functions.
    std::pair<double, double> face_motion(const fem::Bar &bar, unsigned face,
                                          const std::vector<std::pair<double, double>> &points)
    {
      double u = 0, v = 0;
      for (const auto &[lateral, weight] : points)
        for (const auto &[k, n] : bar.face_trace(face).shape_values(lateral))
          {
            u += weight * n * bar.face_node_displacement(face, k);
            v += weight * n * bar.face_node_velocity(face, k);
          }
      return {u, v};
    }
  } // namespace

  BarSpecimenCoupling::BarSpecimenCoupling(dem::Model &model, std::vector<FaceLink> links)
    : model_(model), links_(std::move(links)), bars_(distinct_bars(links_)), records_(links_.size()),
      points_(links_.size()), flexible_(links_.size()), last_u_(links_.size(), 0.0),
      last_dem_work_(links_.size(), 0.0)
  {
    for (const auto &l : links_)
      {
        if (!l.bar || l.face > 1 || l.wall >= model_.wall_count())
          throw std::invalid_argument("coupling: a face link names no bar, a face other than 0 or 1, or no wall");
        if (model_.wall_spec(l.wall).drive != dem::WallDrive::external)
          throw std::invalid_argument("coupling: the wall of link '" + l.name + "' is not externally driven");
      }
    for (std::size_t k = 0; k < links_.size(); ++k)
      {
        last_dem_work_[k] = model_.wall_work(links_[k].wall);
        points_[k] = load_points(links_[k], model_.thickness());
        if (flexible_face(links_[k]))
          make_flexible(k);
      }
  }

  void BarSpecimenCoupling::make_flexible(std::size_t link)
  {
    const FaceLink &l = links_[link];
    const fem::FaceTrace &trace = l.bar->face_trace(l.face);
    FlexibleFace &f = flexible_[link];
    f.node.resize(trace.n_nodes());
    for (unsigned k = 0; k < trace.n_nodes(); ++k)
      f.node[k] = k;
    std::sort(f.node.begin(), f.node.end(),
              [&](unsigned i, unsigned j) { return trace.node(i).lateral < trace.node(j).lateral; });
    // The wall runs along y; a station is where the wall crosses y = lateral.
    const auto &spec = model_.wall_spec(l.wall);
    const double length = std::hypot(spec.b.x - spec.a.x, spec.b.y - spec.a.y);
    const double ty = (spec.b.y - spec.a.y) / length;
    if (std::abs(ty) < 0.5)
      throw std::invalid_argument("coupling: the wall of link '" + l.name + "' does not run across the bar's face");
    std::vector<double> stations;
    for (const unsigned k : f.node)
      stations.push_back(std::clamp((trace.node(k).lateral - spec.a.y) / ty, 0.0, length));
    model_.set_wall_profile(l.wall, stations, {1.0, 0.0});
    f.u.assign(f.node.size(), 0.0);
    f.v.assign(f.node.size(), 0.0);
    f.last_u.assign(f.node.size(), 0.0);
    f.last_force.assign(f.node.size(), 0.0);
  }

  double BarSpecimenCoupling::interface_stiffness(const FaceLink &link) const
  {
    // Every wall contact has k_n = 2 t E_wall (PFC rule with L = R, A = 2 R t).
    // The count is bounded by the particles that fit side by side on the
    // face, so that the bound holds however the specimen crushes.
    const auto &p = model_.particles();
    double r_min = INFINITY;
    for (const double r : p.radius)
      r_min = std::min(r_min, r);
    const double width = link.bar->settings().diameter;
    const double count = std::max<double>(double(model_.wall_contact_count(link.wall)), std::ceil(width / (2 * r_min)));
    return dem::pfc_wall_stiffness(model_.wall_spec(link.wall).modulus, model_.thickness(), count);
  }

  double BarSpecimenCoupling::smallest_face_mass(const FaceLink &link) const
  {
    double m = INFINITY;
    for (unsigned k = 0; k < link.bar->face_n_nodes(link.face); ++k)
      m = std::min(m, link.bar->face_node_mass(link.face, k));
    return m;
  }

  double BarSpecimenCoupling::interface_time_step(const FaceLink &link) const
  {
    const double lambda = link.bar->largest_eigenvalue() + interface_stiffness(link) / smallest_face_mass(link);
    return link.bar->settings().safety_factor * 2 / std::sqrt(lambda);
  }

  double BarSpecimenCoupling::stable_time_step()
  {
    double dt = model_.stable_time_step();
    for (const fem::Bar *bar : bars_)
      dt = std::min(dt, bar->stable_time_step());
    for (const auto &l : links_)
      dt = std::min(dt, interface_time_step(l));
    return dt;
  }

  std::string BarSpecimenCoupling::stable_time_step_limiter()
  {
    std::ostringstream out;
    const double dem_dt = model_.stable_time_step();
    double best = dem_dt;
    out << "the DEM specimen (" << model_.stable_time_step_limiter() << ")";
    for (const fem::Bar *bar : bars_)
      if (bar->stable_time_step() < best)
        {
          best = bar->stable_time_step();
          out.str("");
          out << "the " << bar->name() << " bar (largest eigenvalue of its M^-1 K)";
        }
    for (const auto &l : links_)
      {
        const double dt = interface_time_step(l);
        if (dt < best)
          {
            best = dt;
            out.str("");
            out << "the " << l.name << " interface (wall contact stiffness " << interface_stiffness(l)
                << " N/m on face nodes of " << smallest_face_mass(l) << " kg)";
          }
      }
    return out.str();
  }

  void BarSpecimenCoupling::check_time_step(double dt)
  {
    const double stable = stable_time_step();
    if (dt > stable)
      {
        std::ostringstream out;
        out << "the time step " << dt << " s is above the stable step " << stable << " s of the coupled system, "
            << "limited by " << stable_time_step_limiter() << ": lower the time step or set it to 0 (automatic)";
        throw core::InputError(out.str());
      }
  }

  void BarSpecimenCoupling::push_faces()
  {
    for (std::size_t k = 0; k < links_.size(); ++k)
      {
        const FaceLink &l = links_[k];
        FlexibleFace &f = flexible_[k];
        if (!f.node.empty())
          {
            for (std::size_t j = 0; j < f.node.size(); ++j)
              {
                f.u[j] = l.bar->face_node_displacement(l.face, f.node[j]);
                f.v[j] = l.bar->face_node_velocity(l.face, f.node[j]);
              }
            model_.set_wall_profile_state(l.wall, f.u, f.v);
            continue;
          }
        const auto [u, v] = face_motion(*l.bar, l.face, points_[k]);
        model_.set_wall_state(l.wall, {u, 0.0}, {v, 0.0});
      }
  }

  void BarSpecimenCoupling::pull_forces(double dt)
  {
    for (std::size_t k = 0; k < links_.size(); ++k)
      {
        const FaceLink &l = links_[k];
        const dem::Vec2 f = model_.wall_force(l.wall); // force of the particles on the wall
        InterfaceRecord &r = records_[k];
        FlexibleFace &flex = flexible_[k];
        if (!flex.node.empty())
          {
            // Each station's force enters its own face node, which the wall
            // followed in this step: the work is sum_j F_j du_j on both sides.
            const std::vector<double> &station_force = model_.wall_profile_forces(l.wall);
            double work = 0;
            for (std::size_t j = 0; j < flex.node.size(); ++j)
              {
                if (forces_started_)
                  {
                    l.bar->add_face_force(l.face, l.bar->face_trace(l.face).node(flex.node[j]).lateral,
                                          station_force[j]);
                    work += 0.5 * (flex.last_force[j] + station_force[j]) * (flex.u[j] - flex.last_u[j]);
                  }
                flex.last_force[j] = station_force[j];
                flex.last_u[j] = flex.u[j];
              }
            if (forces_started_)
              {
                r.impulse_on_bar += 0.5 * (r.force + f.x) * dt;
                r.impulse_on_dem -= 0.5 * (r.force + f.x) * dt;
                r.work_bar_side += work;
              }
          }
        else
          {
            // The force enters the bar at the load points the wall moved with
            // in this step, so that the work on both sides is the same product.
            if (forces_started_)
              for (const auto &[lateral, weight] : points_[k])
                l.bar->add_face_force(l.face, lateral, weight * f.x);
            const double u = face_motion(*l.bar, l.face, points_[k]).first;
            if (forces_started_)
              {
                r.impulse_on_bar += 0.5 * (r.force + f.x) * dt;
                // The particles feel -f; velocity Verlet applies the trapezoid.
                r.impulse_on_dem -= 0.5 * (r.force + f.x) * dt;
                r.work_bar_side += 0.5 * (r.force + f.x) * (u - last_u_[k]);
              }
            last_u_[k] = u;
          }
        r.force = f.x;
        r.work_dem_side = model_.wall_work(l.wall) - last_dem_work_[k];
      }
    forces_started_ = true;
  }

  void BarSpecimenCoupling::step(double dt)
  {
    if (!forces_started_)
      {
        // Start the interface account at the current state. The bars' own
        // accelerations (from their last compute_forces) hold no interface
        // force, so the coupling starts with the specimen at rest and not
        // pressed against the faces; the DEM forces of this configuration
        // open the first step.
        push_faces();
        model_.compute_forces();
        for (std::size_t k = 0; k < links_.size(); ++k)
          last_dem_work_[k] = model_.wall_work(links_[k].wall);
        pull_forces(dt); // records, applies nothing before forces_started_
      }
    using clock = std::chrono::steady_clock;
    auto since = [](clock::time_point t0) { return std::chrono::duration<double>(clock::now() - t0).count(); };
    auto t0 = clock::now();
    model_.half_kick_and_drift(dt);
    timing_.dem += since(t0);
    t0 = clock::now();
    for (fem::Bar *bar : bars_)
      {
        bar->half_kick(dt);
        bar->drift(dt);
      }
    timing_.bars += since(t0);
    push_faces();
    t0 = clock::now();
    model_.compute_forces();
    timing_.dem += since(t0);
    pull_forces(dt);
    t0 = clock::now();
    for (fem::Bar *bar : bars_)
      {
        bar->compute_forces(bar->time());
        bar->half_kick(dt);
      }
    timing_.bars += since(t0);
    t0 = clock::now();
    model_.half_kick(dt);
    timing_.dem += since(t0);
    time_ += dt;
  }

  double BarSpecimenCoupling::bar_momentum(const fem::Bar &bar)
  {
    const auto &m = bar.lumped_mass();
    const auto &v = bar.velocity();
    double p = 0;
    for (unsigned i = 0; i < m.size(); ++i)
      if (bar.dof_component(i) == 0)
        p += m[i] * v[i];
    return p;
  }

  double BarSpecimenCoupling::dem_momentum(const dem::Model &model)
  {
    const auto &p = model.particles();
    double sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      sum += p.mass[i] * p.vx[i];
    return sum;
  }

  void BarSpecimenCoupling::save_state(core::BinaryWriter &out) const
  {
    out.vec(records_), out.vec(last_u_), out.vec(last_dem_work_), out.pod(time_), out.pod(forces_started_);
    for (const auto &points : points_)
      {
        std::vector<double> flat;
        for (const auto &[lateral, weight] : points)
          flat.push_back(lateral), flat.push_back(weight);
        out.vec(flat);
      }
    for (const FlexibleFace &f : flexible_) // the node order is the constructor's
      out.vec(f.u), out.vec(f.v), out.vec(f.last_u), out.vec(f.last_force);
  }

  void BarSpecimenCoupling::restore_state(core::BinaryReader &in)
  {
    in.vec_of_size(records_), in.vec_of_size(last_u_), in.vec_of_size(last_dem_work_);
    in.pod(time_), in.pod(forces_started_);
    for (auto &points : points_)
      {
        std::vector<double> flat;
        in.vec(flat);
        points.clear();
        for (std::size_t k = 0; k + 1 < flat.size(); k += 2)
          points.emplace_back(flat[k], flat[k + 1]);
      }
    for (FlexibleFace &f : flexible_)
      in.vec_of_size(f.u), in.vec_of_size(f.v), in.vec_of_size(f.last_u), in.vec_of_size(f.last_force);
  }
} // namespace kolsky::coupling
