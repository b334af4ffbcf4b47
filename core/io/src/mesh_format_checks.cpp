#include "mesh_format_checks.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <vector>

#include <nlohmann/json.hpp>

#include "afford/io/input_limits.hpp"

namespace afford::io::mesh_checks {
namespace {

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

}  // namespace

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
  // assimp 5.2 looped for ever over the body of a header without elements (mesh fuzz target);
  // a mesh needs its vertices anyway.
  const bool hasVertices = std::any_of(elements.begin(), elements.end(), [](const Element& e) {
    return equalsNoCase(e.name, "vertex") && e.count > 0 && e.minBytes > 0;
  });
  if (!hasVertices)
    refuse("has a PLY header without a 'vertex' element of at least one vertex and property");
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

// OFF is text: "[ST][C][N][4][n]OFF", [dimension], the vertex, face and edge counts,
// then one line per vertex and one per face ("k i1 … ik"). assimp 5.2 reads it without checking
// what it reads: a face of zero indices, a missing line, a line past its 4,096-byte buffer or a
// comment in the body become faces that abort it later (found by afford_fuzz_mesh), and faces of
// more than 9 indices are dropped without a word. So the whole file is read here first, by the
// same tokens assimp reads, and refused at the first line that is not what the header says.
void checkOff(std::string_view s, const Refusal& refuse) {
  constexpr std::size_t kAssimpLineBuffer = 4095;
  constexpr unsigned kAssimpMaxFaceIndices = 9;
  int line = 1;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\n') ++line;
    if (c < ' ' && c != '\n' && c != '\r' && c != '\t')
      refuse("line " + std::to_string(line) + ": byte " + std::to_string(c) +
             " in an OFF file, which is text (assimp reads no binary OFF)");
  }
  line = 1;
  std::size_t pos = 0;
  const auto at = [&] { return "line " + std::to_string(line) + ": "; };
  // Skips white space, line ends and whole comment lines, as assimp does between header tokens.
  const auto skipToToken = [&] {
    while (pos < s.size()) {
      if (s[pos] == '\n') {
        ++line;
        ++pos;
      } else if (s[pos] == ' ' || s[pos] == '\t' || s[pos] == '\r') {
        ++pos;
      } else if (s[pos] == '#') {
        while (pos < s.size() && s[pos] != '\n') ++pos;
      } else {
        break;
      }
    }
  };
  const auto token = [&] {
    skipToToken();
    const std::size_t start = pos;
    while (pos < s.size() && s[pos] != ' ' && s[pos] != '\t' && s[pos] != '\r' && s[pos] != '\n')
      ++pos;
    return s.substr(start, pos - start);
  };
  const auto count = [&](std::string_view word, const char* what) {
    std::uint64_t n = 0;
    const auto [p, ec] = std::from_chars(word.data(), word.data() + word.size(), n);
    if (word.empty() || ec != std::errc() || p != word.data() + word.size())
      refuse(at() + "the OFF " + what + " '" + std::string(word) +
             "' is not a non-negative integer");
    return n;
  };
  std::string_view first = token();
  const std::size_t off = first.size() >= 3 ? first.size() - 3 : 0;
  unsigned dimensions = 3;
  unsigned extra = 0;  // numbers a vertex line needs besides its coordinates
  if (first.size() >= 3 && first.substr(off) == "OFF") {
    std::string_view prefix = first.substr(0, off);
    const auto take = [&](std::string_view flag) {
      if (!startsWith(prefix, flag)) return false;
      prefix.remove_prefix(flag.size());
      return true;
    };
    const bool texture = take("ST"), colours = take("C"), normals = take("N"),
               homogeneous = take("4"), dimension = take("n");
    (void)colours;  // optional on each line: 1 to 4 numbers
    if (!prefix.empty())
      refuse(at() + "'" + std::string(first) + "' is not an OFF header ([ST][C][N][4][n]OFF)");
    extra = (texture ? 2 : 0) + (normals ? 3 : 0) + (homogeneous ? 1 : 0);
    if (dimension) {
      const std::uint64_t d = count(token(), "dimension");
      if (d < 1 || d > 3) refuse(at() + "an OFF dimension must be 1, 2 or 3");
      dimensions = static_cast<unsigned>(d);
    }
    first = token();
  } else {
    // OFF allows the counts without the word, but assimp 5.2 then takes a leading 'C', 'N', '4'
    // or 'n' of the vertex count for a header flag and reads other counts.
    refuse(at() + "an OFF file must start with its header word (OFF, COFF, NOFF, STOFF, 4OFF, " +
           "nOFF and their combinations), not '" + std::string(first.substr(0, 40)) + "'");
  }
  const std::uint64_t vertices = count(first, "vertex count");
  const std::uint64_t faces = count(token(), "face count");
  count(token(), "edge count");
  const std::uint64_t limit = inputLimits().maxMeshVertices;
  if (vertices == 0 || faces == 0) refuse(at() + "an OFF mesh needs vertices and faces");
  if (vertices > limit || faces > limit)
    refuse(at() + "the OFF header claims " + std::to_string(vertices) + " vertices and " +
           std::to_string(faces) + " faces, above the limit of " +
           limitText(limit, "AFFORD_MAX_MESH_VERTICES"));
  // Each body line holds at least one number and its line end: a header claiming more lines
  // than the bytes left is refused before anything is read.
  if (vertices + faces > (s.size() - pos) / 2 + 1)
    refuse(at() + "the OFF header claims " + std::to_string(vertices) + " vertices and " +
           std::to_string(faces) + " faces but the file holds only " +
           std::to_string(s.size() - pos) + " bytes after it; the file is truncated");
  skipToToken();
  std::vector<std::string_view> words;
  const auto nextLine = [&](const char* what, std::uint64_t index) {
    while (pos < s.size() && (s[pos] == '\n' || s[pos] == '\r')) line += s[pos++] == '\n';
    if (pos >= s.size())
      refuse("ends after " + std::to_string(index) + " " + what +
             " lines; its OFF header claims more (the header is wrong or the file truncated)");
    std::size_t end = pos;
    while (end < s.size() && s[end] != '\n' && s[end] != '\r') ++end;
    const std::string_view text = s.substr(pos, end - pos);
    pos = end;
    if (text.size() > kAssimpLineBuffer)
      refuse(at() + "an OFF line of " + std::to_string(text.size()) +
             " bytes, longer than assimp's limit of " + std::to_string(kAssimpLineBuffer));
    const std::string_view data = text.substr(0, text.find('#'));
    words.clear();
    for (std::size_t i = 0; i < data.size();) {
      while (i < data.size() && (data[i] == ' ' || data[i] == '\t')) ++i;
      std::size_t j = i;
      while (j < data.size() && data[j] != ' ' && data[j] != '\t') ++j;
      if (j > i) words.push_back(data.substr(i, j - i));
      i = j;
    }
    if (words.empty())
      refuse(at() + "an OFF " + what + " line without numbers (assimp reads a comment or blank " +
             "line in the body as data)");
  };
  const unsigned needed = dimensions + extra;
  for (std::uint64_t v = 0; v < vertices; ++v) {
    nextLine("vertex", v);
    if (words.size() < needed)
      refuse(at() + "OFF vertex " + std::to_string(v) + " has " + std::to_string(words.size()) +
             " numbers; the header asks for " + std::to_string(needed));
    for (std::string_view w : words) {
      if (startsWith(w, "+")) w.remove_prefix(1);
      double x = 0;
      const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), x);
      if (ec != std::errc() || p != w.data() + w.size())
        refuse(at() + "OFF vertex " + std::to_string(v) + " holds '" + std::string(w) +
               "', which is not a number");
    }
  }
  for (std::uint64_t f = 0; f < faces; ++f) {
    nextLine("face", f);
    const std::uint64_t k = count(words[0], "face size");
    if (k < 1 || k > kAssimpMaxFaceIndices)
      refuse(at() + "OFF face " + std::to_string(f) + " has " + std::to_string(k) +
             " indices; assimp reads faces of 1 to " + std::to_string(kAssimpMaxFaceIndices) +
             " (split larger polygons)");
    if (words.size() < k + 1)
      refuse(at() + "OFF face " + std::to_string(f) + " names " + std::to_string(words.size() - 1) +
             " of its " + std::to_string(k) + " indices");
    for (std::uint64_t m = 1; m <= k; ++m)
      if (count(words[m], "vertex index") >= vertices)
        refuse(at() + "OFF face " + std::to_string(f) + " names vertex " + std::string(words[m]) +
               " of " + std::to_string(vertices));
  }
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

void checkJson(std::string_view s, const Refusal& refuse) {
  checkJsonDepth(s, refuse);
  if (nlohmann::json::accept(s.begin(), s.end())) return;
  // Only the position of the error is wanted: parse again with a SAX that builds nothing
  // (a DOM parse may meet a number out of range before the syntax error, and throw that).
  struct Position : nlohmann::json_sax<nlohmann::json> {
    std::size_t byte = 0;
    bool null() override { return true; }
    bool boolean(bool) override { return true; }
    bool number_integer(number_integer_t) override { return true; }
    bool number_unsigned(number_unsigned_t) override { return true; }
    bool number_float(number_float_t, const string_t&) override { return true; }
    bool string(string_t&) override { return true; }
    bool binary(binary_t&) override { return true; }
    bool start_object(std::size_t) override { return true; }
    bool key(string_t&) override { return true; }
    bool end_object() override { return true; }
    bool start_array(std::size_t) override { return true; }
    bool end_array() override { return true; }
    bool parse_error(std::size_t position, const std::string&,
                     const nlohmann::detail::exception&) override {
      byte = position;
      return false;
    }
  } position;
  nlohmann::json::sax_parse(s.begin(), s.end(), &position);
  const std::size_t at = position.byte > 0 ? position.byte - 1 : 0;
  const int line =
      1 + static_cast<int>(std::count(s.begin(), s.begin() + std::min(at, s.size()), '\n'));
  refuse("line " + std::to_string(line) + ": the glTF JSON does not parse (byte " +
         std::to_string(at + 1) + "); a glTF file must be JSON");
}

// Binary glTF 2.0: a 12-byte header (magic, version 2, total length), then chunks (length, type,
// bytes), the first one JSON. assimp 5.2 trusts these fields: a 40-byte file with another
// version made it read past its buffer (mesh fuzz target). Every field is checked here first.
void checkGlb(std::string_view s, const Refusal& refuse) {
  const auto word = [&](std::size_t at) {
    std::uint32_t w = 0;
    std::memcpy(&w, s.data() + at, sizeof w);
    return w;
  };
  if (s.size() < 20)
    refuse("is a binary glTF of " + std::to_string(s.size()) + " bytes, too short");
  if (word(4) != 2)
    refuse("is a binary glTF of version " + std::to_string(word(4)) +
           "; Afford reads glTF 2.0 (convert older files with a glTF tool)");
  if (word(8) != s.size())
    refuse("is a binary glTF whose header gives " + std::to_string(word(8)) +
           " bytes but the file has " + std::to_string(s.size()) + "; it is truncated or damaged");
  constexpr std::uint32_t kJson = 0x4E4F534A;  // "JSON", little-endian
  for (std::size_t at = 12, index = 0; at < s.size(); ++index) {
    if (s.size() - at < 8)
      refuse("is a binary glTF with " + std::to_string(s.size() - at) +
             " bytes after its last chunk, too few for a chunk header");
    const std::uint64_t length = word(at);
    if (length > s.size() - at - 8)
      refuse("is a binary glTF whose chunk " + std::to_string(index) + " claims " +
             std::to_string(length) + " bytes where " + std::to_string(s.size() - at - 8) +
             " remain");
    if (index == 0) {
      if (word(at + 4) != kJson) refuse("is a binary glTF whose first chunk is not its JSON");
      checkJson(s.substr(at + 8, length), refuse);
    }
    at += 8 + length;
  }
}

}  // namespace afford::io::mesh_checks
