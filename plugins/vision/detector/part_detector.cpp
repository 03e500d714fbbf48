// SPDX-License-Identifier: Apache-2.0
// The part detector. The threshold (Otsu's, or a fixed level) only decides which pixels belong to which
// blob; the pose comes from intensity-weighted moments of the grey image around each blob, so
// anti-aliased edge pixels count with the fraction of the part they cover. That is what gives sub-pixel
// centres and sub-degree angles, where a binary contour's minAreaRect is quantised to whole pixels.
#include "cellnet/vision/part_detector.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace cellnet::vision {
namespace {

cv::Mat to_grey(const cv::Mat& image) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  } else {
    grey = image;
  }
  if (grey.depth() != CV_8U) {
    double lo = 0;
    double hi = 0;
    cv::minMaxLoc(grey, &lo, &hi);
    grey.convertTo(grey, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -lo * 255.0 / (hi - lo) : 0.0);
  }
  return grey;
}

/// The grey level inside `mask`, away from its edges (where anti-aliasing mixes the two levels).
double core_level(const cv::Mat& grey, const cv::Mat& mask) {
  cv::Mat inner;
  cv::erode(mask, inner, cv::Mat(), cv::Point(-1, -1), 2);
  if (cv::countNonZero(inner) == 0) inner = mask;
  return cv::mean(grey, inner)[0];
}

double normalized_degrees(double degrees, double period) {
  double a = std::fmod(degrees, period);
  if (a < 0) a += period;
  return a >= period ? 0.0 : a;
}

struct Moments {
  double m00 = 0, cx = 0, cy = 0, mu20 = 0, mu11 = 0, mu02 = 0;
  std::complex<double> c40;
};

/// Calls visit(x, y, w) for every pixel of `region` (an 8-bit mask of `grey`'s size), with the weight
/// w = (grey - table) / (part - table): 1 inside a part, 0 on the table, the covered share between.
template <typename Visit>
void for_each_weight(const cv::Mat& grey, const cv::Mat& region, double table, double part, Visit visit) {
  const double scale = 1.0 / (part - table);
  for (int y = 0; y < grey.rows; ++y) {
    const auto* g = grey.ptr<std::uint8_t>(y);
    const auto* r = region.ptr<std::uint8_t>(y);
    for (int x = 0; x < grey.cols; ++x) {
      if (r[x] != 0) visit(static_cast<double>(x), static_cast<double>(y), (g[x] - table) * scale);
    }
  }
}

/// The weights' moments over `region`, in `grey`'s pixel coordinates. Two passes: the centre first, then the central moments, for
/// numerical precision.
Moments weighted_moments(const cv::Mat& grey, const cv::Mat& region, double table, double part) {
  Moments m;
  double sx = 0;
  double sy = 0;
  for_each_weight(grey, region, table, part, [&](double x, double y, double w) {
    m.m00 += w;
    sx += w * x;
    sy += w * y;
  });
  if (m.m00 <= 0) return m;
  m.cx = sx / m.m00;
  m.cy = sy / m.m00;
  for_each_weight(grey, region, table, part, [&](double x, double y, double w) {
    const double dx = x - m.cx;
    const double dy = y - m.cy;
    m.mu20 += w * dx * dx;
    m.mu11 += w * dx * dy;
    m.mu02 += w * dy * dy;
    const std::complex<double> z(dx, dy);
    const std::complex<double> z2 = z * z;
    m.c40 += w * z2 * z2;
  });
  m.mu20 /= m.m00;
  m.mu11 /= m.m00;
  m.mu02 /= m.m00;
  return m;
}

}  // namespace

PartDetections detect_parts(const cv::Mat& image, const DetectorOptions& options) {
  PartDetections out;
  if (image.empty()) return out;
  const cv::Mat grey = to_grey(image);
  // The blur only steadies the threshold against noise; the moments read the unblurred image.
  cv::Mat smooth;
  cv::GaussianBlur(grey, smooth, cv::Size(5, 5), 1.0);
  cv::Mat above;
  if (options.threshold) {
    cv::threshold(smooth, above, *options.threshold, 255, cv::THRESH_BINARY);
  } else {
    cv::threshold(smooth, above, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  }
  bool bright = options.polarity == Polarity::BRIGHT;
  if (options.polarity == Polarity::AUTO) bright = cv::countNonZero(above) * 2 <= static_cast<int>(above.total());
  cv::Mat parts_mask = above;
  if (!bright) cv::bitwise_not(above, parts_mask);
  cv::Mat table_mask;
  cv::bitwise_not(parts_mask, table_mask);
  if (cv::countNonZero(parts_mask) == 0 || cv::countNonZero(table_mask) == 0) return out;
  const double table = core_level(grey, table_mask);
  const double part = core_level(grey, parts_mask);
  // Otsu splits even a bare table's noise in two; parts stand out from the table by far more.
  if (std::abs(part - table) < options.min_contrast) return out;

  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(parts_mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  // Each blob's label, so the margin added around one blob never takes in a neighbour's pixels.
  cv::Mat labels(grey.size(), CV_32S, cv::Scalar(0));
  for (std::size_t i = 0; i < contours.size(); ++i) {
    cv::drawContours(labels, contours, static_cast<int>(i), cv::Scalar(static_cast<double>(i + 1)), cv::FILLED);
  }
  const cv::Rect image_box(0, 0, grey.cols, grey.rows);
  constexpr int MARGIN = 3;  // px around the blob that anti-aliased edge pixels may fall in
  const cv::Mat margin_kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * MARGIN + 1, 2 * MARGIN + 1));
  for (std::size_t i = 0; i < contours.size(); ++i) {
    const cv::Rect bounds = cv::boundingRect(contours[i]);
    if (bounds.area() < options.min_area_px) continue;  // cheap first cut; the weighted area decides below
    const bool touches = bounds.x <= 0 || bounds.y <= 0 || bounds.x + bounds.width >= grey.cols ||
                         bounds.y + bounds.height >= grey.rows;
    if (options.ignore_border && touches) continue;
    const cv::Rect box = (bounds + cv::Size(2 * MARGIN, 2 * MARGIN) - cv::Point(MARGIN, MARGIN)) & image_box;
    // The blob grown by the margin, less what belongs to other blobs.
    const cv::Mat label_box = labels(box);
    cv::Mat own;
    cv::compare(label_box, cv::Scalar(static_cast<double>(i + 1)), own, cv::CMP_EQ);
    cv::Mat own_or_free;
    cv::compare(label_box, cv::Scalar(0), own_or_free, cv::CMP_EQ);
    cv::bitwise_or(own_or_free, own, own_or_free);
    cv::dilate(own, own, margin_kernel);
    cv::bitwise_and(own, own_or_free, own);

    Moments m = weighted_moments(grey(box), own, table, part);
    if (m.m00 < options.min_area_px) continue;
    m.cx += box.x;
    m.cy += box.y;
    const double mean = 0.5 * (m.mu20 + m.mu02);
    const double spread = std::sqrt(0.25 * (m.mu20 - m.mu02) * (m.mu20 - m.mu02) + m.mu11 * m.mu11);
    const double major = mean + spread;
    const double minor = std::max(mean - spread, 0.0);
    PartDetection d;
    d.x_px = m.cx;
    d.y_px = m.cy;
    d.area_px = m.m00;
    // A uniform rectangle of side L has variance L^2 / 12 along that side.
    d.length_px = std::sqrt(12.0 * major);
    d.width_px = std::sqrt(12.0 * minor);
    d.square = d.width_px <= 0 || d.length_px / d.width_px < options.square_ratio;
    if (d.square) {
      // The second moments of a square are the same in every direction; its fourth-order complex moment
      // turns four times as fast as the square and is real and negative when the edges lie along the axes.
      d.angle_deg = normalized_degrees((std::arg(m.c40) - std::numbers::pi) / 4.0 * 180.0 / std::numbers::pi, 90.0);
    } else {
      d.angle_deg = normalized_degrees(0.5 * std::atan2(2.0 * m.mu11, m.mu20 - m.mu02) * 180.0 / std::numbers::pi, 180.0);
    }
    d.contour.reserve(contours[i].size());
    for (const cv::Point& p : contours[i]) d.contour.push_back({p.x, p.y});
    out.push_back(std::move(d));
  }
  std::sort(out.begin(), out.end(), [](const PartDetection& a, const PartDetection& b) {
    return a.y_px != b.y_px ? a.y_px < b.y_px : a.x_px < b.x_px;
  });
  return out;
}

}  // namespace cellnet::vision
