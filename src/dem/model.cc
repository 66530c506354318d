// The orchestrator of the DEM parts: building, bonding, the step in its
// four calls, and the energy account's sums.
#include <kolsky/core/input_error.h>
#include <kolsky/core/interrupt.h>
#include <kolsky/dem/integration.h>
#include <kolsky/dem/model.h>

#include <algorithm>
#include <cmath>

namespace kolsky::dem
{
  ContactParameters ContactParameters::granite_table3()
  {
    ContactParameters p;
    p.intergranular = {"IG", 0.2e9, 1.5, 0.8, 0.2e9, 3.0, 38.6, 50e6, 0.0, 23e6, 0.0};
    p.transgranular = {
      {"quartz", 95e9, 1.0, 0.13, 95e9, 1.0, 7.5, 196e6, 42e6, 105e6, 22e6},
      {"alkali feldspar", 35e9, 1.8, 0.16, 35e9, 1.8, 9.2, 142e6, 28e6, 90e6, 18e6},
      {"biotite", 32e9, 2.0, 0.31, 32e9, 2.0, 17.3, 116e6, 22e6, 72e6, 14e6},
      {"others", 5.8e9, 4.0, 0.44, 5.8e9, 4.0, 23.7, 25e6, 0.0, 12e6, 0.0},
    };
    p.beta = 1.0;
    return p;
  }

  Model::Model(const ModelOptions &options, const ContactParameters &parameters)
    : opt_(options), params_(parameters)
  {
    if (!(opt_.thickness > 0))
      throw core::InputError("DEM model: thickness must be positive");
    if (opt_.threads == 0)
      opt_.threads = 1;
    update_coefficients();
  }

  void Model::set_contact_parameters(const ContactParameters &parameters)
  {
    params_ = parameters;
    update_coefficients();
  }

  void Model::update_coefficients()
  {
    if (params_.transgranular.empty() || params_.transgranular.size() > 254)
      throw core::InputError("DEM model: between 1 and 254 transgranular parameter sets are needed");
    coef_ = class_coefficients(params_);
  }

  std::size_t Model::add_particle(double x, double y, double radius, double density, std::uint8_t mineral,
                                  std::int32_t grain)
  {
    if (!(radius > 0) || !(density > 0))
      throw core::InputError("DEM model: particle radius and density must be positive");
    if (mineral >= params_.transgranular.size())
      throw core::InputError("DEM model: particle mineral id " + std::to_string(mineral) +
                             " has no transgranular parameter set");
    list_.invalidate();
    forces_valid_ = false;
    return p_.add(x, y, radius, density, opt_.thickness, mineral, grain);
  }

  void Model::fix_particle(std::size_t p, std::uint8_t mask, double vx, double vy, double omega)
  {
    const bool was_held = p_.fixity.at(p) != 0;
    p_.fixity[p]        = mask & fix_all;
    if (mask & fix_x)
      p_.vx[p] = vx;
    if (mask & fix_y)
      p_.vy[p] = vy;
    if (mask & fix_rotation)
      p_.omega[p] = omega;
    account_.update_held(p_, p, was_held);
  }

  void Model::set_threads(unsigned threads) { opt_.threads = std::max(1u, threads); }

  // ---------------------------------------------------------------- walls

  std::size_t Model::add_wall(const WallSpec &spec)
  {
    const std::size_t id = walls_.add(spec);
    list_.invalidate();
    forces_valid_ = false;
    return id;
  }

  void Model::set_wall_velocity(std::size_t id, Vec2 velocity) { walls_.set_velocity(id, velocity); }

  void Model::set_wall_state(std::size_t id, Vec2 offset, Vec2 velocity) { walls_.set_state(id, offset, velocity); }

  double Model::wall_moment(std::size_t id, Vec2 point) const { return walls_.moment(id, point); }

  std::size_t Model::wall_contact_count(std::size_t id) const { return walls_.contact_count(id); }

  // --------------------------------------------------------- neighbour list

  void Model::rebuild(double search_extra)
  {
    list_.rebuild(c_, p_, opt_.skin, search_extra);
    walls_.find_candidates(p_, list_.reach());
    ++rebuilds_;
  }

  // ---------------------------------------------------------------- bonding

  std::size_t Model::bond_touching_pairs(double gap_tolerance, const ContactParameters &parameters,
                                         std::uint64_t seed)
  {
    if (gap_tolerance < 0)
      throw core::InputError("DEM bonding: the gap tolerance must not be negative");
    set_contact_parameters(parameters);
    rebuild(gap_tolerance * 1.01);
    rng_.seed(seed);
    std::size_t made = 0;
    for (std::size_t c = 0; c < c_.size(); ++c)
      {
        if (c % 65536 == 0)
          core::throw_if_stop_requested("bonding the specimen");
        if (c_.state[c] & contact_bonded)
          continue;
        const std::uint32_t i = c_.i[c], j = c_.j[c];
        const double g = std::hypot(p_.x[j] - p_.x[i], p_.y[j] - p_.y[i]) - p_.radius[i] - p_.radius[j];
        if (g > gap_tolerance)
          continue;
        const std::uint8_t k = contact_class_of(p_, i, j);
        const ContactClassParameters &cp = params_.of_class(k);
        c_.klass[c]    = k;
        c_.state[c]    = contact_bonded;
        c_.gap_bond[c] = float(g);
        c_.tensile[c]  = float(positive_gaussian(rng_, cp.tensile_mean, cp.tensile_std));
        c_.cohesion[c] = float(positive_gaussian(rng_, cp.cohesion_mean, cp.cohesion_std));
        c_.fs_bond[c]  = 0;
        c_.m_bond[c]   = 0;
        ++made;
      }
    forces_valid_ = false;
    return made;
  }

  std::size_t Model::bond_count() const
  {
    return std::size_t(std::count_if(c_.state.begin(), c_.state.end(),
                                     [](std::uint8_t s) { return (s & contact_bonded) != 0; }));
  }

  // ------------------------------------------------------------ integration

  void Model::kick(double dt, bool drift)
  {
    const std::size_t n  = p_.size();
    const std::size_t nb = blocks_of(n);
    scratch_.assign(2 * nb, 0.0);
    block_loop()(n, [this, dt, drift](std::size_t b, std::size_t lo, std::size_t hi) {
      const KickSums s    = kick_block(p_, lo, hi, dt, opt_.local_damping, drift);
      scratch_[2 * b]     = s.damping_work;
      scratch_[2 * b + 1] = s.vmax2;
    });
    if (opt_.local_damping != 0.0)
      for (std::size_t b = 0; b < nb; ++b)
        account_.local_damping += scratch_[2 * b];
    if (drift)
      {
        double vmax2 = 0;
        for (std::size_t b = 0; b < nb; ++b)
          vmax2 = std::max(vmax2, scratch_[2 * b + 1]);
        finish_drift(dt, vmax2);
      }
  }

  void Model::add_force(std::size_t q, Vec2 force, double moment)
  {
    p_.fx.at(q) += force.x;
    p_.fy[q] += force.y;
    p_.moment[q] += moment;
  }

  void Model::half_kick(double dt) { kick(dt, false); }

  void Model::half_kick_and_drift(double dt) { kick(dt, true); }

  void Model::drift(double dt)
  {
    const std::size_t n = p_.size();
    scratch_.assign(blocks_of(n), 0.0);
    block_loop()(n, [this, dt](std::size_t b, std::size_t lo, std::size_t hi) { scratch_[b] = drift_block(p_, lo, hi, dt); });
    double vmax2 = 0;
    for (double s : scratch_)
      vmax2 = std::max(vmax2, s);
    finish_drift(dt, vmax2);
  }

  void Model::finish_drift(double dt, double vmax2)
  {
    if (!std::isfinite(vmax2))
      throw core::RunAborted("DEM: a particle velocity became infinite or NaN at t = " +
                             core::message_number(time_) + " s (time step too large or a blow-up)");
    list_.add_travel(std::sqrt(vmax2) * dt);
    walls_.advance_prescribed(dt);
    last_dt_ = dt;
    time_ += dt;
  }

  void Model::step(double dt)
  {
    if (!forces_valid_)
      compute_forces();
    half_kick_and_drift(dt);
    compute_forces();
    half_kick(dt);
    ++steps_;
  }

  // ------------------------------------------------------------------ forces

  void Model::compute_forces()
  {
    if (!list_.valid() || list_.needs_rebuild(walls_.max_travel()))
      rebuild();
    compute_contact_forces();
    gather();
    walls_.compute_forces(p_, last_dt_, opt_.thickness, opt_.viscous_damping, account_.slip,
                          account_.viscous_damping);
    account_.add_held_work(p_, last_dt_);
    cracks_.log_breaks(c_, p_, breaks_per_block_, coef_.data(), opt_.thickness, params_.beta, time_,
                       opt_.loading_axis, account_.broken);
    last_dt_      = 0; // a second compute_forces without a drift moves nothing
    forces_valid_ = true;
    if (!account_.started)
      reset_energy_account();
  }

  void Model::compute_contact_forces()
  {
    const std::size_t nc = c_.size();
    const std::size_t nb = blocks_of(nc);
    const ContactKernelSettings settings{last_dt_, opt_.thickness, params_.beta, 2 * opt_.viscous_damping,
                                         params_.bonded_contacts_slide ? 0.0 : 1.0};
    std::vector<ContactBlockSums> sums(nb);
    block_loop()(nc, [&](std::size_t b, std::size_t lo, std::size_t hi) {
      sums[b] = contact_forces(c_, p_, coef_.data(), settings, lo, hi);
    });
    breaks_per_block_.resize(nb);
    for (std::size_t b = 0; b < nb; ++b)
      {
        account_.slip += sums[b].slip;
        account_.viscous_damping += sums[b].viscous;
        breaks_per_block_[b] = sums[b].breaks;
      }
  }

  void Model::gather()
  {
    block_loop()(p_.size(), [this](std::size_t, std::size_t lo, std::size_t hi) { list_.gather(c_, p_, lo, hi); });
  }

  // ---------------------------------------------------------------- time step

  StepLimitInput Model::step_limit_input() const
  {
    return {p_, c_, coef_.data(), params_.classes(), walls_, opt_.thickness, params_.beta};
  }

  StepLimit Model::compute_limit()
  {
    if (!list_.valid())
      rebuild();
    return stable_step_limit(step_limit_input());
  }

  double Model::stable_time_step() { return opt_.safety * compute_limit().dt; }

  std::string Model::stable_time_step_limiter()
  {
    const StepLimit l = compute_limit();
    std::vector<std::string> names;
    for (std::size_t k = 0; k < params_.classes(); ++k)
      names.push_back(params_.of_class(k).name);
    return describe_step_limit(l, step_limit_input(), names);
  }

  void Model::check_time_step(double dt, const std::string &what)
  {
    const double stable = stable_time_step();
    if (!(dt > 0) || dt > stable)
      throw core::InputError("DEM: the " + what + " " + core::message_number(dt) + " s exceeds the stable step " +
                             core::message_number(stable) + " s (safety " + core::message_number(opt_.safety) + " x " +
                             stable_time_step_limiter() + ")");
  }

  // ---------------------------------------------------------------- energies

  void Model::reset_energy_account()
  {
    walls_.reset_work();
    const Energies e = energies();
    account_.restart(e.kinetic_translational + e.kinetic_rotational + e.strain_linear + e.strain_bond);
  }

  Energies Model::energies() const
  {
    Energies e;
    const BlockLoop loop = block_loop();
    kinetic_energy(p_, loop, e.kinetic_translational, e.kinetic_rotational);
    const std::size_t nc = c_.size();
    std::vector<ContactStrainEnergy> strain(blocks_of(nc));
    loop(nc, [&](std::size_t b, std::size_t lo, std::size_t hi) {
      strain[b] = contact_strain_energy(c_, p_, coef_.data(), opt_.thickness, params_.beta, lo, hi);
    });
    for (const ContactStrainEnergy &s : strain)
      {
        e.strain_linear += s.linear;
        e.strain_bond += s.bond;
      }
    walls_.add_strain_energy(p_, opt_.thickness, e.strain_linear);
    account_.report(e);
    for (std::size_t w = 0; w < walls_.size(); ++w)
      e.wall_work.push_back(walls_.work(w));
    return e;
  }

  void Model::write_cracks(io::ResultsFile &file, const std::string &group) const
  {
    cracks_.write(file, group, opt_.loading_axis);
  }

  std::size_t Model::bytes() const
  {
    return p_.bytes() + c_.bytes() + list_.bytes() + walls_.bytes() + account_.bytes() +
           scratch_.capacity() * 8 + breaks_per_block_.capacity() * 8 + cracks_.bytes();
  }
} // namespace kolsky::dem
