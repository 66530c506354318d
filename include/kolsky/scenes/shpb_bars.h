#pragma once

// The bars of the shpb scene behind what its run asks of a bar: an FE bar
// (fem::Bar: fem1d, fem2d, axisymmetric) or the paper's particle bar
// (dem::ParticleBar, doc/model.md 3.2). The incident bar is loaded at x = 0
// and faces the specimen at x = length; the transmitted bar faces it at
// x = 0 and has a non-reflecting end at x = length.

#include <kolsky/analysis/three_wave.h>
#include <kolsky/fem/bar.h>
#include <kolsky/io/summary.h>
#include <kolsky/scenes/bar_choice.h>

#include <memory>
#include <string>

namespace kolsky::scenes
{
  class ShpbBar
  {
  public:
    virtual ~ShpbBar() = default;
    /// m (a particle bar holds a whole number of columns)
    virtual double length() const = 0;
    /// Long-wave speed of a compressive wave, m/s.
    virtual double wave_speed() const = 0;
    /// The slowest long wave the bar carries (a particle bar's tensile one), m/s.
    virtual double slowest_wave_speed() const = 0;
    virtual double stable_time_step() const = 0;
    /// Above stable_time_step() is refused; the step may change between phases.
    virtual void set_time_step(double dt) = 0;
    virtual void initialize(double t) = 0;
    virtual void step() = 0;
    /// A gauge `x` from the bar's x = 0 end, `lateral` off its axis.
    virtual unsigned add_gauge(const std::string &name, double x, double lateral) = 0;
    /// Axial strain, tension positive.
    virtual double gauge_strain(unsigned gauge) const = 0;
    /// What the three-wave analysis takes the bar to be.
    virtual analysis::BarProperties wave_properties() const = 0;
    virtual std::size_t unknowns() const = 0;
    /// The cross-section convention in words, with the area.
    virtual std::string cross_section_description() const = 0;
    /// The bar's model, size and cross-section, under `key` ("bars.incident").
    virtual void report(io::Summary &summary, const std::string &key) const = 0;
    /// The bar's axial motion and stress as a VTU point cloud, its x = 0 end
    /// at global x0, at scene time t.
    virtual void write_snapshot(const std::string &path, double x0, double t) const = 0;
    /// The bar itself, for the coupling that joins it to the specimen; null
    /// when the bar is of the other kind.
    virtual fem::Bar *fe_bar() { return nullptr; }
    /// The bar's state for a checkpoint (fem::Bar, dem::ParticleBar save_state).
    virtual void save_state(core::BinaryWriter &out) const = 0;
    virtual void restore_state(core::BinaryReader &in) = 0;
    virtual dem::ParticleBar *particle_bar() { return nullptr; }
  };

  /// The incident bar (with the pulse at x = 0, which absorbs once the pulse
  /// is over) or the transmitted one (a dashpot at x = length), `thickness`
  /// the specimen's; a particle bar sweeps on `threads` threads.
  std::unique_ptr<ShpbBar> make_shpb_bar(BarChoice choice, bool incident, std::shared_ptr<const fem::Pulse> pulse,
                                         double thickness, unsigned threads);
} // namespace kolsky::scenes
