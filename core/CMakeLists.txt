# afford::core — cell description, math, kinematic model, import, collision. No Qt.
add_library(afford_core STATIC
  src/math/se3.cpp
  src/model/model.cpp
  src/model/configuration.cpp
  src/model/kinematics.cpp
  src/model/builder.cpp
  # io
  src/io/import_error.cpp
  src/io/xml_util.cpp
  src/io/package_resolver.cpp
  src/io/mesh_loader.cpp
  src/io/urdf.cpp
  src/io/srdf.cpp
  src/io/import.cpp
)
add_library(afford::core ALIAS afford_core)
target_include_directories(afford_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(afford_core
  PUBLIC Eigen3::Eigen
  PRIVATE afford::warnings)
# io
target_include_directories(afford_core PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(afford_core PRIVATE ${urdfdom_TARGETS} tinyxml2::tinyxml2 assimp::assimp)
