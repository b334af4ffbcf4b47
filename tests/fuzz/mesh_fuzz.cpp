// libFuzzer target: mesh bytes through assimp and the mesh checks. The first byte picks the
// name's extension (the format assimp tries first); the rest is the file.
#include "afford/io/mesh_loader.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {"stl", "dae", "obj", "ply", "gltf", "glb", "off"};
  const std::string name =
      std::string("fuzz.") + kExtensions[data[0] % (sizeof kExtensions / sizeof *kExtensions)];
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  afford::fuzz::expectOnlyBadInput([&] { afford::loadMeshFromMemory(bytes, name); });
  return 0;
}
