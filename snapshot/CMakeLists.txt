# snapshot: the rasterised preview and guide images (OpenGL 4.5 core through OSMesa, headless).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(SNAP_EXR REQUIRED IMPORTED_TARGET OpenEXR)
pkg_check_modules(SNAP_PNG REQUIRED IMPORTED_TARGET libpng)

# Formats other than RGBE, EXR and PNG go through OpenImageIO in a module loaded on demand: this
# OpenImageIO's dependencies take ~0.2 s to load, more than a whole preview (oiio_writer.h).
add_library(snapshot_oiio MODULE oiio_writer.cpp)
set_target_properties(snapshot_oiio PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(snapshot_oiio PRIVATE ${CMAKE_SOURCE_DIR})
target_compile_definitions(snapshot_oiio PRIVATE QSR_VERSION="${PROJECT_VERSION}")
target_link_libraries(snapshot_oiio PRIVATE OpenImageIO::OpenImageIO)

add_library(snapshot_lib STATIC gl_context.cpp tessellate.cpp lights.cpp raster.cpp raster_upload.cpp raster_shadows.cpp raster_reflections.cpp raster_passes.cpp edges.cpp outputs.cpp snapshot.cpp)
# OpenImageIO is for the tests (they read what snapshot writes); the tool itself never calls it.
target_link_libraries(snapshot_lib PUBLIC rtrace_core PkgConfig::OSMESA PkgConfig::SNAP_EXR PkgConfig::SNAP_PNG
                      ${CMAKE_DL_LIBS} OpenImageIO::OpenImageIO)
add_dependencies(snapshot_lib snapshot_oiio)

add_executable(snapshot main.cpp)
target_link_libraries(snapshot PRIVATE snapshot_lib)
target_link_options(snapshot PRIVATE "LINKER:--as-needed")
