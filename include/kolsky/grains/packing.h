#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace kolsky::grains
{
  /// The outline a specimen is cut to. Discs are centred at the origin; a
  /// rectangle spans [-width/2, width/2] x [-height/2, height/2]; a flattened
  /// disc (Wang et al.'s flattened Brazilian disc) is the disc cut by two flats
  /// x = +-flat_x normal to the loading axis x.
  struct SpecimenShape
  {
    enum class Kind : std::uint8_t // the codes specimen files store
    {
      disc           = 0,
      rectangle      = 1,
      flattened_disc = 2
    };
    Kind kind = Kind::disc;
    double radius = 0.025; ///< m (disc, flattened disc)
    double width  = 0.05;  ///< m (rectangle)
    double height = 0.05;  ///< m (rectangle)
    double flat_x = 0.025; ///< m (flattened disc): distance of each flat from the centre, at most radius

    /// The flattened disc of loading angle 2 alpha: each flat subtends 2 alpha
    /// at the centre, so it lies at R cos(alpha) and is 2 R sin(alpha) wide.
    static SpecimenShape flattened(double radius, double loading_angle_deg);
    bool is_disc_like() const { return kind != Kind::rectangle; }

    double area() const;
    /// Whether a particle of radius r at p lies wholly inside.
    bool holds(const Eigen::Vector2d &p, double r) const;
    /// Half the extent of the bounding box.
    Eigen::Vector2d half_extent() const;
  };

  /// Radii drawn from a Gaussian truncated to [r_min, r_max] (rejection
  /// sampling: the Gaussian restricted to the window, not clipped onto it).
  struct RadiusDistribution
  {
    double r_min = 0.08e-3;        ///< m; doc/model.md 2.1
    double r_max = 0.08e-3 * 1.66; ///< m; doc/model.md 2.1
    /// m, of the untruncated Gaussian: the centre of [r_min, r_max]. (A mean
    /// of 0.085 mm with std 0.01 mm gives the paper's particle count, 62,600
    /// of its 68,693, but near-equal discs pack into hexagonal patches, and the
    /// area fraction drops to 0.815.)
    double mean  = 0.1064e-3;
    double std   = 0.02e-3;        ///< m, of the untruncated Gaussian
    /// Mean of r and of r^2 of the truncated law, by quadrature.
    double truncated_mean() const;
    double truncated_mean_square() const;
  };

  struct PackingParameters
  {
    SpecimenShape shape;
    RadiusDistribution radii;
    std::uint64_t seed = 1;
    /// Overlap (fraction of r_min) the construction tolerates with discs
    /// other than the two a new disc is placed against, for the relaxation to
    /// remove. 0 (default): strict tangency, nothing to relax. Measured on the
    /// 50 mm disc, 0.1 raises the inner density by only 0.005 and leaves
    /// overlaps of ~7 um that 200 sweeps do not remove (locally jammed).
    double placement_overlap = 0.0;
    /// Fill a pocket that the drawn radius does not fit with the largest disc
    /// in [r_min, drawn) that does (tangent to three discs), keeping the drawn
    /// radius for the next pocket. Raises the density; shifts the radius
    /// distribution somewhat towards r_min (reported by the statistics).
    bool pocket_filling = true;
    /// Lay a row of discs along the boundary of a disc specimen before the
    /// front grows out to it: a smooth rim for the loading contacts. For a
    /// flattened disc the row follows the arcs and the flats, so each flat is
    /// a straight row every disc of which touches the flat plane. (Not for
    /// rectangles: rows along straight walls would align the fabric with them.)
    bool boundary_layer = true;
    /// Where the front starts (m, specimen centre at the origin). The discs
    /// around the start are more ordered and better coordinated than the rest
    /// (measured on the 50 mm disc: |psi6| 0.64 and 4.88 neighbours in a 4 mm
    /// box, against 0.51-0.57 and 4.6-4.7 elsewhere), which makes that spot
    /// stiffer; a start away from the loading axis keeps it out of the
    /// specimen's most stressed part. The front then grows over the whole
    /// shape from there.
    Eigen::Vector2d front_origin = Eigen::Vector2d::Zero();
    /// Overlap-removal sweeps after the constructive stage (upper bound).
    unsigned relaxation_sweeps = 200;
    /// Sweeps stop early once the largest overlap is below this fraction of r_min.
    double overlap_tolerance = 1e-6;
  };

  /// Plain particle data: the centres and radii of rigid discs in the plane.
  struct Packing
  {
    SpecimenShape shape;
    std::vector<Eigen::Vector2d> centres; ///< m
    std::vector<double> radii;            ///< m
    std::size_t size() const { return radii.size(); }
    unsigned relaxation_sweeps = 0; ///< sweeps the relaxation used
  };

  /// A dense packing by a closed-form advancing front (Feng, Han & Owen
  /// 2003): three mutually tangent discs start a front that grows outwards
  /// from the front origin (the centre by default), always at the front disc nearest the centre, paired at
  /// random with its successor or predecessor (no handedness); each new disc
  /// is tangent to the pair, and where it would overlap a front disc the
  /// front is closed over the discs between. A pocket too small for the drawn
  /// radius takes the largest disc in [r_min, drawn) that fits. A disc
  /// specimen (plain or flattened) first gets a rim row touching its wall; at
  /// the wall the front continues along it. Then a pass fills remaining
  /// pockets (tangent to two discs, or a disc and the wall), and Gauss-Seidel
  /// sweeps of pairwise overlap removal relax whatever overlap is left. Same
  /// parameters and seed, same packing. Measured, 50 mm disc, defaults, seeds
  /// 1-4: 46,050 to 46,200 particles, area fraction 0.8205-0.8207 (0.824
  /// inside r = 20 mm), Z = 4.1, fabric anisotropy below 0.01, about 1 s. With
  /// the law centred on R_min (mean 0.08 mm, std 0.008 mm; the main job's):
  /// 68,225 particles at area fraction 0.816.
  Packing build_packing(const PackingParameters &parameters);

  /// Pairs (i < j) whose surface gap is at most `gap` (m); negative gap = overlap.
  std::vector<std::pair<std::uint32_t, std::uint32_t>>
  find_contacts(const Packing &packing, double gap);

  struct PackingStatistics
  {
    std::size_t particles = 0;
    double area_fraction = 0;        ///< particle area / shape area
    double coordination_number = 0;  ///< 2 contacts / particles, contacts within the gap
    double fabric_anisotropy = 0;    ///< 2 (l1 - l2) / (l1 + l2) of sum n n over contacts
    double fabric_major_angle_deg = 0;
    double max_overlap = 0;          ///< m, largest residual overlap (0 if none)
    double max_overlap_force = 0;    ///< N, k_n * overlap with k_n = 2 rbar t E / (R1 + R2)
    std::size_t contacts = 0;
  };

  /// `gap` decides what counts as a contact (the bonding gap tolerance);
  /// `modulus` (Pa) and `thickness` (m) turn the largest overlap into the force of
  /// the linear contact law of doc/model.md 2.3.
  PackingStatistics packing_statistics(const Packing &packing, double gap, double modulus,
                                       double thickness);
} // namespace kolsky::grains
