/// @file xml_util.hpp
/// Internal helpers shared by the URDF and SRDF readers: element descriptions for messages and
/// strict number parsing (finite doubles only, C locale). Private to core/io/src.
#pragma once

#include <string>
#include <vector>

#include "afford/io/import_error.hpp"

namespace tinyxml2 {
class XMLElement;
class XMLDocument;
}  // namespace tinyxml2

namespace afford::xml {

/// `<tag name="x">` (or `<tag>`), preceded by its ancestors below the document root, e.g.
/// `<link name="base"> <collision> <geometry> <mesh>`.
std::string describe(const tinyxml2::XMLElement* e);
SourceLocation at(const std::string& file, const tinyxml2::XMLElement* e);

/// Splits on whitespace and parses each token as a finite double; `what` names the value in
/// messages. Throws ImportError at `where` for an unparsable token, NaN or infinity.
std::vector<double> parseNumbers(const std::string& text, const SourceLocation& where,
                                 const std::string& what);
/// parseNumbers with an exact count (count > 0).
std::vector<double> parseNumbers(const std::string& text, std::size_t count,
                                 const SourceLocation& where, const std::string& what);

/// Shortest round-trip text of a number (for messages).
std::string formatNumber(double v);

/// The attribute's value; throws ImportError at the element when it is missing or empty.
std::string requiredAttribute(const std::string& file, const tinyxml2::XMLElement* e,
                              const char* attr);

/// requiredAttribute for a name: also refuses a value that is not valid UTF-8 or holds a
/// control character (names end up in JSON output and messages).
std::string requiredName(const std::string& file, const tinyxml2::XMLElement* e, const char* attr);

/// Parses the document, throwing ImportError with tinyxml2's line for malformed XML.
void parseDocument(tinyxml2::XMLDocument& doc, const std::string& text, const std::string& file);

}  // namespace afford::xml
