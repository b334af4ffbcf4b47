# afford::io — reading what users give: URDF (urdfdom, with a tinyxml2 pre-scan for line
# numbers), SRDF with HPP's annotations and its writer (tinyxml2), meshes (assimp), package://
# resolution, the value checks and input limits every reader applies, and typed YAML reads.
# Above afford::model (it builds descriptions), below the algorithms of afford::core (see
# ../CMakeLists.txt): it sees only its own and the model's headers.
add_library(afford_io SHARED
  src/import_error.cpp
  src/xml_util.cpp
  src/value_check.cpp
  src/input_limits.cpp
  src/mesh_format_checks.cpp
  src/mesh_input.cpp
  src/package_resolver.cpp
  src/mesh_loader.cpp
  src/urdf.cpp
  src/srdf.cpp
  src/import.cpp
  src/srdf_writer.cpp
  src/yaml_reader.cpp
)
add_library(afford::io ALIAS afford_io)
target_include_directories(afford_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(afford_io PRIVATE ${urdfdom_INCLUDE_DIRS})
# yaml_reader.hpp takes YAML::Node: its users compile against yaml-cpp.
target_link_libraries(afford_io
  PUBLIC afford::model yaml-cpp
  PRIVATE afford::warnings ${urdfdom_TARGETS} tinyxml2::tinyxml2 assimp::assimp
          nlohmann_json::nlohmann_json)
target_link_options(afford_io PRIVATE ${AFFORD_LAYER_LINK_OPTIONS})
