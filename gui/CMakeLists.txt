# afford::render — the OpenSceneGraph scene of a Model and an offscreen OSMesa renderer. No Qt.
#
# Two static libraries:
#  - afford_render_scene (afford::render_scene): the scene builder and camera fit, OSG only.
#    The studio's viewport links this one: it must not get OSMesa's GL symbols.
#  - afford_render (afford::render): the OSMesa renderer, PNG output, snapshots and contact
#    sheets. Static on purpose: the GL dispatch in src/offscreen_renderer.cpp needs OSMesa to
#    be a direct dependency of the executable (ahead of libGL, which libosg pulls in).
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgDB osgUtil osgViewer osgText)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(ZLIB REQUIRED)

add_library(afford_render_scene STATIC
  render/src/scene.cpp
  render/src/camera.cpp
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
