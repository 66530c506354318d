#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace kolsky::analysis
{
  /// One broken bond, as the crack-pattern measures need it: when, where
  /// (disc centre at the origin, loading axis along x) and in which mode.
  struct CrackPoint
  {
    double time; // s
    double x, y; // m
    bool shear;  // else tension
  };

  /// Where a diametrally loaded disc cracks. A line-loaded disc is crushed
  /// under its loading points whatever else it does, so the measures of axial
  /// splitting leave out the contact zones: the parts of the disc within
  /// `contact_depth` of a loaded face.
  struct SplittingGeometry
  {
    double radius;          ///< disc radius R, m
    double face_x;          ///< the loaded faces sit at x = +-face_x (R, or R cos(alpha) when flattened), m
    double contact_depth;   ///< depth of each contact zone measured from its face, m
    double band_half_width; ///< the axial band is |y| < band_half_width, m
  };

  struct SplittingPattern
  {
    std::size_t tension_count = 0;         ///< tensile cracks
    std::size_t contact_zone_count = 0;    ///< cracks (any mode) inside the contact zones
    std::size_t central_tension_count = 0; ///< tensile cracks within R/2 of the centre
    /// Share of the tensile cracks outside the contact zones that lie in the
    /// axial band, and the band's share of the disc area between the zones:
    /// the share a pattern with no preference for the axis would give.
    double axial_band_tension_share = 0, axial_band_area_share = 0;
    /// The splitting crack's start: the earliest tensile crack outside the
    /// contact zones (found = false when there is none).
    bool initiation_found = false;
    double initiation_time = 0, initiation_x = 0, initiation_y = 0;
    /// Median |x| of the earliest tenth (at least five) of the tensile cracks
    /// outside the contact zones: near 0 when splitting starts at the centre,
    /// near face_x - contact_depth when it grows in from a contact zone.
    double early_median_abs_x = 0;
    std::size_t early_count = 0;
    /// The direction the tensile cracks outside the contact zones line up
    /// in: the major principal axis of their positions' covariance, as an
    /// angle from the loading axis in [0, 90] degrees, and the elongation
    /// sqrt(lambda_max / lambda_min) along it (1: no direction). A crack
    /// along the loading axis gives a small angle and an elongation above 1;
    /// the same region cracked evenly gives `uniform_axis_*`, which for
    /// deep contact zones point across the axis (90 degrees).
    double axis_angle = 0, axis_elongation = 0;
    double uniform_axis_angle = 0, uniform_axis_elongation = 0;
  };

  /// Principal axes of points: {angle of the major axis from x in [0, 90]
  /// degrees, sqrt(lambda_max / lambda_min)} of their covariance; {NaN, NaN}
  /// for fewer than three points, elongation infinity for points on a line.
  std::pair<double, double> principal_axis(const std::vector<double> &x, const std::vector<double> &y);

  /// The median of `value` over the earliest tenth (at least five) of the
  /// entries in `time` order (ties keep their order), and how many that is;
  /// {NaN, 0} when there are none. Where fracture starts, as a number.
  std::pair<double, std::size_t> median_of_earliest(const std::vector<double> &time, const std::vector<double> &value);

  SplittingPattern measure_splitting(const std::vector<CrackPoint> &cracks, const SplittingGeometry &geometry);

  /// The macro crack: the broken bonds that separate the two largest
  /// fragments at the end, i.e. the crack the disc split along. Stray cracks
  /// that never joined it (under the faces, in a grain that held) are not on
  /// it, so its earliest cracks say where the splitting crack nucleated.
  struct MacroCrack
  {
    bool found = false;      ///< a split into two fragments, each at least min_share of the disc
    std::size_t count = 0;   ///< broken bonds on it
    double tension_share = 0;
    double first_time = 0, first_x = 0, first_y = 0;
    /// Median |x| of its earliest tenth (at least five): where it nucleated.
    double nucleation_median_abs_x = 0;
    std::size_t nucleation_count = 0;
    /// Median distance of its cracks from the loading axis (y = 0): small
    /// for a split along the axis, 0.40 R for cracks spread evenly over a disc.
    double median_abs_y = 0;
    std::vector<std::size_t> members; ///< indices of its cracks in the list measured
    std::string why_not;
  };

  /// cracks[k] broke the bond between particles first_particle[k] and
  /// second_particle[k]; intact_bonds are the bonds left at the end, and
  /// fragment_of and fragment_volume what find_fragments made of them
  /// (fragments by decreasing size). The split counts when the second
  /// fragment holds at least min_share of the total volume.
  ///
  /// A crack is on the macro crack when its particles lie in different
  /// fragments and, counting hops over the original bonds (intact and
  /// broken), one end's hops from the largest fragment and the other end's
  /// from the second add up to at most `band`: 0 for a bond broken straight
  /// between the halves, 1 for a bond between a half and a particle that
  /// broke loose between them (a split at the particle scale is often a band
  /// of such particles, not one line).
  MacroCrack measure_macro_crack(const std::vector<CrackPoint> &cracks, const std::vector<std::uint32_t> &first_particle,
                                 const std::vector<std::uint32_t> &second_particle,
                                 const std::vector<std::pair<std::uint32_t, std::uint32_t>> &intact_bonds,
                                 const std::vector<std::uint32_t> &fragment_of,
                                 const std::vector<double> &fragment_volume, unsigned band = 1,
                                 double min_share = 0.1);

  /// Area of the part of a disc of radius R with |y| < h and |x| < a (R, h, a
  /// in m; result in m^2).
  double disc_strip_area(double radius, double half_width, double half_length);
} // namespace kolsky::analysis
