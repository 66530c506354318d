#include <kolsky/core/input_error.h>
#include <kolsky/fem/striker.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace kolsky::fem
{
  StrikerImpact::StrikerImpact(Bar &striker, Bar &target, double v0, double stiffness)
    : striker_(striker), target_(target)
  {
    k_ = stiffness > 0.0 ? stiffness
                         : target.settings().youngs_modulus * target.area() / target.cell_size()[0];
    dealii::Vector<double> &v = striker_.velocity();
    for (unsigned i = 0; i < v.size(); ++i)
      if (striker_.dof_component(i) == 0 && !striker_.dof_constrained(i))
        v[i] = v0;
  }

  double StrikerImpact::critical_time_step() const
  {
    // the contact block k g gᵀ has the single eigenvalue k gᵀ M⁻¹ g
    double lc = 0.0;
    for (unsigned k = 0; k < striker_.face_n_nodes(1); ++k)
    {
      const double w = striker_.face_node_area(1, k) / striker_.area();
      lc += w * w / striker_.face_node_mass(1, k);
    }
    for (unsigned k = 0; k < target_.face_n_nodes(0); ++k)
    {
      const double w = target_.face_node_area(0, k) / target_.area();
      lc += w * w / target_.face_node_mass(0, k);
    }
    const double lambda =
      std::max(striker_.largest_eigenvalue(), target_.largest_eigenvalue()) + k_ * lc;
    return 2.0 / std::sqrt(lambda);
  }

  void StrikerImpact::set_time_step(double dt)
  {
    const double safety = std::min(striker_.settings().safety_factor, target_.settings().safety_factor);
    const double stable = safety * critical_time_step();
    if (!(dt > 0.0) || dt > stable)
    {
      std::ostringstream o;
      o.precision(6);
      o << "striker contact between bar '" << striker_.name() << "' and bar '" << target_.name()
        << "' (stiffness " << k_ << " N/m): the requested time step " << dt
        << " s is above its stable step " << stable << " s";
      throw core::InputError(o.str());
    }
    striker_.set_time_step(dt);
    target_.set_time_step(dt);
    dt_ = dt;
  }

  double StrikerImpact::overlap() const
  {
    return striker_.face_mean_displacement(1) - target_.face_mean_displacement(0);
  }

  void StrikerImpact::initialize(double t)
  {
    force_ = k_ * std::max(0.0, overlap());
    striker_.add_face_uniform_force(1, -force_);
    target_.add_face_uniform_force(0, force_);
    striker_.initialize(t);
    target_.initialize(t);
  }

  void StrikerImpact::step()
  {
    striker_.half_kick(dt_);
    target_.half_kick(dt_);
    striker_.drift(dt_);
    target_.drift(dt_);
    force_ = k_ * std::max(0.0, overlap());
    striker_.add_face_uniform_force(1, -force_);
    target_.add_face_uniform_force(0, force_);
    striker_.compute_forces(striker_.time());
    target_.compute_forces(target_.time());
    striker_.half_kick(dt_);
    target_.half_kick(dt_);
  }
} // namespace kolsky::fem
