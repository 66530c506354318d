#pragma once

// The crack log: one record for every bond that breaks (a micro-crack),
// with where, when, how and the energy it released. doc/model.md 2.4.

#include <kolsky/dem/contacts.h>
#include <kolsky/dem/particles.h>

#include <cstdint>
#include <string>
#include <vector>

namespace kolsky::io
{
  class ResultsFile;
}

namespace kolsky::dem
{
  /// One bond failure (a micro-crack).
  struct CrackRecord
  {
    double time;        ///< [s]
    double x, y;        ///< contact point [m]
    double angle;       ///< orientation of the crack line (perpendicular to the
                        ///< bond axis) from the loading axis, in [0, 180) [deg]
    bool transgranular; ///< TG (else IG)
    bool shear;         ///< shear mode (else tension)
    double width;       ///< bond width 2 rbar [m]
    double radius;      ///< rbar, the radius of the damage measure [m]
    double energy;      ///< strain energy the bond held when it broke [J]
    std::uint32_t i, j; ///< the particles
  };

  /// Angle in [0, 180) degrees of the crack line of a bond with unit normal
  /// (nx, ny) (the line runs along the tangent (-ny, nx)) from the axis at
  /// `axis` radians.
  double crack_angle(double nx, double ny, double axis);

  class CrackLog
  {
  public:
    /// Logs the bonds marked contact_broke_now at `time` and clears their
    /// marks and their bond force and moment. `breaks_per_block` holds the
    /// number of breaks in each block of contacts (blocks without any are
    /// skipped). Adds the strain energy each bond released to
    /// `broken_energy` [J].
    void log_breaks(Contacts &contacts, const Particles &p, const std::vector<double> &breaks_per_block,
                    const ClassCoefficients *coefficients, double thickness, double beta, double time,
                    double loading_axis_deg, double &broken_energy);
    const std::vector<CrackRecord> &records() const { return records_; }
    /// Writes the log into `group` of run.h5 (one dataset a field, with units).
    void write(io::ResultsFile &file, const std::string &group, double loading_axis_deg) const;
    std::size_t bytes() const { return records_.capacity() * sizeof(CrackRecord); }

  private:
    CrackRecord record_of(const Contacts &contacts, const Particles &p, std::size_t c,
                          const BondProperties &bond, double time, double axis) const;

    std::vector<CrackRecord> records_;

    friend class Model; // checkpoints
  };
} // namespace kolsky::dem
