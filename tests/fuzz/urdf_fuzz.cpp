// libFuzzer target: URDF text through the importer and the model builder.
#include "afford/io/urdf.hpp"
#include "afford/model/builder.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  afford::fuzz::expectOnlyBadInput([&] {
    afford::ImportOptions options;
    options.useRosPackagePath = false;
    options.loadVisualMeshes = false;
    const afford::RobotDescription robot =
        afford::parseUrdfString(text, "fuzz.urdf", afford::fuzz::scratch(), options);
    for (afford::JointType root : {afford::JointType::Fixed, afford::JointType::Floating}) {
      afford::PartOptions part;
      part.rootJoint = root;
      afford::ModelBuilder().add("p", robot, nullptr, part).build();
    }
  });
  return 0;
}
