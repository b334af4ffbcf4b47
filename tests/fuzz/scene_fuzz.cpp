// libFuzzer target: scene files (YAML) read against a folder holding one small robot.
#include "afford/scene/scene_file.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool ready = [] {
    afford::fuzz::writeScratch(
        "arm.urdf",
        "<robot name=\"arm\"><link name=\"base\"><collision><geometry><box size=\"0.1 0.1 "
        "0.1\"/></geometry></collision></link><link name=\"tip\"/><joint name=\"j\" "
        "type=\"revolute\"><parent link=\"base\"/><child link=\"tip\"/><axis xyz=\"0 0 1\"/>"
        "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>");
    afford::fuzz::writeScratch(
        "arm.srdf",
        "<robot name=\"arm\"><gripper name=\"g\" clearance=\"0.01\"><position xyz=\"0 0 0\" "
        "rpy=\"0 0 0\"/><link name=\"tip\"/></gripper></robot>");
    return true;
  }();
  (void)ready;
  const std::string text(reinterpret_cast<const char*>(data), size);
  afford::fuzz::expectOnlyBadInput([&] {
    afford::SceneOptions options;
    afford::parseSceneString(text, "fuzz.yaml", afford::fuzz::scratch(), options);
  });
  return 0;
}
