#include "xml_util.hpp"

#include <tinyxml2.h>

#include <charconv>
#include <cmath>

#include "afford/io/value_check.hpp"

namespace afford::xml {

namespace {
std::string one(const tinyxml2::XMLElement* e) {
  std::string s = std::string("<") + e->Name();
  if (const char* n = e->Attribute("name"))
    s += std::string(" name=\"") + (io::nameProblem(n) ? io::printableName(n) : n) + "\"";
  return s + ">";
}
}  // namespace

std::string describe(const tinyxml2::XMLElement* e) {
  std::string s = one(e);
  for (const tinyxml2::XMLNode* p = e->Parent(); p; p = p->Parent()) {
    const tinyxml2::XMLElement* pe = p->ToElement();
    if (!pe || !pe->Parent() || !pe->Parent()->ToElement()) break;  // stop below the root
    s = one(pe) + " " + s;
  }
  return s;
}

SourceLocation at(const std::string& file, const tinyxml2::XMLElement* e) {
  return SourceLocation{file, e ? e->GetLineNum() : 0, e ? describe(e) : std::string()};
}

std::vector<double> parseNumbers(const std::string& text, const SourceLocation& where,
                                 const std::string& what) {
  std::vector<double> out;
  std::size_t i = 0;
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (i < text.size()) {
    while (i < text.size() && space(text[i])) ++i;
    if (i >= text.size()) break;
    std::size_t j = i;
    while (j < text.size() && !space(text[j])) ++j;
    const std::string token = text.substr(i, j - i);
    const char* b = token.c_str();
    if (*b == '+') ++b;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(b, token.c_str() + token.size(), v);
    if (ec != std::errc() || ptr != token.c_str() + token.size())
      throw ImportError(where, what + " '" + text + "': '" + token +
                                   "' is not a number; write decimal numbers separated by spaces");
    if (!std::isfinite(v))
      throw ImportError(where, what + " '" + text + "': '" + token + "' is " +
                                   (std::isnan(v) ? "NaN" : "infinite") +
                                   "; every value must be a finite number");
    out.push_back(v);
    i = j;
  }
  return out;
}

std::vector<double> parseNumbers(const std::string& text, std::size_t count,
                                 const SourceLocation& where, const std::string& what) {
  std::vector<double> v = parseNumbers(text, where, what);
  if (v.size() != count)
    throw ImportError(where, what + " '" + text + "' has " + std::to_string(v.size()) + " number" +
                                 (v.size() == 1 ? "" : "s") + ", expected " +
                                 std::to_string(count));
  return v;
}

std::string formatNumber(double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::to_string(v);
}

void parseDocument(tinyxml2::XMLDocument& doc, const std::string& text, const std::string& file) {
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    const char* detail = doc.ErrorStr();
    throw ImportError(SourceLocation{file, doc.ErrorLineNum(), ""},
                      std::string("malformed XML: ") + (detail ? detail : doc.ErrorName()) +
                          "; fix the XML syntax (unclosed tag, stray character, bad quote)");
  }
}

std::string requiredAttribute(const std::string& file, const tinyxml2::XMLElement* e,
                              const char* attr) {
  const char* v = e->Attribute(attr);
  if (!v || !*v)
    throw ImportError(at(file, e), std::string("missing required attribute '") + attr + "'; add " +
                                       attr + "=\"...\"");
  return v;
}

}  // namespace afford::xml

namespace afford::xml {

std::string requiredName(const std::string& file, const tinyxml2::XMLElement* e, const char* attr) {
  std::string v = requiredAttribute(file, e, attr);
  if (const auto problem = io::nameProblem(v))
    throw ImportError(at(file, e), std::string("attribute ") + attr + " '" + io::printableName(v) +
                                       "' has " + *problem +
                                       "; names must be UTF-8 text without control characters");
  return v;
}

}  // namespace afford::xml
