// SPDX-License-Identifier: Apache-2.0
#pragma once
/// @file What the part detector finds and how it is tuned; plain types, no OpenCV, so the command line
/// and the plugin's callers need no OpenCV headers.

#include <optional>
#include <vector>

namespace cellnet::vision {

/// Which pixels belong to parts.
enum class Polarity {
  AUTO,    ///< the class of the threshold with fewer pixels (parts cover less of the image than the table)
  BRIGHT,  ///< parts are brighter than the table
  DARK,    ///< parts are darker than the table
};

/// How the detector separates parts from the table.
struct DetectorOptions {
  std::optional<double> threshold;  ///< fixed grey level 0..255; Otsu's threshold when not set
  Polarity polarity = Polarity::AUTO;
  double min_area_px = 50;          ///< blobs smaller than this (noise, dust) are ignored
  /// Grey levels by which parts must differ from the table; below it the image holds no part (Otsu's
  /// threshold would split a bare table's noise into blobs).
  double min_contrast = 25;
  /// Parts whose long and short side differ by less than this ratio are treated as squares (see Part::square).
  double square_ratio = 1.1;
  bool ignore_border = true;        ///< blobs touching the image border are cut off: their pose is unknown
};

/// A pixel of a part's outline.
struct OutlinePoint {
  int x = 0;
  int y = 0;
};

/// One part seen in an image. Pixel coordinates: x right, y down, the top-left pixel's centre is (0, 0).
struct PartDetection {
  double x_px = 0;          ///< centre (intensity-weighted centroid, sub-pixel)
  double y_px = 0;
  /// Angle of the long edge from +x towards +y, in [0, 180). For a square part (`square`) the long edge is
  /// undefined: the angle is then that of an edge, in [0, 90).
  double angle_deg = 0;
  double length_px = 0;     ///< long side of the equivalent rectangle (from the second moments)
  double width_px = 0;      ///< short side
  double area_px = 0;       ///< area of the blob
  bool square = false;      ///< sides within DetectorOptions::square_ratio of each other
  std::vector<OutlinePoint> contour;  ///< the blob's outer contour, every boundary pixel in order
};

/// Parts in one image, in the order of their centre's y, then x (reading order).
using PartDetections = std::vector<PartDetection>;

}  // namespace cellnet::vision
