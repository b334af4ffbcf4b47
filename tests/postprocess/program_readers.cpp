#include "program_readers.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace afford::test {

namespace {

std::vector<double> numbers(const std::string& list) {
  std::vector<double> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::stod(item));
  return out;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    const auto b = line.find_first_not_of(" \t");
    out.push_back(b == std::string::npos ? std::string() : line.substr(b));
  }
  return out;
}

double fromController(double value, bool prismatic) {
  return prismatic ? value / 1000.0 : value * std::numbers::pi / 180.0;
}

void addHeader(ReadProgram& out, const std::string& comment) {
  out.header += comment + "\n";
}

}  // namespace

std::string toString(const IoAction& a) {
  std::ostringstream os;
  os << (a.kind == IoAction::Kind::Output ? "set " : "wait ") << a.channel;
  if (a.kind == IoAction::Kind::Output) os << " = " << a.value;
  return os.str();
}

ReadProgram readUrScript(const std::string& text) {
  static const std::regex servo(R"(^servoj\(\[([^\]]*)\], *[^,]*, *[^,]*, *([0-9.]+),.*\)$)");
  static const std::regex move(R"(^movej\(\[([^\]]*)\](.*)\)$)");
  static const std::regex moveTime(R"(t=([0-9.]+))");
  static const std::regex out(
      R"(^set_(standard|configurable|tool)_digital_out\((\d+), (True|False)\)$)");
  static const std::regex wait(R"(^while not get_standard_digital_in\((\d+)\):$)");
  static const std::regex sleep(R"(^sleep\(([0-9.]+)\)$)");
  ReadProgram p;
  double time = 0.0;
  bool started = false;
  std::smatch m;
  for (const std::string& line : lines(text)) {
    if (line.rfind("#", 0) == 0) {
      if (!started) addHeader(p, line.substr(1));
      continue;
    }
    if (line.rfind("def ", 0) == 0 || line.empty()) continue;
    started = true;
    if (std::regex_match(line, m, servo)) {
      time += std::stod(m[2]);
      p.positions.push_back(numbers(m[1]));
      p.times.push_back(time);
    } else if (std::regex_match(line, m, move)) {
      const std::string rest = m[2];
      std::smatch t;
      if (std::regex_search(rest, t, moveTime)) time += std::stod(t[1]);
      p.positions.push_back(numbers(m[1]));
      p.times.push_back(time);
    } else if (std::regex_match(line, m, out)) {
      p.io.push_back({IoAction::Kind::Output, std::string(m[1]) + " " + std::string(m[2]),
                      m[3] == "True" ? 1.0 : 0.0});
    } else if (std::regex_match(line, m, wait)) {
      p.io.push_back({IoAction::Kind::Wait, "in " + std::string(m[1]), 1.0});
    } else if (std::regex_match(line, m, sleep)) {
      time += std::stod(m[1]);
    } else if (line.rfind("afford_", 0) != 0 && line != "sync()" && line != "end" &&
               line.rfind("stopj(", 0) != 0) {
      throw std::runtime_error("URScript reader: unexpected line '" + line + "'");
    }
  }
  return p;
}

ReadProgram readRapid(const std::string& text, const std::vector<bool>& prismatic) {
  static const std::regex target(R"(^CONST jointtarget (\w+) := \[\[([^\]]*)\],\[([^\]]*)\]\];$)");
  static const std::regex move(
      R"(^MoveAbsJ (\w+)\\NoEOffs, v\d+(\\T:=([0-9.]+))?, (fine|z\d+), \w+;$)");
  static const std::regex setdo(R"(^SetDO (\w+), (\d);$)");
  static const std::regex waitdi(R"(^WaitDI (\w+), 1;$)");
  static const std::regex waittime(R"(^WaitTime ([0-9.]+);$)");
  std::map<std::string, std::vector<double>> targets;
  ReadProgram p;
  double time = 0.0;
  bool started = false;
  std::smatch m;
  for (const std::string& line : lines(text)) {
    if (line.rfind("!", 0) == 0) {
      if (!started) addHeader(p, line.substr(1));
      continue;
    }
    if (line.empty() || line.rfind("MODULE ", 0) == 0 || line == "PROC main()" ||
        line == "ENDPROC" || line == "ENDMODULE")
      continue;
    started = true;
    if (std::regex_match(line, m, target)) {
      std::vector<double> axes = numbers(m[2]), external = numbers(m[3]);
      axes.insert(axes.end(), external.begin(), external.end());
      axes.resize(prismatic.size());
      for (std::size_t j = 0; j < axes.size(); ++j) axes[j] = fromController(axes[j], prismatic[j]);
      targets[m[1]] = axes;
    } else if (std::regex_match(line, m, move)) {
      if (m[3].matched) time += std::stod(m[3]);
      p.positions.push_back(targets.at(m[1]));
      p.times.push_back(time);
    } else if (std::regex_match(line, m, setdo)) {
      p.io.push_back({IoAction::Kind::Output, m[1], std::stod(m[2])});
    } else if (std::regex_match(line, m, waitdi)) {
      p.io.push_back({IoAction::Kind::Wait, m[1], 1.0});
    } else if (std::regex_match(line, m, waittime)) {
      time += std::stod(m[1]);
    } else {
      throw std::runtime_error("RAPID reader: unexpected line '" + line + "'");
    }
  }
  return p;
}

ReadProgram readKrl(const std::string& src, const std::string& dat,
                    const std::vector<bool>& prismatic) {
  static const std::regex decl(R"(^DECL E6AXIS (\w+)=\{([^}]*)\}$)");
  static const std::regex axis(R"((A|E)(\d) (-?[0-9.]+))");
  std::map<std::string, std::vector<double>> points;
  for (const std::string& line : lines(dat)) {
    std::smatch m;
    if (!std::regex_match(line, m, decl)) continue;
    const std::string body = m[2];
    std::vector<double> values;
    for (auto it = std::sregex_iterator(body.begin(), body.end(), axis);
         it != std::sregex_iterator(); ++it)
      values.push_back(std::stod((*it)[3]));
    values.resize(prismatic.size());
    for (std::size_t j = 0; j < values.size(); ++j)
      values[j] = fromController(values[j], prismatic[j]);
    points[m[1]] = values;
  }
  static const std::regex move(R"(^(SPTP|PTP) (\w+)( C_PTP)?$)");
  static const std::regex out(R"(^\$OUT\[(\d+)\]=(TRUE|FALSE)$)");
  static const std::regex wait(R"(^WAIT FOR \$IN\[(\d+)\]$)");
  static const std::regex waitSec(R"(^WAIT SEC ([0-9.]+)$)");
  ReadProgram p;
  bool started = false;
  std::smatch m;
  for (const std::string& line : lines(src)) {
    if (line.rfind(";", 0) == 0) {
      if (!started && line.rfind(";FOLD", 0) != 0) addHeader(p, line.substr(1));
      continue;
    }
    if (line.empty() || line[0] == '&' || line.rfind("DEF ", 0) == 0 || line == "END" ||
        line == "SPLINE" || line == "ENDSPLINE" || line.rfind("BAS ", 0) == 0 ||
        line.rfind("$VEL_AXIS", 0) == 0 || line.rfind("$APO", 0) == 0)
      continue;
    started = true;
    if (std::regex_match(line, m, move)) {
      p.positions.push_back(points.at(m[2]));
    } else if (std::regex_match(line, m, out)) {
      p.io.push_back(
          {IoAction::Kind::Output, "$OUT[" + std::string(m[1]) + "]", m[2] == "TRUE" ? 1.0 : 0.0});
    } else if (std::regex_match(line, m, wait)) {
      p.io.push_back({IoAction::Kind::Wait, "$IN[" + std::string(m[1]) + "]", 1.0});
    } else if (!std::regex_match(line, m, waitSec)) {
      throw std::runtime_error("KRL reader: unexpected line '" + line + "'");
    }
  }
  return p;
}

ReadProgram readJointTrajectory(const std::string& yaml, const std::string& io) {
  ReadProgram p;
  for (const std::string& line : lines(yaml))
    if (line.rfind("#", 0) == 0) addHeader(p, line.substr(1));
  const YAML::Node doc = YAML::Load(yaml);
  for (const YAML::Node& point : doc["points"]) {
    p.positions.push_back(point["positions"].as<std::vector<double>>());
    p.times.push_back(point["time_from_start"]["sec"].as<double>() +
                      1e-9 * point["time_from_start"]["nanosec"].as<double>());
  }
  for (const YAML::Node& step : YAML::Load(io)["steps"]) {
    if (step["command"])
      p.io.push_back(
          {IoAction::Kind::Output, step["command"].as<std::string>(), step["value"].as<double>()});
    else if (step["signal"])
      p.io.push_back({IoAction::Kind::Output, step["signal"].as<std::string>(), 1.0});
    else if (step["wait"])
      p.io.push_back({IoAction::Kind::Wait, step["wait"].as<std::string>(), 1.0});
  }
  return p;
}

namespace {
// Per-joint distance of q from segment k of `line` (closest point in joint space).
double toSegment(const std::vector<double>& q, const std::vector<std::vector<double>>& line,
                 std::size_t k) {
  const auto& a = line[k];
  const auto& b = line[std::min(k + 1, line.size() - 1)];
  double dot = 0.0, len2 = 0.0;
  for (std::size_t j = 0; j < q.size(); ++j) {
    dot += (q[j] - a[j]) * (b[j] - a[j]);
    len2 += (b[j] - a[j]) * (b[j] - a[j]);
  }
  const double s = len2 > 0.0 ? std::clamp(dot / len2, 0.0, 1.0) : 0.0;
  double worst = 0.0;
  for (std::size_t j = 0; j < q.size(); ++j)
    worst = std::max(worst, std::abs(q[j] - (a[j] + s * (b[j] - a[j]))));
  return worst;
}
}  // namespace

double pathDeviation(const std::vector<std::vector<double>>& a,
                     const std::vector<std::vector<double>>& b, double tolerance) {
  if (a.empty() || b.empty()) return std::numeric_limits<double>::infinity();
  constexpr std::size_t kAhead = 20000;
  double worst = 0.0;
  std::size_t from = 0;
  for (const auto& q : a) {
    // The earliest segment ahead within the tolerance, then the closest of it and the next two;
    // when there is none, the closest one ahead, which fails the check.
    double best = std::numeric_limits<double>::infinity();
    std::size_t at = from;
    const std::size_t last = std::min(b.size(), from + kAhead);
    for (std::size_t k = from; k < last; ++k) {
      const double d = toSegment(q, b, k);
      if (d < best) {
        best = d;
        at = k;
      }
      if (d <= tolerance) {
        // The closest of it and the next two (not further: a robot standing still repeats a
        // configuration it reaches again later).
        for (std::size_t n = k + 1; n < std::min(last, k + 3); ++n)
          if (const double dn = toSegment(q, b, n); dn < best) {
            best = dn;
            at = n;
          }
        break;
      }
    }
    worst = std::max(worst, best);
    if (best <= tolerance) from = at;
  }
  return worst;
}

}  // namespace afford::test
