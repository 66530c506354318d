#include <kolsky/core/binary_record.h>
#include <kolsky/dem/particle_bar.h>
#include <kolsky/io/vtu.h>
#include <kolsky/scenes/shpb_bars.h>

#include <sstream>

namespace kolsky::scenes
{
  namespace
  {
    class FeShpbBar : public ShpbBar
    {
    public:
      FeShpbBar(const fem::BarSettings &settings, std::shared_ptr<const fem::Pulse> pulse)
        : bar_(settings)
      {
        if (pulse)
          bar_.set_pulse(0, std::move(pulse));
      }
      double length() const override { return bar_.settings().length; }
      double wave_speed() const override { return bar_.c0(); }
      double slowest_wave_speed() const override { return bar_.c0(); }
      double stable_time_step() const override { return bar_.stable_time_step(); }
      void set_time_step(double dt) override { bar_.set_time_step(dt); }
      void initialize(double t) override { bar_.initialize(t); }
      void step() override { bar_.step(); }
      unsigned add_gauge(const std::string &name, double x, double lateral) override
      {
        return bar_.add_gauge(name, x, lateral);
      }
      double gauge_strain(unsigned g) const override { return bar_.gauge_strain(g); }
      analysis::BarProperties wave_properties() const override
      {
        return {bar_.settings().youngs_modulus, bar_.settings().density, bar_.area()};
      }
      std::size_t unknowns() const override { return bar_.n_dofs(); }
      std::string cross_section_description() const override { return bar_.cross_section_description(); }
      void report(io::Summary &S, const std::string &key) const override
      {
        S.set(key + ".model", fem::to_string(bar_.settings().model));
        S.set(key + ".dofs", std::size_t(bar_.n_dofs()));
      }
      void write_snapshot(const std::string &path, double x0, double t) const override;
      fem::Bar *fe_bar() override { return &bar_; }
      void save_state(core::BinaryWriter &out) const override { bar_.save_state(out); }
      void restore_state(core::BinaryReader &in) override { bar_.restore_state(in); }

    private:
      fem::Bar bar_;
    };

    void FeShpbBar::write_snapshot(const std::string &path, double x0, double t) const
    {
      io::write_vtu(path, bar_.field_cloud(x0), t);
    }

    class ParticleShpbBar : public ShpbBar
    {
    public:
      ParticleShpbBar(const dem::ParticleBarSettings &settings, double gauge_radius,
                      const std::shared_ptr<const fem::Pulse> &pulse)
        : bar_(settings)
        , gauge_radius_(gauge_radius)
      {
        if (pulse)
          bar_.set_pulse([pulse](double t0, double t1) { return pulse->average(t0, t1); }, pulse->end_time());
      }
      double length() const override { return bar_.length(); }
      double wave_speed() const override { return bar_.lattice().axial_wave_speed(true); }
      double slowest_wave_speed() const override { return bar_.lattice().axial_wave_speed(false); }
      double stable_time_step() const override { return bar_.stable_time_step(); }
      void set_time_step(double dt) override { bar_.set_time_step(dt); }
      void initialize(double t) override { bar_.initialize(t); }
      void step() override { bar_.step(); }
      unsigned add_gauge(const std::string &name, double x, double lateral) override
      {
        return bar_.add_gauge(name, x, lateral, gauge_radius_);
      }
      double gauge_strain(unsigned g) const override { return bar_.gauge_strain(g); }
      analysis::BarProperties wave_properties() const override
      {
        const double t = bar_.settings().thickness;
        analysis::BarProperties p{bar_.lattice().youngs_modulus(true, t), bar_.bulk_density(), bar_.area()};
        const double tension = bar_.lattice().youngs_modulus(false, t);
        if (tension != p.youngs_modulus)
          p.tensile_youngs_modulus = tension;
        return p;
      }
      std::size_t unknowns() const override { return 3 * bar_.particle_count(); }
      std::string cross_section_description() const override
      {
        std::ostringstream o;
        o.precision(6);
        o << "strip (A = d t = " << bar_.area() << " m^2) of " << bar_.rows() << " rows of disks";
        return o.str();
      }
      void report(io::Summary &S, const std::string &key) const override;
      void write_snapshot(const std::string &path, double x0, double t) const override;
      dem::ParticleBar *particle_bar() override { return &bar_; }
      void save_state(core::BinaryWriter &out) const override { bar_.save_state(out); }
      void restore_state(core::BinaryReader &in) override { bar_.restore_state(in); }

    private:
      dem::ParticleBar bar_;
      double gauge_radius_;
    };

    void ParticleShpbBar::report(io::Summary &S, const std::string &key) const
    {
      const double t = bar_.settings().thickness;
      S.set(key + ".model", "particles");
      S.set(key + ".dofs", unknowns());
      S.set(key + ".particles", bar_.particle_count());
      S.set(key + ".particle_radius_m", bar_.radius());
      S.set(key + ".rows", int(bar_.rows()));
      S.set(key + ".columns", int(bar_.columns()));
      S.set(key + ".length_m", bar_.length());
      if (!bar_.layout().note.empty())
        S.set(key + ".layout_note", bar_.layout().note);
      S.set(key + ".gauge_radius_m", gauge_radius_);
      S.set(key + ".c_compression_m_per_s", bar_.lattice().axial_wave_speed(true));
      S.set(key + ".c_tension_m_per_s", bar_.lattice().axial_wave_speed(false));
      S.set(key + ".youngs_modulus_compression_Pa", bar_.lattice().youngs_modulus(true, t));
      S.set(key + ".youngs_modulus_tension_Pa", bar_.lattice().youngs_modulus(false, t));
      S.set(key + ".memory_bytes", bar_.bytes());
      S.set(key + ".steps", std::size_t(bar_.step_count()));
      S.set(key + ".particle_steps", std::size_t(bar_.particle_steps()));
    }

    void ParticleShpbBar::write_snapshot(const std::string &path, double x0, double t) const
    {
      io::write_vtu(path, bar_.field_cloud(x0), t);
    }
  } // namespace

  std::unique_ptr<ShpbBar> make_shpb_bar(BarChoice choice, bool incident, std::shared_ptr<const fem::Pulse> pulse,
                                         double thickness, unsigned threads)
  {
    if (!incident)
      pulse.reset();
    if (!choice.particles)
      {
        fem::BarSettings &s = choice.fe;
        s.thickness = thickness;
        s.end_condition[0] = fem::EndCondition::free; // incident: the pulse, then a dashpot
        s.end_condition[1] = incident ? fem::EndCondition::free : fem::EndCondition::dashpot;
        if (incident)
          s.loaded_end_absorbs_after_pulse = true;
        return std::make_unique<FeShpbBar>(s, std::move(pulse));
      }
    dem::ParticleBarSettings &s = choice.particle;
    s.thickness = thickness;
    s.far_end_dashpot = !incident;
    s.loaded_end_absorbs_after_pulse = incident;
    s.threads = threads;
    return std::make_unique<ParticleShpbBar>(s, choice.gauge_radius, pulse);
  }
} // namespace kolsky::scenes
