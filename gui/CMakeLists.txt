# afford::render — the OpenSceneGraph scene of a Model and an offscreen OSMesa renderer. No Qt.
#
# Two static libraries:
#  - afford_render_scene (afford::render_scene): the scene builder, camera fit, picking,
#    colliding pairs and the gizmo, OSG only.
#    The studio's viewport links this one: it must not get OSMesa's GL symbols.
#  - afford_render (afford::render): the OSMesa renderer, PNG output, snapshots and contact
#    sheets. Static on purpose: the GL dispatch in src/offscreen_renderer.cpp needs OSMesa to
#    be a direct dependency of the executable (ahead of libGL, which libosg pulls in).
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgDB osgUtil osgViewer osgText osgGA)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(ZLIB REQUIRED)

add_library(afford_render_scene STATIC
  render/src/scene.cpp
  render/src/camera.cpp
  render/src/picking.cpp
  render/src/collisions.cpp
  render/src/gizmo.cpp
)
add_library(afford::render_scene ALIAS afford_render_scene)
target_include_directories(afford_render_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render/include)
target_include_directories(afford_render_scene SYSTEM PUBLIC ${OPENSCENEGRAPH_INCLUDE_DIRS})
target_link_libraries(afford_render_scene PUBLIC afford::core ${OSG_LIBRARIES} ${OSGUTIL_LIBRARIES}
  PRIVATE afford::warnings)

add_library(afford_render STATIC
  render/src/offscreen_renderer.cpp
  render/src/image.cpp
  render/src/snapshot.cpp
)
add_library(afford::render ALIAS afford_render)
# OSMesa is a direct dependency of every executable that links this (the renderer calls it),
# one level above libGL (a dependency of libosg): its gl* are found first.
target_link_libraries(afford_render PUBLIC afford::render_scene PkgConfig::OSMESA
  ${OSGVIEWER_LIBRARIES} ${OSGTEXT_LIBRARIES} ${OSGDB_LIBRARIES} ${OSG_LIBRARIES}
  ${CMAKE_DL_LIBS} PRIVATE ZLIB::ZLIB afford::warnings)

# afford::gui — the studio's widgets, panels and document adapter (Qt 6) over afford::editor. With the render
# targets, the only Qt code of the project (besides the studio executable).
#
# The viewport has two back-ends that cannot share a process (viewport.hpp, docs/render.md):
# each executable links afford::gui and exactly one of afford::gui_opengl (QOpenGLWidget + OSG,
# libGL) and afford::gui_software (afford::render's OSMesa renderer into a QImage).
find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets OpenGLWidgets)
pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc libcgraph)

add_library(afford_gui STATIC
  include/afford/gui/studio_document.hpp
  include/afford/gui/viewport.hpp
  include/afford/gui/main_window.hpp
  src/panels.hpp
  src/studio_document.cpp
  src/viewport.cpp
  src/inspector.cpp
  src/task_panel.cpp
  src/task_collision_box.cpp
  src/graph_panel.cpp
  src/solve_panels.cpp
  src/import_dialog.cpp
  src/export_program_dialog.hpp
  src/export_program_dialog.cpp
  src/main_window.cpp
  src/main_window_files.cpp
  src/main_window_view.cpp
  src/main_window_tree.cpp
)
add_library(afford::gui ALIAS afford_gui)
set_target_properties(afford_gui PROPERTIES AUTOMOC ON)
target_include_directories(afford_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(afford_gui PUBLIC afford::render_scene afford::editor afford::session Qt6::Widgets
  PRIVATE PkgConfig::GVC afford::warnings)

# Object libraries: their createViewport() must be in the executable whatever the link order.
add_library(afford_gui_opengl OBJECT src/opengl_viewport.cpp)
add_library(afford::gui_opengl ALIAS afford_gui_opengl)
target_link_libraries(afford_gui_opengl PUBLIC afford::gui Qt6::OpenGLWidgets
  ${OSGVIEWER_LIBRARIES} ${OSGGA_LIBRARIES} ${OSGDB_LIBRARIES} PRIVATE afford::warnings)

add_library(afford_gui_software OBJECT src/software_viewport.cpp)
add_library(afford::gui_software ALIAS afford_gui_software)
# afford::render first: libOSMesa then precedes the libGL/libOpenGL that Qt6::Gui brings on the
# link line, so its gl* are found first (OffscreenRenderer checks it at run time).
target_link_libraries(afford_gui_software PUBLIC afford::render afford::gui PRIVATE afford::warnings)
