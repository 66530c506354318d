#include <kolsky/core/input_error.h>
#include <kolsky/grains/image_grains.h>
#include <kolsky/grains/random.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

using namespace kolsky::grains;
using kolsky::core::InputError;

namespace
{
  const std::string data = KOLSKY_TEST_DATA_DIR;

  std::string slurp(const std::string &path)
  {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  /// GeoMAC's 03_criteria.csv (phases as columns, "(lo, hi)" cells, one row per
  /// element map) rewritten as our table (one row per phase, in column order).
  std::string geomac_table(std::vector<std::string> &channels)
  {
    std::stringstream in(slurp(data + "/geomac/03_criteria.csv"));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> phases;
    {
      std::stringstream h(line);
      std::string cell;
      std::getline(h, cell, ',');
      while (std::getline(h, cell, ','))
        phases.push_back(cell);
    }
    std::vector<std::vector<std::pair<int, int>>> windows(phases.size());
    const std::regex pair_re("\\((\\d+), *(\\d+)\\)");
    while (std::getline(in, line))
      {
        if (line.empty())
          continue;
        const std::string name = line.substr(0, line.find(','));
        channels.push_back(name.substr(name.find('-') + 1));
        std::size_t k = 0;
        for (auto it = std::sregex_iterator(line.begin(), line.end(), pair_re); it != std::sregex_iterator(); ++it, ++k)
          windows.at(k).emplace_back(std::stoi((*it)[1]), std::stoi((*it)[2]));
      }
    std::string t = "mineral";
    for (const auto &c : channels)
      t += "," + c + "_lo," + c + "_hi";
    t += "\n";
    for (std::size_t p = 0; p < phases.size(); ++p)
      {
        t += phases[p];
        for (const auto &w : windows[p])
          t += "," + std::to_string(w.first) + "," + std::to_string(w.second);
        t += "\n";
      }
    return t;
  }

  template <typename F>
  std::string error_of(F &&f)
  {
    try
      {
        f();
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

// GeoMAC oracle: its windows on its three element maps give its published counts.
TEST(ImageGrains, GeoMacThresholdOracle)
{
  std::vector<std::string> channels;
  const MineralTable table = MineralTable::parse(geomac_table(channels), "03_criteria.csv");
  ASSERT_EQ(channels, (std::vector<std::string>{"Si", "Mg", "Fe"}));
  const cv::Mat image =
    read_channels({data + "/geomac/1-Si.jpg", data + "/geomac/2-Mg.jpg", data + "/geomac/4-Fe.jpg"});
  ASSERT_EQ(image.total(), 768000u);
  ASSERT_EQ(image.channels(), 3);
  const cv::Mat labels = classify_thresholds(image, table);

  std::map<std::string, long> expected;
  std::stringstream res(slurp(data + "/geomac/07_result.csv"));
  std::string line;
  std::getline(res, line);
  while (std::getline(res, line))
    if (!line.empty())
      {
        const auto a = line.find(','), b = line.find(',', a + 1);
        expected[line.substr(0, a)] = std::stol(line.substr(a + 1, b - a - 1));
      }
  ASSERT_EQ(expected.size(), 7u);
  long total = 0;
  for (std::size_t m = 0; m < table.minerals.size(); ++m)
    {
      const long n = cv::countNonZero(labels == int(m));
      std::cout << "geomac." << table.minerals[m] << " = " << n << " px (published " << expected[table.minerals[m]] << ")\n";
      EXPECT_EQ(n, expected.at(table.minerals[m])) << table.minerals[m];
      total += n;
    }
  EXPECT_EQ(long(cv::countNonZero(labels == int(unclassified))), expected.at("unclassified"));
  EXPECT_EQ(total + expected.at("unclassified"), 768000);
}

// Clustering against a hand-made mask. The floor is the majority-class rate
// (labelling every pixel with the most frequent class, 0.320 here): a
// classifier that does not beat it has learnt nothing from the colours.
TEST(ImageGrains, BardelliClusteringAccuracy)
{
  const cv::Mat mask = cv::imread(data + "/bardelli/image039_mask.ome.tiff", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(mask.empty()) << "OpenCV could not read the OME-TIFF mask";
  ASSERT_EQ(mask.type(), CV_8U);
  const cv::Mat photo = read_image(data + "/bardelli/image039_paralelos.jpg");
  ASSERT_EQ(photo.size(), mask.size());
  std::vector<double> count(4, 0.0);
  for (auto it = mask.begin<std::uint8_t>(); it != mask.end<std::uint8_t>(); ++it)
    {
      ASSERT_LT(*it, 4) << "image039 has classes 0..3";
      count[*it] += 1;
    }
  const double floor = *std::max_element(count.begin(), count.end()) / double(mask.total());
  const cv::Mat raw     = classify_kmeans(photo, 4, 11, 5, 4);
  const cv::Mat cleaned = clean_labels(raw, CleaningParameters{5, 200});
  const double acc_raw = best_permutation_accuracy(raw, mask, 4);
  const double acc     = best_permutation_accuracy(cleaned, mask, 4);
  std::cout << "bardelli.majority_class_rate = " << floor << "\n"
            << "bardelli.kmeans_accuracy_raw = " << acc_raw << "\n"
            << "bardelli.kmeans_accuracy_cleaned = " << acc << "\n";
  EXPECT_GT(acc, floor);
}

// Known convex polygons rendered in three colours, some same-colour pairs
// touching along an edge: the pipeline recovers each one.
TEST(ImageGrains, PolygonRoundTrip)
{
  const int W = 720, H = 480;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Scalar colours[3] = {{200, 40, 40}, {40, 200, 40}, {40, 40, 200}};
  struct Known
  {
    std::vector<cv::Point> poly;
    double area;
    cv::Point2d centroid;
  };
  std::vector<Known> known;
  SplitMix rng(5);
  auto add = [&](const std::vector<cv::Point> &poly, int colour) {
    cv::fillConvexPoly(img, poly, colours[colour], cv::LINE_8);
    // The area the rasteriser gives (pixel count of this polygon alone) is
    // what an exact pipeline would return.
    cv::Mat alone = cv::Mat::zeros(H, W, CV_8U);
    cv::fillConvexPoly(alone, poly, 255, cv::LINE_8);
    const cv::Moments m = cv::moments(alone, true);
    known.push_back({poly, m.m00, {m.m10 / m.m00, m.m01 / m.m00}});
  };
  // Isolated random convex polygons (vertices on a circle in angle order).
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 5; ++i)
      {
        if (j == 2 && i >= 3)
          continue;
        const cv::Point2d c(70 + 140 * i, 70 + 150 * j);
        const int nv = 5 + int(rng.uniform() * 4);
        const double R = 35 + 20 * rng.uniform();
        std::vector<double> ang;
        for (int k = 0; k < nv; ++k)
          ang.push_back(2 * M_PI * (k + 0.6 * rng.uniform()) / nv);
        std::vector<cv::Point> poly;
        for (const double a : ang)
          poly.emplace_back(int(std::lround(c.x + R * std::cos(a))), int(std::lround(c.y + R * std::sin(a))));
        add(poly, (i + j) % 3);
      }
  // Two same-colour hexagons sharing a vertical edge, and a square touching a
  // triangle of the same colour along part of an edge.
  auto hexagon = [](cv::Point2d c, double r) {
    std::vector<cv::Point> p;
    for (int k = 0; k < 6; ++k)
      p.emplace_back(int(std::lround(c.x + r * std::cos(M_PI / 6 + k * M_PI / 3))),
                     int(std::lround(c.y + r * std::sin(M_PI / 6 + k * M_PI / 3))));
    return p;
  };
  const double r = 40, flat = r * std::cos(M_PI / 6);
  add(hexagon({460, 390}, r), 1);
  add(hexagon({460 + 2 * flat, 390}, r), 1);
  add({{600, 360}, {660, 360}, {660, 420}, {600, 420}}, 2);
  add({{661, 380}, {710, 330}, {710, 470}}, 2);

  const std::string table_text = "mineral,B_lo,B_hi,G_lo,G_hi,R_lo,R_hi\n"
                                 "blue,150,255,0,100,0,100\n"
                                 "green,0,100,150,255,0,100\n"
                                 "red,0,100,0,100,150,255\n";
  const MineralTable table = MineralTable::parse(table_text, "round-trip table");
  const cv::Mat labels     = clean_labels(classify_thresholds(img, table), CleaningParameters{3, 30});
  const ImageGrains grains = segment_grains(labels, SegmentationParameters{});
  ASSERT_EQ(grains.grains.size(), known.size());
  for (const auto &k : known)
    {
      // The recovered grain nearest in centroid.
      double best = 1e300;
      const ImageGrain *g = nullptr;
      for (const auto &cand : grains.grains)
        {
          std::vector<cv::Point2f> pf(cand.polygon.begin(), cand.polygon.end());
          const cv::Moments m = cv::moments(pf);
          const double d = std::hypot(m.m10 / m.m00 - k.centroid.x, m.m01 / m.m00 - k.centroid.y);
          if (d < best)
            best = d, g = &cand;
        }
      std::vector<cv::Point2f> pf(g->polygon.begin(), g->polygon.end());
      const double area = cv::contourArea(pf);
      EXPECT_LT(best, 3.0);
      EXPECT_NEAR(area, k.area, 0.02 * k.area) << "polygon at " << k.centroid;
    }
  std::cout << "round_trip.grains = " << grains.grains.size() << " of " << known.size() << "\n";

  // Onto a disc specimen: particles on a lattice take the grain under them.
  Packing p;
  p.shape.kind   = SpecimenShape::Kind::rectangle;
  p.shape.width  = 0.072;
  p.shape.height = 0.048;
  for (double y = -0.0235; y < 0.024; y += 0.001)
    for (double x = -0.0355; x < 0.036; x += 0.001)
      p.centres.emplace_back(x, y), p.radii.push_back(0.0004);
  std::size_t gaps = 0;
  const GrainMap map = map_grains_to_particles(p, grains, table.minerals, 0.072, &gaps);
  EXPECT_EQ(map.particle_grain.size(), p.size());
  EXPECT_EQ(map.grains(), known.size());
  // Background particles (black, unclassified) are the gaps.
  EXPECT_GT(gaps, 0u);
}

TEST(ImageGrains, BadInput)
{
  auto one_line = [](const std::string &m) { return !m.empty() && m.find('\n') == std::string::npos; };
  std::string m = error_of([] { read_image("/nonexistent/thin-section.png"); });
  EXPECT_TRUE(one_line(m) && m.find("/nonexistent/thin-section.png") != std::string::npos) << m;
  m = error_of([] { read_image(data + "/geomac/LICENSE"); });
  EXPECT_TRUE(one_line(m) && m.find("cannot read the image") != std::string::npos) << m;
  m = error_of([] { read_channels({data + "/geomac/1-Si.jpg", data + "/bardelli/image039_paralelos.jpg"}); });
  EXPECT_TRUE(one_line(m) && m.find("differs") != std::string::npos) << m;

  m = error_of([] { MineralTable::parse("mineral,R_lo,R_hi\nquartz,30,20\n", "t.csv"); });
  EXPECT_TRUE(one_line(m) && m.find("t.csv:2") != std::string::npos && m.find("empty") != std::string::npos) << m;
  m = error_of([] { MineralTable::parse("mineral,R_lo,R_hi\nquartz,0,300\n", "t.csv"); });
  EXPECT_TRUE(one_line(m) && m.find("0..255") != std::string::npos) << m;
  m = error_of([] {
    MineralTable::parse("mineral,R_lo,R_hi,G_lo,G_hi\na,0,100,0,255\nb,101,255,0,128\nc,50,200,0,100\n", "t.csv");
  });
  EXPECT_TRUE(one_line(m) && m.find("t.csv:4") != std::string::npos && m.find("never match") != std::string::npos) << m;
  // Partial overlap is allowed (first row wins there), as GeoMAC's table needs.
  EXPECT_NO_THROW(MineralTable::parse("mineral,R_lo,R_hi,G_lo,G_hi\na,0,100,0,255\nc,50,200,0,100\n", "t.csv"));
  m = error_of([] { MineralTable::parse("name,R_lo,R_hi\n", "t.csv"); });
  EXPECT_TRUE(one_line(m) && m.find("header") != std::string::npos) << m;
  m = error_of([] { MineralTable::parse("mineral,R_lo,R_hi\nq,1\n", "t.csv"); });
  EXPECT_TRUE(one_line(m) && m.find("columns") != std::string::npos) << m;
  m = error_of([] { MineralTable::parse("mineral,R_lo,R_hi\nq,a,5\n", "t.csv"); });
  EXPECT_TRUE(one_line(m) && m.find("integers") != std::string::npos) << m;
  m = error_of([] { MineralTable::parse("# nothing\n", "t.csv"); });
  EXPECT_TRUE(one_line(m)) << m;
  m = error_of([] { MineralTable::read("/nonexistent/table.csv"); });
  EXPECT_TRUE(one_line(m) && m.find("/nonexistent/table.csv") != std::string::npos) << m;
  m = error_of([] { require_mineral_parameters({"quartz", "garnet"}, {"quartz", "feldspar"}, "t.csv"); });
  EXPECT_TRUE(one_line(m) && m.find("'garnet' has no parameters") != std::string::npos) << m;
}
