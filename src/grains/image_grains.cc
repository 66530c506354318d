#include <kolsky/core/csv_table.h>
#include <kolsky/core/input_error.h>
#include <kolsky/core/stderr_capture.h>
#include <kolsky/grains/image_grains.h>
#include <kolsky/grains/random.h>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <tuple>

namespace kolsky::grains
{
  using core::InputError;

  namespace
  {
    bool parse_int(const std::string &s, int &v)
    {
      if (s.empty())
        return false;
      std::size_t used = 0;
      try
        {
          v = std::stoi(s, &used);
        }
      catch (...)
        {
          return false;
        }
      return used == s.size();
    }

    std::string lower(std::string s)
    {
      for (char &ch : s)
        ch = char(std::tolower(static_cast<unsigned char>(ch)));
      return s;
    }

    using Box = std::vector<std::pair<int, int>>;

    /// Whether the union of `cover` holds every integer point of `box`: the
    /// box is cut at every face of the covering boxes, and each cell is
    /// tested at one corner (inside a cell the covering set does not change).
    bool covered(const Box &box, const std::vector<const Box *> &cover)
    {
      const std::size_t C = box.size();
      std::vector<std::vector<int>> cuts(C);
      for (std::size_t c = 0; c < C; ++c)
        {
          cuts[c] = {box[c].first};
          for (const Box *b : cover)
            for (const int v : {(*b)[c].first, (*b)[c].second + 1})
              if (v > box[c].first && v <= box[c].second)
                cuts[c].push_back(v);
          std::sort(cuts[c].begin(), cuts[c].end());
          cuts[c].erase(std::unique(cuts[c].begin(), cuts[c].end()), cuts[c].end());
        }
      std::vector<int> point(C);
      std::function<bool(std::size_t, const std::vector<const Box *> &)> rec =
        [&](std::size_t c, const std::vector<const Box *> &live) -> bool {
        if (live.empty())
          return false;
        if (c == C)
          return true;
        for (const int v : cuts[c])
          {
            std::vector<const Box *> next;
            for (const Box *b : live)
              if ((*b)[c].first <= v && v <= (*b)[c].second)
                next.push_back(b);
            if (!rec(c + 1, next))
              return false;
          }
        return true;
      };
      return rec(0, cover);
    }
  } // namespace

  namespace
  {
    core::CsvLayout mineral_table_layout()
    {
      core::CsvLayout layout;
      layout.minimum_columns = 3;
      layout.columns_meaning = "a mineral table has a mineral and a window per channel";
      return layout;
    }

    /// The channels of the header 'mineral, <channel>_lo, <channel>_hi, ...'.
    std::vector<std::string> channels_of(const core::CsvFile &file)
    {
      const auto &h     = file.header();
      const std::string where = file.source() + (file.header_line() ? ":" + std::to_string(file.header_line()) : "");
      if (h.size() < 3 || h.size() % 2 == 0 || lower(h[0]) != "mineral")
        throw InputError(where + ": expected the header 'mineral, <channel>_lo, <channel>_hi, ...'");
      std::vector<std::string> channels;
      for (std::size_t i = 1; i < h.size(); i += 2)
        {
          const std::string &lo = h[i], &hi = h[i + 1];
          if (lo.size() < 4 || hi.size() < 4 || lower(lo.substr(lo.size() - 3)) != "_lo" ||
              lower(hi.substr(hi.size() - 3)) != "_hi" || lo.substr(0, lo.size() - 3) != hi.substr(0, hi.size() - 3))
            throw InputError(where + ": header columns '" + lo + "', '" + hi + "': expected '<channel>_lo, <channel>_hi'");
          channels.push_back(lo.substr(0, lo.size() - 3));
        }
      return channels;
    }

    MineralTable mineral_table_of(const core::CsvFile &file)
    {
      MineralTable t;
      t.source   = file.source();
      t.channels = channels_of(file);
      for (std::size_t r = 0; r < file.rows(); ++r)
        {
          MineralTable::Row row;
          row.mineral = file.text(r, 0);
          row.line    = file.line(r);
          const std::string what = file.where(r) + ": mineral '" + row.mineral + "', channel '";
          for (std::size_t c = 0; c < t.channels.size(); ++c)
            {
              int lo = 0, hi = 0;
              for (const std::size_t column : {1 + 2 * c, 2 + 2 * c})
                if (!parse_int(file.text(r, column), column == 1 + 2 * c ? lo : hi))
                  throw InputError(file.where(r, column) + ": '" + file.text(r, column) +
                                   "' is not an integer: expected two integers for mineral '" + row.mineral +
                                   "', channel '" + t.channels[c] + "'");
              if (lo < 0 || hi > 255)
                throw InputError(what + t.channels[c] + "': window " + std::to_string(lo) + ".." + std::to_string(hi) +
                                 " leaves 0..255");
              if (lo > hi)
                throw InputError(what + t.channels[c] + "': window " + std::to_string(lo) + ".." + std::to_string(hi) +
                                 " is empty (lo > hi)");
              row.windows.emplace_back(lo, hi);
            }
          std::vector<const Box *> earlier;
          for (const auto &e : t.rows)
            earlier.push_back(&e.windows);
          if (covered(row.windows, earlier))
            throw InputError(file.where(r) + ": mineral '" + row.mineral +
                             "': its windows lie entirely inside earlier rows, so it can never match "
                             "(first matching row wins)");
          t.rows.push_back(row);
          if (std::find(t.minerals.begin(), t.minerals.end(), row.mineral) == t.minerals.end())
            t.minerals.push_back(row.mineral);
        }
      if (t.rows.empty())
        throw InputError(t.source + ": the mineral table has no mineral rows");
      if (t.minerals.size() >= unclassified)
        throw InputError(t.source + ": more than 254 minerals");
      return t;
    }
  } // namespace

  MineralTable MineralTable::read(const std::string &path)
  {
    return mineral_table_of(core::CsvFile::read(path, mineral_table_layout()));
  }

  MineralTable MineralTable::parse(const std::string &text, const std::string &name)
  {
    return mineral_table_of(core::CsvFile::parse(text, name, mineral_table_layout()));
  }

  std::uint8_t MineralTable::mineral_of_row(std::size_t row) const
  {
    return std::uint8_t(std::find(minerals.begin(), minerals.end(), rows[row].mineral) - minerals.begin());
  }

  namespace
  {
    std::string file_bytes(const std::string &path)
    {
      std::ifstream in(path, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }

    /// What the file's own structure says is wrong with it, or "": a JPEG
    /// must end with its end-of-image marker, a PNG with its IEND chunk.
    /// libjpeg decodes a truncated JPEG to a partial image padded with grey
    /// and says so only on stderr; libpng refuses a truncated PNG.
    std::string truncation(const std::string &bytes)
    {
      const auto starts = [&](const std::string &magic) { return bytes.compare(0, magic.size(), magic) == 0; };
      std::size_t end = bytes.size();
      while (end > 0 && (bytes[end - 1] == '\0' || std::isspace(static_cast<unsigned char>(bytes[end - 1]))))
        --end; // padding after the last marker
      if (starts("\xFF\xD8\xFF") && !(end >= 2 && bytes.compare(end - 2, 2, "\xFF\xD9") == 0))
        return "the JPEG file is cut short (it does not end with the end-of-image marker FF D9)";
      if (starts("\x89PNG\r\n\x1A\n") && bytes.find("IEND") == std::string::npos)
        return "the PNG file is cut short (it has no IEND chunk)";
      return "";
    }

    /// The first line of what a decoder printed, for a message.
    std::string first_line(const std::string &text)
    {
      const auto start = text.find_first_not_of(" \n\r");
      if (start == std::string::npos)
        return "";
      return text.substr(start, text.find_first_of("\n\r", start) - start);
    }

    /// Decodes an image, or says why not. OpenCV's own log and the lines
    /// libjpeg and libpng print are caught, so that the user sees Kolsky's
    /// one line; a libjpeg warning of corrupt or missing data refuses the
    /// image (its pixels would be partly made up).
    cv::Mat decode(const std::string &path, int flags, std::string &problem)
    {
      static const bool silenced = [] {
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
        return true;
      }();
      (void)silenced;
      cv::Mat image;
      problem = truncation(file_bytes(path));
      if (!problem.empty())
        return image;
      const std::string said = core::capture_stderr([&] { image = cv::imread(path, flags); });
      const std::string line = first_line(said);
      if (image.empty())
        problem = "OpenCV cannot decode it" + (line.empty() ? std::string() : " (" + line + ")");
      else if (said.find("Corrupt JPEG data") != std::string::npos || said.find("Premature end") != std::string::npos)
        problem = "the JPEG data is corrupt (" + line + ")";
      if (!problem.empty())
        image = cv::Mat();
      return image;
    }

    cv::Mat decode_or_throw(const std::string &path, int flags)
    {
      std::string problem;
      cv::Mat image = decode(path, flags, problem);
      if (!problem.empty())
        throw InputError(path + ": cannot read the image: " + problem);
      return image;
    }
  } // namespace

  std::string image_problem(const std::string &path)
  {
    std::string problem;
    decode(path, cv::IMREAD_UNCHANGED, problem);
    return problem;
  }

  cv::Mat read_image(const std::string &path)
  {
    return decode_or_throw(path, cv::IMREAD_COLOR);
  }

  cv::Mat read_channels(const std::vector<std::string> &paths)
  {
    if (paths.empty())
      throw InputError("read_channels: no image files given");
    std::vector<cv::Mat> planes;
    for (const auto &p : paths)
      {
        cv::Mat g = decode_or_throw(p, cv::IMREAD_GRAYSCALE);
        if (!planes.empty() && g.size() != planes.front().size())
          throw InputError(p + ": size " + std::to_string(g.cols) + "x" + std::to_string(g.rows) + " differs from " +
                           paths.front() + " (" + std::to_string(planes.front().cols) + "x" +
                           std::to_string(planes.front().rows) + ")");
        planes.push_back(g);
      }
    cv::Mat out;
    cv::merge(planes, out);
    return out;
  }

  cv::Mat classify_thresholds(const cv::Mat &image, const MineralTable &table)
  {
    if (image.depth() != CV_8U || std::size_t(image.channels()) != table.channels.size())
      throw InputError(table.source + ": the table has " + std::to_string(table.channels.size()) +
                       " channels, the image " + std::to_string(image.channels()) + " (8-bit expected)");
    const int C = image.channels();
    // One lookup per channel and value: the set of rows (bits) whose window holds it.
    const std::size_t R = table.rows.size();
    const std::size_t words = (R + 63) / 64;
    std::vector<std::uint64_t> lut(std::size_t(C) * 256 * words, 0);
    for (std::size_t r = 0; r < R; ++r)
      for (int c = 0; c < C; ++c)
        for (int v = table.rows[r].windows[c].first; v <= table.rows[r].windows[c].second; ++v)
          lut[(std::size_t(c) * 256 + v) * words + r / 64] |= std::uint64_t(1) << (r % 64);
    std::vector<std::uint8_t> row_mineral(R);
    for (std::size_t r = 0; r < R; ++r)
      row_mineral[r] = table.mineral_of_row(r);
    cv::Mat labels(image.size(), CV_8U);
    std::vector<std::uint64_t> acc(words);
    for (int y = 0; y < image.rows; ++y)
      {
        const std::uint8_t *px = image.ptr<std::uint8_t>(y);
        std::uint8_t *out      = labels.ptr<std::uint8_t>(y);
        for (int x = 0; x < image.cols; ++x, px += C)
          {
            std::fill(acc.begin(), acc.end(), ~std::uint64_t(0));
            for (int c = 0; c < C; ++c)
              for (std::size_t w = 0; w < words; ++w)
                acc[w] &= lut[(std::size_t(c) * 256 + px[c]) * words + w];
            std::uint8_t label = unclassified;
            for (std::size_t w = 0; w < words; ++w)
              if (acc[w])
                {
                  const std::size_t r = w * 64 + std::size_t(__builtin_ctzll(acc[w]));
                  if (r < R)
                    label = row_mineral[r];
                  break;
                }
            out[x] = label;
          }
      }
    return labels;
  }

  cv::Mat classify_kmeans(const cv::Mat &bgr, std::size_t minerals, std::uint64_t seed, int blur_pixels,
                          int sample_stride)
  {
    if (bgr.type() != CV_8UC3)
      throw InputError("k-means classification needs an 8-bit colour image");
    if (minerals < 1 || minerals >= unclassified)
      throw InputError("k-means classification needs 1 to 254 minerals");
    cv::Mat src = bgr;
    if (blur_pixels > 1)
      cv::medianBlur(bgr, src, blur_pixels | 1);
    cv::Mat f, lab;
    src.convertTo(f, CV_32F, 1.0 / 255.0);
    cv::cvtColor(f, lab, cv::COLOR_BGR2Lab);
    const int stride = std::max(1, sample_stride);
    cv::Mat samples(0, 3, CV_32F);
    for (int y = 0; y < lab.rows; y += stride)
      for (int x = 0; x < lab.cols; x += stride)
        {
          const cv::Vec3f v = lab.at<cv::Vec3f>(y, x);
          samples.push_back(cv::Mat(1, 3, CV_32F, const_cast<float *>(&v[0])).clone());
        }
    cv::setRNGSeed(int(seed & 0x7fffffff));
    cv::Mat assignment, centres;
    const int K = int(minerals);
    cv::kmeans(samples, K, assignment, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4),
               3, cv::KMEANS_PP_CENTERS, centres);
    std::vector<int> order(K);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return centres.at<float>(a, 0) < centres.at<float>(b, 0); });
    std::vector<std::uint8_t> name_of(K);
    for (int i = 0; i < K; ++i)
      name_of[order[i]] = std::uint8_t(i);
    cv::Mat labels(bgr.size(), CV_8U);
    for (int y = 0; y < lab.rows; ++y)
      for (int x = 0; x < lab.cols; ++x)
        {
          const cv::Vec3f v = lab.at<cv::Vec3f>(y, x);
          int best = 0;
          float bd = std::numeric_limits<float>::max();
          for (int k = 0; k < K; ++k)
            {
              const float d0 = v[0] - centres.at<float>(k, 0), d1 = v[1] - centres.at<float>(k, 1),
                          d2 = v[2] - centres.at<float>(k, 2);
              const float d = d0 * d0 + d1 * d1 + d2 * d2;
              if (d < bd)
                bd = d, best = k;
            }
          labels.at<std::uint8_t>(y, x) = name_of[best];
        }
    return labels;
  }

  namespace
  {
    /// Every pixel where `hole` is set takes the label of the nearest pixel
    /// where it is not.
    void fill_from_nearest(cv::Mat &labels, const cv::Mat &hole)
    {
      if (cv::countNonZero(hole) == 0 || cv::countNonZero(hole) == int(hole.total()))
        return;
      cv::Mat dist, nearest;
      cv::distanceTransform(hole, dist, nearest, cv::DIST_L2, 5, cv::DIST_LABEL_PIXEL);
      double maxlab = 0;
      cv::minMaxLoc(nearest, nullptr, &maxlab);
      std::vector<std::uint8_t> value(std::size_t(maxlab) + 1, unclassified);
      for (int y = 0; y < labels.rows; ++y)
        for (int x = 0; x < labels.cols; ++x)
          if (!hole.at<std::uint8_t>(y, x))
            value[nearest.at<int>(y, x)] = labels.at<std::uint8_t>(y, x);
      for (int y = 0; y < labels.rows; ++y)
        for (int x = 0; x < labels.cols; ++x)
          if (hole.at<std::uint8_t>(y, x))
            labels.at<std::uint8_t>(y, x) = value[nearest.at<int>(y, x)];
    }
  } // namespace

  cv::Mat clean_labels(const cv::Mat &labels, const CleaningParameters &P)
  {
    CV_Assert(labels.type() == CV_8U);
    cv::Mat out = labels.clone();
    std::vector<int> present;
    {
      std::vector<char> seen(256, 0);
      for (auto it = labels.begin<std::uint8_t>(); it != labels.end<std::uint8_t>(); ++it)
        seen[*it] = 1;
      for (int v = 0; v < 255; ++v)
        if (seen[v])
          present.push_back(v);
    }
    if (P.morphology_pixels > 1)
      {
        const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, {P.morphology_pixels, P.morphology_pixels});
        out.setTo(unclassified);
        std::vector<cv::Mat> smooth;
        for (const int v : present)
          {
            cv::Mat m = labels == v;
            cv::morphologyEx(m, m, cv::MORPH_OPEN, k);
            cv::morphologyEx(m, m, cv::MORPH_CLOSE, k);
            smooth.push_back(m);
            // A pixel keeps its own class when that class's smoothed mask holds it.
            out.setTo(v, m & (labels == v));
          }
        for (std::size_t i = 0; i < present.size(); ++i)
          out.setTo(present[i], smooth[i] & (out == unclassified) & (labels != unclassified));
      }
    if (P.min_grain_pixels > 1)
      {
        cv::Mat hole = cv::Mat::zeros(out.size(), CV_8U);
        std::vector<int> values = present;
        values.push_back(unclassified);
        for (const int v : values)
          {
            cv::Mat cc, stats, cent;
            const int n = cv::connectedComponentsWithStats(out == v, cc, stats, cent, 4, CV_32S);
            std::vector<char> small(n, 0);
            for (int i = 1; i < n; ++i)
              small[i] = stats.at<int>(i, cv::CC_STAT_AREA) < P.min_grain_pixels;
            for (int y = 0; y < out.rows; ++y)
              for (int x = 0; x < out.cols; ++x)
                if (small[cc.at<int>(y, x)])
                  hole.at<std::uint8_t>(y, x) = 255;
          }
        fill_from_nearest(out, hole);
      }
    return out;
  }

  namespace
  {
    /// Morphological reconstruction by dilation of marker under mask (floats).
    cv::Mat reconstruct(cv::Mat marker, const cv::Mat &mask)
    {
      const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
      cv::Mat next;
      for (int it = 0; it < 100000; ++it)
        {
          cv::dilate(marker, next, k);
          cv::min(next, mask, next);
          if (cv::norm(next, marker, cv::NORM_INF) == 0)
            break;
          std::swap(marker, next);
        }
      return marker;
    }

    /// Marker-controlled flooding of a component in decreasing distance
    /// (Meyer): each pixel joins the marker that reaches it first.
    void flood(cv::Mat &lab, const cv::Mat &mask, const cv::Mat &dist)
    {
      using Entry = std::tuple<float, std::uint64_t, int, int, int>; // dist, order, x, y, label
      std::priority_queue<Entry> q;
      std::uint64_t order = std::numeric_limits<std::uint64_t>::max();
      const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
      auto push_neighbours = [&](int x, int y, int l) {
        for (int d = 0; d < 4; ++d)
          {
            const int nx = x + dx[d], ny = y + dy[d];
            if (nx < 0 || ny < 0 || nx >= lab.cols || ny >= lab.rows)
              continue;
            if (mask.at<std::uint8_t>(ny, nx) && lab.at<int>(ny, nx) == 0)
              q.emplace(dist.at<float>(ny, nx), order--, nx, ny, l);
          }
      };
      for (int y = 0; y < lab.rows; ++y)
        for (int x = 0; x < lab.cols; ++x)
          if (lab.at<int>(y, x) > 0)
            push_neighbours(x, y, lab.at<int>(y, x));
      while (!q.empty())
        {
          const auto [d, o, x, y, l] = q.top();
          (void)d, (void)o;
          q.pop();
          if (lab.at<int>(y, x) != 0)
            continue;
          lab.at<int>(y, x) = l;
          push_neighbours(x, y, l);
        }
    }

    std::vector<cv::Point2d> grain_polygon(const cv::Mat &piece, cv::Point offset, std::size_t pixels)
    {
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(piece.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
      std::vector<cv::Point> all;
      for (const auto &c : contours)
        all.insert(all.end(), c.begin(), c.end());
      std::vector<cv::Point> hull;
      cv::convexHull(all, hull);
      std::vector<cv::Point2d> poly;
      for (const auto &p : hull)
        poly.emplace_back(p.x + offset.x, p.y + offset.y);
      if (poly.size() < 3)
        {
          // A one-pixel-wide grain: its pixel squares' hull.
          poly.clear();
          for (const auto &p : all)
            for (const double ox : {-0.5, 0.5})
              for (const double oy : {-0.5, 0.5})
                poly.emplace_back(p.x + offset.x + ox, p.y + offset.y + oy);
          std::vector<cv::Point2f> pf(poly.begin(), poly.end()), hf;
          cv::convexHull(pf, hf);
          poly.assign(hf.begin(), hf.end());
          return poly;
        }
      std::vector<cv::Point2f> pf(poly.begin(), poly.end());
      const double area = cv::contourArea(pf);
      if (area > 0 && area < double(pixels))
        {
          const cv::Moments m = cv::moments(pf);
          const cv::Point2d c(m.m10 / m.m00, m.m01 / m.m00);
          const double s = std::sqrt(double(pixels) / area);
          for (auto &p : poly)
            p = c + (p - c) * s;
        }
      return poly;
    }
  } // namespace

  ImageGrains segment_grains(const cv::Mat &labels, const SegmentationParameters &P)
  {
    CV_Assert(labels.type() == CV_8U);
    ImageGrains out;
    out.mineral_labels = labels.clone();
    out.grain_labels   = cv::Mat::zeros(labels.size(), CV_32S);
    for (int v = 0; v < 255; ++v)
      {
        const cv::Mat phase = labels == v;
        if (cv::countNonZero(phase) == 0)
          continue;
        cv::Mat cc, stats, cent;
        const int n = cv::connectedComponentsWithStats(phase, cc, stats, cent, 4, CV_32S);
        for (int i = 1; i < n; ++i)
          {
            const cv::Rect box(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                               stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
            const int area = stats.at<int>(i, cv::CC_STAT_AREA);
            if (area < P.min_grain_pixels)
              continue;
            // Work in the box with a one-pixel frame so the distance transform sees the edge.
            const cv::Rect framed(box.x - 1, box.y - 1, box.width + 2, box.height + 2);
            cv::Mat comp = cv::Mat::zeros(framed.size(), CV_8U);
            comp(cv::Rect(1, 1, box.width, box.height)).setTo(255, cc(box) == i);
            const cv::Point offset(framed.x, framed.y);

            std::vector<std::vector<cv::Point>> contours;
            cv::findContours(comp.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
            std::vector<cv::Point> hull;
            cv::convexHull(contours.front(), hull);
            const double solidity = double(area) / std::max(1.0, cv::contourArea(hull));

            cv::Mat pieces = cv::Mat::zeros(comp.size(), CV_32S);
            int npieces    = 1;
            pieces.setTo(1, comp);
            if (solidity < P.solidity_threshold)
              {
                cv::Mat dist;
                cv::distanceTransform(comp, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
                cv::Mat lowered = dist - P.marker_depth_pixels;
                cv::max(lowered, 0, lowered);
                const cv::Mat rec  = reconstruct(lowered, dist);
                const cv::Mat dome = dist - rec;
                cv::Mat tops = (dome >= P.marker_depth_pixels - 1e-3) & comp;
                cv::Mat markers;
                const int nm = cv::connectedComponents(tops, markers, 8, CV_32S);
                if (nm > 2)
                  {
                    pieces = markers;
                    flood(pieces, comp, dist);
                    npieces = nm - 1;
                  }
              }
            for (int k = 1; k <= npieces; ++k)
              {
                const cv::Mat piece = (pieces == k) & comp;
                const std::size_t pixels = std::size_t(cv::countNonZero(piece));
                if (pixels < std::size_t(P.min_grain_pixels))
                  continue;
                ImageGrain g;
                g.mineral = std::uint8_t(v);
                g.pixels  = pixels;
                g.polygon = grain_polygon(piece, offset, pixels);
                out.grains.push_back(g);
                const int id = int(out.grains.size());
                cv::Mat roi = out.grain_labels(cv::Rect(box.x, box.y, box.width, box.height));
                roi.setTo(id, piece(cv::Rect(1, 1, box.width, box.height)));
              }
          }
      }
    return out;
  }

  double fitting_image_width(const SpecimenShape &shape, int cols, int rows)
  {
    const Eigen::Vector2d h = 2 * shape.half_extent();
    const double px_per_m = std::min(cols / h.x(), rows / h.y());
    return cols / px_per_m;
  }

  GrainMap map_grains_to_particles(const Packing &packing, const ImageGrains &G,
                                   const std::vector<std::string> &names, double image_width,
                                   std::size_t *in_gaps)
  {
    const int cols = G.grain_labels.cols, rows = G.grain_labels.rows;
    if (G.grains.empty())
      throw InputError("the image holds no grains (after cleaning and the minimum grain area)");
    const double s = cols / image_width; // pixels per metre
    const double cx = 0.5 * (cols - 1), cy = 0.5 * (rows - 1);

    // Polygons binned by their bounding boxes.
    const int cell = 16;
    const int bx = (cols + cell - 1) / cell, by = (rows + cell - 1) / cell;
    std::vector<std::vector<std::uint32_t>> bins(std::size_t(bx) * by);
    for (std::uint32_t g = 0; g < G.grains.size(); ++g)
      {
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (const auto &p : G.grains[g].polygon)
          x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
        for (int j = std::max(0, int(y0) / cell); j <= std::min(by - 1, int(y1) / cell); ++j)
          for (int i = std::max(0, int(x0) / cell); i <= std::min(bx - 1, int(x1) / cell); ++i)
            bins[std::size_t(j) * bx + i].push_back(g);
      }
    auto inside = [](const std::vector<cv::Point2d> &poly, const cv::Point2d &q) {
      int sign = 0;
      for (std::size_t k = 0; k < poly.size(); ++k)
        {
          const cv::Point2d a = poly[k], b = poly[(k + 1) % poly.size()];
          const double cr = (b - a).cross(q - a);
          const int sg = cr > 0 ? 1 : (cr < 0 ? -1 : 0);
          if (sg == 0)
            continue;
          if (sign == 0)
            sign = sg;
          else if (sg != sign)
            return false;
        }
      return true;
    };
    // The nearest grain pixel of every pixel, for particles in gaps.
    cv::Mat none = G.grain_labels == 0, dist, nearest;
    std::vector<int> grain_of_label;
    if (cv::countNonZero(none) > 0)
      {
        cv::distanceTransform(none, dist, nearest, cv::DIST_L2, 5, cv::DIST_LABEL_PIXEL);
        double maxlab = 0;
        cv::minMaxLoc(nearest, nullptr, &maxlab);
        grain_of_label.assign(std::size_t(maxlab) + 1, 0);
        for (int y = 0; y < rows; ++y)
          for (int x = 0; x < cols; ++x)
            if (!none.at<std::uint8_t>(y, x))
              grain_of_label[nearest.at<int>(y, x)] = G.grain_labels.at<int>(y, x);
      }

    GrainMap map;
    map.minerals = names;
    map.particle_grain.resize(packing.size());
    std::vector<std::uint32_t> new_id(G.grains.size(), std::numeric_limits<std::uint32_t>::max());
    std::size_t gaps = 0;
    for (std::size_t p = 0; p < packing.size(); ++p)
      {
        const cv::Point2d q(cx + s * packing.centres[p].x(), cy - s * packing.centres[p].y());
        const int ix = std::clamp(int(std::lround(q.x)), 0, cols - 1), iy = std::clamp(int(std::lround(q.y)), 0, rows - 1);
        std::int64_t found = -1;
        const int label = G.grain_labels.at<int>(iy, ix);
        for (const std::uint32_t g : bins[std::size_t(std::min(by - 1, iy / cell)) * bx + std::min(bx - 1, ix / cell)])
          if (inside(G.grains[g].polygon, q))
            {
              found = g;
              if (int(g) + 1 == label) // overlapping hulls: the pixel's own grain wins
                break;
            }
        if (found < 0)
          {
            ++gaps;
            found = (label > 0 ? label : grain_of_label[nearest.at<int>(iy, ix)]) - 1;
          }
        auto &id = new_id[std::size_t(found)];
        if (id == std::numeric_limits<std::uint32_t>::max())
          {
            id = std::uint32_t(map.grain_mineral.size());
            map.grain_mineral.push_back(G.grains[std::size_t(found)].mineral);
          }
        map.particle_grain[p] = id;
      }
    if (in_gaps)
      *in_gaps = gaps;
    return map;
  }

  namespace
  {
    cv::Vec3b palette(std::size_t i)
    {
      static const cv::Vec3b colours[] = {{180, 180, 230}, {60, 140, 240}, {40, 40, 40},   {200, 200, 60},
                                          {60, 180, 60},   {200, 80, 160}, {30, 200, 230}, {160, 100, 40}};
      return colours[i % (sizeof(colours) / sizeof(colours[0]))];
    }
    cv::Vec3b random_colour(std::uint64_t i)
    {
      SplitMix r(i * 7919 + 17);
      return cv::Vec3b(std::uint8_t(40 + 200 * r.uniform()), std::uint8_t(40 + 200 * r.uniform()),
                       std::uint8_t(40 + 200 * r.uniform()));
    }
    void write_png(const cv::Mat &img, const std::string &path)
    {
      bool ok = false;
      try
        {
          ok = cv::imwrite(path, img);
        }
      catch (const cv::Exception &)
        {
          ok = false;
        }
      if (!ok)
        throw InputError(path + ": cannot write the PNG image");
    }
  } // namespace

  void write_mineral_png(const cv::Mat &labels, const std::string &path)
  {
    cv::Mat img(labels.size(), CV_8UC3);
    for (int y = 0; y < labels.rows; ++y)
      for (int x = 0; x < labels.cols; ++x)
        {
          const std::uint8_t v = labels.at<std::uint8_t>(y, x);
          img.at<cv::Vec3b>(y, x) = v == unclassified ? cv::Vec3b(0, 0, 0) : palette(v);
        }
    write_png(img, path);
  }

  void write_grain_png(const cv::Mat &grain_labels, const std::string &path)
  {
    cv::Mat img(grain_labels.size(), CV_8UC3);
    for (int y = 0; y < grain_labels.rows; ++y)
      for (int x = 0; x < grain_labels.cols; ++x)
        {
          const int v = grain_labels.at<int>(y, x);
          img.at<cv::Vec3b>(y, x) = v == 0 ? cv::Vec3b(0, 0, 0) : random_colour(std::uint64_t(v));
        }
    write_png(img, path);
  }

  void write_specimen_png(const Packing &packing, const std::vector<std::uint32_t> &colour_index, bool random_colours,
                          int pixels, const std::string &path)
  {
    const Eigen::Vector2d h = packing.shape.half_extent();
    const double s = pixels / (2 * std::max(h.x(), h.y()));
    const int W = std::max(1, int(std::lround(2 * h.x() * s))), H = std::max(1, int(std::lround(2 * h.y() * s)));
    cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
    const int shift = 4; // sub-pixel centres
    for (std::size_t p = 0; p < packing.size(); ++p)
      {
        const cv::Point c(int(std::lround(((packing.centres[p].x() + h.x()) * s) * (1 << shift))),
                          int(std::lround(((h.y() - packing.centres[p].y()) * s) * (1 << shift))));
        const int r = std::max(1, int(std::lround(packing.radii[p] * s * (1 << shift))));
        const cv::Vec3b col = random_colours ? random_colour(colour_index[p] + 1) : palette(colour_index[p]);
        cv::circle(img, c, r, cv::Scalar(col[0], col[1], col[2]), cv::FILLED, cv::LINE_AA, shift);
      }
    write_png(img, path);
  }

  void require_mineral_parameters(const std::vector<std::string> &used, const std::vector<std::string> &known,
                                  const std::string &source)
  {
    for (const auto &m : used)
      if (std::find(known.begin(), known.end(), m) == known.end())
        {
          std::string list;
          for (const auto &k : known)
            list += (list.empty() ? "" : ", ") + k;
          throw InputError(source + ": mineral '" + m + "' has no parameters (minerals with parameters: " + list + ")");
        }
  }

  double best_permutation_accuracy(const cv::Mat &labels, const cv::Mat &reference, std::size_t K)
  {
    CV_Assert(labels.size() == reference.size() && labels.type() == CV_8U && reference.type() == CV_8U);
    if (K == 0 || K > 8)
      throw std::invalid_argument("best_permutation_accuracy: 1 to 8 classes");
    std::vector<std::vector<double>> conf(K, std::vector<double>(K, 0.0));
    for (int y = 0; y < labels.rows; ++y)
      for (int x = 0; x < labels.cols; ++x)
        {
          const std::size_t a = labels.at<std::uint8_t>(y, x), b = reference.at<std::uint8_t>(y, x);
          if (a < K && b < K)
            conf[a][b] += 1;
        }
    std::vector<std::size_t> perm(K);
    std::iota(perm.begin(), perm.end(), 0);
    double best = 0;
    do
      {
        double hit = 0;
        for (std::size_t a = 0; a < K; ++a)
          hit += conf[a][perm[a]];
        best = std::max(best, hit);
      }
    while (std::next_permutation(perm.begin(), perm.end()));
    return best / double(labels.total());
  }
} // namespace kolsky::grains
