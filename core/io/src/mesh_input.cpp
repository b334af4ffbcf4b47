#include "mesh_input.hpp"

#include <assimp/MemoryIOWrapper.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "afford/io/input_limits.hpp"

namespace afford::io {
namespace {

bool startsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// assimp reads PLY keywords and the magic "ply" in any case; so does the check before it.
bool equalsNoCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

std::string_view skipSpace(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\n')) ++i;
  if (startsWith(s.substr(i), "\xEF\xBB\xBF")) return skipSpace(s.substr(i + 3));  // UTF-8 BOM
  return s.substr(i);
}

struct Refusal {
  const std::string& name;
  const SourceLocation& where;
  [[noreturn]] void operator()(const std::string& message) const {
    SourceLocation at = where;
    if (at.file.empty()) at.file = name;
    throw ImportError(at, "mesh file '" + name + "' " + message);
  }
};

std::size_t plyTypeSize(std::string_view word) {
  std::string type(word);
  for (char& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 1;
}

bool isPlyType(std::string_view word) {
  for (const char* t :
       {"char", "uchar", "short", "ushort", "int", "uint", "float", "double", "int8", "uint8",
        "int16", "uint16", "int32", "uint32", "float32", "float64"})
    if (equalsNoCase(word, t)) return true;
  return false;
}

// A header statement must have one of PLY's forms, in printable ASCII, before assimp reads it:
// assimp reads malformed ones in its own way (a mangled element line made it read a count of
// 10^8 that no check had seen: afford_fuzz_mesh), so what it reads must be what we checked.
void checkPlyStatement(const std::vector<std::string_view>& words, int line,
                       const Refusal& refuse) {
  const std::string at = "line " + std::to_string(line) + ": ";
  const std::string_view key = words[0];
  if (equalsNoCase(key, "comment") || equalsNoCase(key, "obj_info")) return;
  for (std::string_view w : words)
    for (char c : w)
      if (static_cast<unsigned char>(c) > '~')
        refuse(at + "the PLY header holds a byte outside printable ASCII; only comments may");
  const auto bad = [&](const std::string& form) {
    refuse(at + "a PLY header statement must read '" + form + "'");
  };
  if (equalsNoCase(key, "format")) {
    if (words.size() != 3 ||
        !(equalsNoCase(words[1], "ascii") || equalsNoCase(words[1], "binary_little_endian") ||
          equalsNoCase(words[1], "binary_big_endian")))
      bad("format ascii|binary_little_endian|binary_big_endian VERSION");
  } else if (equalsNoCase(key, "element")) {
    if (words.size() != 3) bad("element NAME COUNT");
  } else if (equalsNoCase(key, "property")) {
    const bool list = words.size() > 1 && equalsNoCase(words[1], "list");
    if (list ? words.size() != 5 || !isPlyType(words[2]) || !isPlyType(words[3])
             : words.size() != 3 || !isPlyType(words[1]))
      bad("property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME");
  } else if (!equalsNoCase(key, "ply") && !equalsNoCase(key, "end_header")) {
    refuse(at + "'" + std::string(key) +
           "' is not a PLY header keyword (format, element, property, comment, obj_info)");
  }
}

// Each element of a PLY body takes at least one byte per property in a binary file (its list
// count or its value) and two characters per property in an ASCII file ("0 "): a header
// claiming more elements than the body can hold is refused before assimp reserves them.
void checkPly(std::string_view bytes, const Refusal& refuse) {
  const std::size_t end = bytes.find("end_header");
  if (end == std::string_view::npos) refuse("is a PLY file without 'end_header'");
  std::size_t body = bytes.find('\n', end);
  body = body == std::string_view::npos ? bytes.size() : body + 1;
  const std::uint64_t available = bytes.size() - body;
  const std::uint64_t maxCount = inputLimits().maxMeshVertices;
  bool ascii = false;
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t minBytes = 0;
    int line = 0;
  };
  std::vector<Element> elements;
  int line = 0;
  std::size_t pos = 0;
  while (pos < end) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos || eol > end) eol = end;
    std::string_view l = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line;
    // assimp reads the header as tokens, not lines: a keyword glued to the number before it
    // ("1.0element") or following other words on a line starts a statement of its own.
    std::vector<std::string_view> tokens;
    // Any control byte separates tokens as a space does (assimp skips them alike).
    const auto separates = [](char c) { return static_cast<unsigned char>(c) <= ' '; };
    for (std::size_t i = 0; i < l.size();) {
      while (i < l.size() && separates(l[i])) ++i;
      std::size_t j = i;
      while (j < l.size() && !separates(l[j])) ++j;
      std::string_view t = l.substr(i, j - i);
      std::size_t number = 0;
      while (number < t.size() && (std::isdigit(static_cast<unsigned char>(t[number])) ||
                                   t[number] == '.' || t[number] == '-' || t[number] == '+'))
        ++number;
      if (number > 0 && number < t.size() && std::isalpha(static_cast<unsigned char>(t[number]))) {
        tokens.push_back(t.substr(0, number));
        t = t.substr(number);
      }
      if (!t.empty()) tokens.push_back(t);
      i = j;
    }
    const auto isKeyword = [](std::string_view w) {
      return equalsNoCase(w, "element") || equalsNoCase(w, "property") ||
             equalsNoCase(w, "format") || equalsNoCase(w, "end_header");
    };
    for (std::size_t first = 0; first < tokens.size();) {
      std::size_t last = first + 1;
      const bool comment =
          equalsNoCase(tokens[first], "comment") || equalsNoCase(tokens[first], "obj_info");
      while (last < tokens.size() && (comment || !isKeyword(tokens[last]))) ++last;
      const std::vector<std::string_view> words(tokens.begin() + first, tokens.begin() + last);
      first = last;
      checkPlyStatement(words, line, refuse);
      if (equalsNoCase(words[0], "format") && words.size() > 1)
        ascii = equalsNoCase(words[1], "ascii");
      if (equalsNoCase(words[0], "element")) {
        Element e;
        e.line = line;
        e.name = words.size() > 1 ? std::string(words[1]) : std::string();
        if (words.size() < 3)
          refuse("line " + std::to_string(line) + ": PLY element without a count");
        const auto [p, ec] =
            std::from_chars(words[2].data(), words[2].data() + words[2].size(), e.count);
        if (ec != std::errc() || p != words[2].data() + words[2].size())
          refuse("line " + std::to_string(line) + ": PLY element count '" + std::string(words[2]) +
                 "' is not a non-negative integer");
        elements.push_back(e);
      } else if (equalsNoCase(words[0], "property") && !elements.empty()) {
        const bool list = words.size() > 1 && equalsNoCase(words[1], "list");
        const std::size_t size = ascii ? 2
                                       : plyTypeSize(words.size() > 2 && list ? words[2]
                                                     : words.size() > 1       ? words[1]
                                                                              : "");
        elements.back().minBytes += size;
      }
    }
  }
  std::uint64_t needed = 0;
  for (const Element& e : elements) {
    const std::string at = "line " + std::to_string(e.line) + ": PLY element '" + e.name +
                           "' claims " + std::to_string(e.count);
    if (e.count > maxCount)
      refuse(at + ", above the limit of " + limitText(maxCount, "AFFORD_MAX_MESH_VERTICES"));
    const std::uint64_t each = std::max<std::uint64_t>(e.minBytes, 1);
    needed += e.count * each;  // both factors are bounded: no overflow
    if (needed > available)
      refuse(at + " but the file holds only " + std::to_string(available) +
             " bytes after its header; the header is wrong or the file is truncated");
  }
}

void checkBinaryStl(std::string_view bytes, const Refusal& refuse) {
  if (bytes.size() < 84) return;  // assimp refuses a short file itself
  std::uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, sizeof count);
  const std::uint64_t needed = 84 + std::uint64_t{count} * 50;
  if (needed > bytes.size())
    refuse("is a binary STL claiming " + std::to_string(count) + " triangles (" +
           std::to_string(needed) + " bytes) but has " + std::to_string(bytes.size()) +
           " bytes; the file is truncated or not an STL file");
  if (std::uint64_t{count} * 3 > inputLimits().maxMeshVertices)
    refuse("holds " + std::to_string(count) + " triangles, above the limit of " +
           limitText(inputLimits().maxMeshVertices / 3, "AFFORD_MAX_MESH_VERTICES (vertices)"));
}

// Element nesting of XML, counted on the bytes: comments, CDATA, processing instructions,
// declarations and quoted attribute values are skipped.
void checkXmlDepth(std::string_view s, const Refusal& refuse) {
  const std::size_t maxDepth = inputLimits().maxMeshDepth;
  std::size_t depth = 0;
  int line = 1;
  std::size_t i = 0;
  const auto skipTo = [&](std::string_view end) {
    const std::size_t k = s.find(end, i);
    const std::size_t stop = k == std::string_view::npos ? s.size() : k + end.size();
    for (; i < stop; ++i) line += s[i] == '\n';
  };
  while (i < s.size()) {
    if (s[i] == '\n') ++line;
    if (s[i] != '<') {
      ++i;
      continue;
    }
    const std::string_view rest = s.substr(i);
    if (startsWith(rest, "<!--")) {
      skipTo("-->");
    } else if (startsWith(rest, "<![CDATA[")) {
      skipTo("]]>");
    } else if (startsWith(rest, "<?")) {
      skipTo("?>");
    } else if (startsWith(rest, "<!")) {
      skipTo(">");
    } else if (startsWith(rest, "</")) {
      if (depth > 0) --depth;
      skipTo(">");
    } else {
      // A start tag: find its end outside quoted values; "/>" closes it at once.
      char quote = 0;
      std::size_t k = i + 1;
      for (; k < s.size(); ++k) {
        if (s[k] == '\n') ++line;
        if (quote) {
          if (s[k] == quote) quote = 0;
        } else if (s[k] == '"' || s[k] == '\'') {
          quote = s[k];
        } else if (s[k] == '>') {
          break;
        }
      }
      const bool empty = k < s.size() && k > i && s[k - 1] == '/';
      if (!empty && ++depth > maxDepth)
        refuse("line " + std::to_string(line) + ": XML elements nested deeper than the limit of " +
               limitText(maxDepth, "AFFORD_MAX_MESH_DEPTH"));
      i = k + 1;
    }
  }
}

// COLLADA number lists (<p>, <vcount>, <v>, <h>, <int_array>, <float_array>, <bool_array>) hold
// numbers and white space only. assimp 5.2 reads them with a number parser that does not
// advance over any other character: one letter in a <p> made it push indices until memory ran
// out (found by afford_fuzz_mesh). Each list's text is checked before assimp reads it; float
// lists may also spell NaN and infinity as exporters do ("nan", "INF", "1.#QNAN0", "-1.#IND").
void checkColladaNumberLists(std::string_view s, const Refusal& refuse) {
  struct List {
    std::string_view tag;
    std::string_view allowed;  // besides white space and digits
  };
  static constexpr List kLists[] = {{"p", "+-"},
                                    {"vcount", "+-"},
                                    {"v", "+-"},
                                    {"h", "+-"},
                                    {"int_array", "+-"},
                                    {"float_array", "+-.eEnNaAiIfFtTyYqQdD#"},
                                    {"bool_array", "trueTRUEfalsFALS"}};
  for (std::size_t i = s.find('<'); i != std::string_view::npos; i = s.find('<', i + 1)) {
    const std::string_view rest = s.substr(i + 1);
    for (const List& list : kLists) {
      if (!startsWith(rest, list.tag)) continue;
      const std::size_t after = list.tag.size();
      if (after >= rest.size() ||
          !(rest[after] == '>' || rest[after] == ' ' || rest[after] == '\t' ||
            rest[after] == '\n' || rest[after] == '\r'))
        continue;
      const std::size_t open = s.find('>', i);
      if (open == std::string_view::npos || s[open - 1] == '/') break;
      const std::size_t close = s.find('<', open);
      const std::size_t end = close == std::string_view::npos ? s.size() : close;
      for (std::size_t k = open + 1; k < end; ++k) {
        const char c = s[k];
        if (std::isdigit(static_cast<unsigned char>(c)) || c == ' ' || c == '\t' || c == '\n' ||
            c == '\r' || list.allowed.find(c) != std::string_view::npos)
          continue;
        const int line = 1 + static_cast<int>(std::count(s.begin(), s.begin() + k, '\n'));
        std::string shown = std::isprint(static_cast<unsigned char>(c))
                                ? std::string("'") + c + "'"
                                : "byte " + std::to_string(static_cast<unsigned char>(c));
        refuse("line " + std::to_string(line) + ": the COLLADA list <" + std::string(list.tag) +
               "> holds " + shown + ", which is not part of a number; it must hold numbers " +
               "separated by white space only");
      }
      break;
    }
  }
}

// Array/object nesting of JSON, counted on the bytes outside strings.
void checkJsonDepth(std::string_view s, const Refusal& refuse) {
  const std::size_t maxDepth = inputLimits().maxMeshDepth;
  std::size_t depth = 0;
  bool inString = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (inString) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > maxDepth)
        refuse("has JSON nested deeper than the limit of " +
               limitText(maxDepth, "AFFORD_MAX_MESH_DEPTH"));
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

}  // namespace

std::string meshExtension(const std::string& name) {
  const std::size_t slash = name.find_last_of('/');
  const std::size_t dot = name.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string e = name.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

void checkMeshBytes(const std::string& bytes, const std::string& name, const std::string& extension,
                    const SourceLocation& where) {
  const Refusal refuse{name, where};
  const std::string_view s(bytes);
  const std::string_view text = skipSpace(s);
  if (equalsNoCase(s.substr(0, 3), "ply") || extension == "ply") {
    checkPly(s, refuse);
  } else if (startsWith(text, "<")) {
    checkXmlDepth(text, refuse);
    checkColladaNumberLists(text, refuse);
  } else if (startsWith(text, "{") || startsWith(text, "[")) {
    checkJsonDepth(text, refuse);
  } else if (startsWith(s, "glTF") && s.size() >= 20) {
    // Binary glTF: a 12-byte header, then the JSON chunk (length, type, bytes).
    std::uint32_t length = 0;
    std::memcpy(&length, s.data() + 12, sizeof length);
    checkJsonDepth(s.substr(20, length), refuse);
  } else if (extension == "stl" && !startsWith(text, "solid")) {
    checkBinaryStl(s, refuse);
  }
}

CheckedIOSystem::CheckedIOSystem(std::string mainPath, const std::string& mainBytes,
                                 bool allowFiles)
    : mainPath_(std::move(mainPath)), mainBytes_(mainBytes), allowFiles_(allowFiles) {}

bool CheckedIOSystem::Exists(const char* file) const {
  if (file == mainPath_) return true;
  if (!allowFiles_) return false;
  struct stat st {};
  return ::stat(file, &st) == 0 && S_ISREG(st.st_mode);
}

Assimp::IOStream* CheckedIOSystem::Open(const char* file, const char* mode) {
  if (std::strchr(mode, 'w') || std::strchr(mode, 'a') || std::strchr(mode, '+')) return nullptr;
  const auto stream = [](const std::string& bytes) {
    return new Assimp::MemoryIOStream(reinterpret_cast<const std::uint8_t*>(bytes.data()),
                                      bytes.size());
  };
  if (file == mainPath_) return stream(mainBytes_);
  if (!allowFiles_) return nullptr;
  // A file the mesh names is checked like the mesh; a refused one is, for assimp, absent.
  try {
    std::string bytes = readInputFile(file, "mesh");
    checkMeshBytes(bytes, file, meshExtension(file), SourceLocation());
    extraFiles_.push_back(std::move(bytes));
  } catch (const ImportError&) {
    return nullptr;
  }
  return stream(extraFiles_.back());
}

void CheckedIOSystem::Close(Assimp::IOStream* stream) {
  delete stream;
}

}  // namespace afford::io
