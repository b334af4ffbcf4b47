#include "mesh_input.hpp"

#include <assimp/MemoryIOWrapper.h>
#include <sys/stat.h>

#include <cctype>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "afford/io/input_limits.hpp"
#include "mesh_format_checks.hpp"

namespace afford::io {
namespace {

using namespace mesh_checks;

std::string_view skipSpace(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r' || s[i] == '\n')) ++i;
  if (startsWith(s.substr(i), "\xEF\xBB\xBF")) return skipSpace(s.substr(i + 3));  // UTF-8 BOM
  return s.substr(i);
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
  // assimp tries the extension's importer, then every importer whose signature it finds (the
  // COLLADA token anywhere in the first 200 bytes): each check runs when its format could be
  // read, by extension or by content, not only the first that matches (a .glb holding COLLADA
  // after a control byte was read as COLLADA unchecked: mesh fuzz target).
  std::string head(s.substr(0, 1024));
  for (char& c : head) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (startsWith(head, "ply") || extension == "ply") checkPly(s, refuse);
  if (startsWith(head, "off") || extension == "off") checkOff(s, refuse);
  const std::size_t markup = s.find('<');
  if (markup != std::string_view::npos &&
      (startsWith(text, "<") || head.find("<collada") != std::string::npos ||
       head.find("<?xml") != std::string::npos)) {
    checkXmlDepth(s.substr(markup), refuse);
    checkColladaNumberLists(s.substr(markup), refuse);
  }
  if (startsWith(text, "{") || startsWith(text, "[") || extension == "gltf")
    checkJson(text, refuse);
  if (startsWith(s, "glTF")) checkGlb(s, refuse);
  if (extension == "stl" && !startsWith(text, "solid")) checkBinaryStl(s, refuse);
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