# render: OSMesa offscreen rendering, cameras, figures, PNG output; vector plots (SVG, PDF via cairo).
# Only this library includes GL headers. -lOSMesa must come before any -lGL.
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(render STATIC ${RENDER_SOURCES})
target_link_libraries(render PUBLIC planner PRIVATE PkgConfig::OSMESA PkgConfig::LIBDEFLATE PkgConfig::CAIRO PNG::PNG)
target_compile_definitions(render PRIVATE GRASPCHECK_FONT_PATH="/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
