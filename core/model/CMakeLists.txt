# afford::model — Lie-group math and the kinematic model: plain descriptions of robots and their
# semantics, the composite Model with per-thread Data, configurations, kinematics, the centre of
# mass, contact polygons and the builder that assembles parts. The bottom layer of core (see
# ../CMakeLists.txt): it sees no other Afford header. Links Eigen only.
add_library(afford_model SHARED
  src/math/se3.cpp
  src/math/statistics.cpp
  src/model/model.cpp
  src/model/configuration.cpp
  src/model/finger_joints.cpp
  src/model/kinematics.cpp
  src/model/center_of_mass.cpp
  src/model/builder.cpp
  src/model/contact_polygons.cpp
)
add_library(afford::model ALIAS afford_model)
target_include_directories(afford_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(afford_model PUBLIC Eigen3::Eigen PRIVATE afford::warnings)
target_link_options(afford_model PRIVATE ${AFFORD_LAYER_LINK_OPTIONS})
