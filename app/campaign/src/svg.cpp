#include "afford/campaign/svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace afford::campaign {

std::string xmlEscape(const std::string& s) {
  std::string r;
  for (char ch : s) {
    if (ch == '<')
      r += "&lt;";
    else if (ch == '>')
      r += "&gt;";
    else if (ch == '&')
      r += "&amp;";
    else
      r += ch;
  }
  return r;
}

void SvgDocument::rect(double x, double y, double w, double h, const std::string& fill,
                       const std::string& stroke) {
  body_ << "<rect x=\"" << x << "\" y=\"" << y << "\" width=\"" << w << "\" height=\"" << h
        << "\" fill=\"" << fill << "\" stroke=\"" << stroke << "\" stroke-width=\"1\"/>\n";
}

void SvgDocument::line(double x1, double y1, double x2, double y2, const std::string& stroke,
                       double width, bool dashed) {
  body_ << "<line x1=\"" << x1 << "\" y1=\"" << y1 << "\" x2=\"" << x2 << "\" y2=\"" << y2
        << "\" stroke=\"" << stroke << "\" stroke-width=\"" << width << "\""
        << (dashed ? " stroke-dasharray=\"4 3\"" : "") << "/>\n";
}

void SvgDocument::polyline(const std::vector<std::pair<double, double>>& points,
                           const std::string& stroke, double width) {
  body_ << "<polyline fill=\"none\" stroke=\"" << stroke << "\" stroke-width=\"" << width
        << "\" points=\"";
  for (const auto& [x, y] : points) body_ << x << ',' << y << ' ';
  body_ << "\"/>\n";
}

void SvgDocument::circle(double x, double y, double r, const std::string& fill, double opacity) {
  body_ << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\" fill=\"" << fill
        << "\" fill-opacity=\"" << opacity << "\"/>\n";
}

void SvgDocument::text(double x, double y, const std::string& s, double size,
                       const std::string& anchor, double rotate, const std::string& fill) {
  body_ << "<text x=\"" << x << "\" y=\"" << y << "\" font-size=\"" << size << "\" text-anchor=\""
        << anchor << "\" fill=\"" << fill << "\"";
  if (rotate != 0.0) body_ << " transform=\"rotate(" << rotate << ' ' << x << ' ' << y << ")\"";
  body_ << ">" << xmlEscape(s) << "</text>\n";
}

std::string SvgDocument::str() const {
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\"" << height_
      << "\" viewBox=\"0 0 " << width_ << ' ' << height_ << "\" font-family=\"sans-serif\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
      << body_.str() << "</svg>\n";
  return out.str();
}

void SvgDocument::save(const std::string& path) const {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  std::ofstream out(path);
  out << str();
  if (!out) throw std::runtime_error("cannot write the plot '" + path + "'");
}

namespace {
std::string mix(double t, int r0, int g0, int b0, int r1, int g1, int b1) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const auto channel = [t](int a, int b) { return static_cast<int>(std::lround(a + (b - a) * t)); };
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", channel(r0, r1), channel(g0, g1),
                channel(b0, b1));
  return buf;
}
}  // namespace

std::string blueRamp(double t) {
  return mix(t, 0xf7, 0xfb, 0xff, 0x08, 0x30, 0x6b);
}

std::string redRamp(double t) {
  return mix(t, 0xff, 0xf7, 0xbc, 0x99, 0x00, 0x0d);
}

std::string paletteColour(std::size_t i) {
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kColours[i % 10];
}

std::string formatNumber(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace afford::campaign
