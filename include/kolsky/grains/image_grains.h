#pragma once

#include <kolsky/grains/grains.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace kolsky::grains
{
  /// Label of pixels no mineral claims.
  constexpr std::uint8_t unclassified = 255;

  /// Threshold windows per mineral on the channels of an image, read from a
  /// CSV file:
  ///
  ///     mineral, Si_lo, Si_hi, Mg_lo, Mg_hi, Fe_lo, Fe_hi
  ///     blank,   0,     25,    0,     10,    0,     5
  ///
  /// The header names each channel twice (`<channel>_lo`, `<channel>_hi`), in
  /// the order of the image's channels; '#' starts a comment. A pixel takes the
  /// first row whose windows all hold its values, both ends included. Rows may
  /// overlap (the first one wins there), and several rows may name the same
  /// mineral; what is refused, with the file and line, is a window with
  /// lo > hi or outside 0..255, and a row that earlier rows shadow entirely
  /// (it could never match: almost certainly a mistake in the table).
  struct MineralTable
  {
    struct Row
    {
      std::string mineral;
      std::vector<std::pair<int, int>> windows; ///< per channel, inclusive
      unsigned line = 0;
    };
    std::vector<std::string> channels;
    std::vector<Row> rows;
    std::vector<std::string> minerals; ///< distinct names, in order of first appearance
    std::string source;                ///< file name for messages

    /// InputError naming file:line on any problem.
    static MineralTable read(const std::string &path);
    static MineralTable parse(const std::string &text, const std::string &name);
    /// Mineral id (index in `minerals`) of a row.
    std::uint8_t mineral_of_row(std::size_t row) const;
  };

  /// Why the image file cannot be used, or "" when it decodes whole: not
  /// an image OpenCV decodes, a JPEG or PNG cut short, corrupt JPEG data.
  /// The decoders' own messages are caught (not printed) and quoted.
  std::string image_problem(const std::string &path);

  /// Reads a colour image (CV_8UC3, BGR), or several grey images of one size
  /// as the channels of one image (element maps). InputError naming the file
  /// when it cannot be read (as image_problem) or the sizes differ.
  cv::Mat read_image(const std::string &path);
  cv::Mat read_channels(const std::vector<std::string> &paths);

  /// Labels (CV_8U, mineral id or `unclassified`) by the table's first-match rule.
  cv::Mat classify_thresholds(const cv::Mat &image, const MineralTable &table);

  /// Labels by k-means in CIELAB (an 8-bit BGR image; k = number of minerals),
  /// seeded. Clusters are named by increasing mean lightness L*: the first
  /// mineral of the list gets the darkest cluster. `blur_pixels` > 0 smooths
  /// the image first (a median filter of that aperture, odd) so that texture
  /// inside grains does not split them between clusters.
  cv::Mat classify_kmeans(const cv::Mat &bgr, std::size_t minerals, std::uint64_t seed, int blur_pixels = 0,
                          int sample_stride = 4);

  struct CleaningParameters
  {
    int morphology_pixels = 3;   ///< opening then closing with a disc this wide; 0 = none
    int min_grain_pixels  = 30;  ///< smaller patches join their neighbours
  };
  /// Opening and closing per class, then patches of fewer than
  /// min_grain_pixels (of any class, and unclassified holes) are given the label
  /// of the nearest pixel of a larger patch.
  cv::Mat clean_labels(const cv::Mat &labels, const CleaningParameters &parameters);

  struct SegmentationParameters
  {
    /// A connected patch whose area over its convex hull's is below this is
    /// split by a distance-transform watershed; convex patches are one grain.
    double solidity_threshold = 0.92;
    /// Markers: maxima of the distance transform that stand this many pixels
    /// above the saddle to any higher maximum (h-maxima).
    double marker_depth_pixels = 2.0;
    int min_grain_pixels       = 30;
  };

  struct ImageGrain
  {
    std::uint8_t mineral = 0;
    std::size_t pixels  = 0;
    std::vector<cv::Point2d> polygon; ///< convex, in pixel coordinates (x right, y down)
  };

  struct ImageGrains
  {
    cv::Mat grain_labels; ///< CV_32S, grain id + 1, 0 = no grain
    cv::Mat mineral_labels;
    std::vector<ImageGrain> grains;
  };

  /// Splits each mineral phase into grains (connected components, watershed
  /// for non-convex ones) and gives each grain its convex polygon: the hull of
  /// its pixel centres, enlarged about its centroid to the grain's pixel area
  /// (the hull of centres misses half a pixel all round).
  ImageGrains segment_grains(const cv::Mat &labels, const SegmentationParameters &parameters);

  /// Image onto specimen: the image is centred on the specimen and scaled so
  /// that `image_width` (m) is its full width; y points up in the specimen and
  /// down in the image. A particle goes to the grain whose polygon holds its
  /// centre, else to the grain of the nearest grain pixel.
  GrainMap map_grains_to_particles(const Packing &packing, const ImageGrains &grains,
                                   const std::vector<std::string> &mineral_names, double image_width,
                                   std::size_t *particles_in_gaps = nullptr);

  /// The image width (m) that fits the whole specimen into the image with the
  /// image's shorter side spanning the specimen's corresponding extent.
  double fitting_image_width(const SpecimenShape &shape, int image_cols, int image_rows);

  /// PNG writers: mineral labels with a fixed palette, grains with seeded
  /// random colours (0 = black); particles of a packing drawn as filled discs.
  void write_mineral_png(const cv::Mat &labels, const std::string &path);
  void write_grain_png(const cv::Mat &grain_labels, const std::string &path);
  void write_specimen_png(const Packing &packing, const std::vector<std::uint32_t> &colour_index, bool random_colours,
                          int pixels, const std::string &path);

  /// InputError, naming `source`, for the first mineral of `used` that is not
  /// among `known` (the minerals that have material parameters).
  void require_mineral_parameters(const std::vector<std::string> &used, const std::vector<std::string> &known,
                                  const std::string &source);

  /// Pixel accuracy of labels against a reference under the best one-to-one
  /// relabelling of the label values (exhaustive over permutations, up to 8
  /// classes); pixels unclassified in labels count as wrong.
  double best_permutation_accuracy(const cv::Mat &labels, const cv::Mat &reference, std::size_t classes);
} // namespace kolsky::grains
