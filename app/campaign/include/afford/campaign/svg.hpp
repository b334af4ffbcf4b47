/// @file svg.hpp
/// A small SVG writer for the plots Afford draws itself (campaign reports, the transition-
/// probability sweep benchmark): rectangles, lines, polylines, circles and text on a white
/// page, and the colour ramps and palette the plots share.
///
/// Thread safety: an SvgDocument is used by one thread at a time.
#pragma once

#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace afford::campaign {

/// `s` with &, < and > escaped for XML text.
std::string xmlEscape(const std::string& s);

class SvgDocument {
 public:
  SvgDocument(double width, double height) : width_(width), height_(height) {}
  double width() const { return width_; }
  double height() const { return height_; }

  void rect(double x, double y, double w, double h, const std::string& fill,
            const std::string& stroke = "#ffffff");
  void line(double x1, double y1, double x2, double y2, const std::string& stroke,
            double width = 1.0, bool dashed = false);
  /// A polyline through `points` (x, y), not filled.
  void polyline(const std::vector<std::pair<double, double>>& points, const std::string& stroke,
                double width = 1.5);
  void circle(double x, double y, double r, const std::string& fill, double opacity = 1.0);
  /// `anchor`: start, middle or end; `rotate` in degrees about (x, y).
  void text(double x, double y, const std::string& s, double size = 12,
            const std::string& anchor = "middle", double rotate = 0.0,
            const std::string& fill = "#000000");
  /// The whole document.
  std::string str() const;
  /// Writes str() to `path`, creating its folder; throws std::runtime_error naming the file
  /// when it cannot be written.
  void save(const std::string& path) const;

 private:
  double width_, height_;
  std::ostringstream body_;
};

/// t in [0, 1] (clamped; NaN as 0) → a light-to-dark blue ramp, "#rrggbb".
std::string blueRamp(double t);
/// t in [0, 1] → a light-yellow-to-dark-red ramp (for failure ratios).
std::string redRamp(double t);
/// The i-th colour of a palette of distinguishable line colours (cycles after ten).
std::string paletteColour(std::size_t i);
/// Text of `v` by a printf format ("%.2f").
std::string formatNumber(const char* format, double v);

}  // namespace afford::campaign
