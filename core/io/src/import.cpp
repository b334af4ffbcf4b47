#include "afford/io/import.hpp"

namespace afford {

PartDescription loadPart(const std::filesystem::path& urdfPath,
                         const std::optional<std::filesystem::path>& srdfPath,
                         const ImportOptions& options) {
  PartDescription part;
  part.robot = loadUrdfFile(urdfPath, options);
  if (srdfPath) part.semantics = loadSrdfFile(*srdfPath);
  return part;
}

}  // namespace afford
