# afford::core — cell description, math, kinematic model, import, collision. No Qt.
add_library(afford_core STATIC
  src/math/se3.cpp
  src/model/model.cpp
  src/model/configuration.cpp
  src/model/kinematics.cpp
  src/model/builder.cpp
  # constraints
  src/constraints/function.cpp
  src/constraints/functions.cpp
  src/constraints/constraint.cpp
  src/constraints/solver.cpp
  src/constraints/continuity.cpp
)
add_library(afford::core ALIAS afford_core)
target_include_directories(afford_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(afford_core
  PUBLIC Eigen3::Eigen
  PRIVATE afford::warnings)
