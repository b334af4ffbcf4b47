// libFuzzer target: SRDF text through the reader and onto a two-link robot.
#include "afford/io/srdf.hpp"
#include "afford/io/urdf.hpp"
#include "afford/model/builder.hpp"
#include "fuzz_support.hpp"

namespace {
const afford::RobotDescription& robot() {
  static const afford::RobotDescription r = afford::parseUrdfString(
      "<robot name=\"r\"><link name=\"base\"/><link name=\"tip\"/><joint name=\"j\" "
      "type=\"revolute\"><parent link=\"base\"/><child link=\"tip\"/><axis xyz=\"0 0 1\"/>"
      "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>",
      "robot.urdf", ".");
  return r;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  afford::fuzz::expectOnlyBadInput([&] {
    const afford::SemanticDescription semantics = afford::parseSrdfString(text, "fuzz.srdf");
    afford::ModelBuilder().add("p", robot(), &semantics).build();
  });
  return 0;
}
