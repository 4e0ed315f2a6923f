# snapshot: the rasterised preview and guide images (OpenGL 4.5 core through OSMesa, headless).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(SNAP_EXR REQUIRED IMPORTED_TARGET OpenEXR)
pkg_check_modules(SNAP_PNG REQUIRED IMPORTED_TARGET libpng)

# Formats other than RGBE, EXR, PNG, PGM and PFM go through the core's OpenImageIO module
# (rtrace_core/oiio), loaded on demand: this OpenImageIO's dependencies take ~0.2 s to load, more
# than a whole preview.
add_library(snapshot_lib STATIC gl_context.cpp tessellate.cpp lights.cpp raster.cpp raster_upload.cpp raster_shadows.cpp raster_reflections.cpp raster_passes.cpp edges.cpp outputs.cpp pattern_mean.cpp placed.cpp snapshot.cpp)
# OpenImageIO is for the tests (they read what snapshot writes); the tool itself never calls it.
target_link_libraries(snapshot_lib PUBLIC rtrace_core PkgConfig::OSMESA PkgConfig::SNAP_EXR PkgConfig::SNAP_PNG
                      ${CMAKE_DL_LIBS} OpenImageIO::OpenImageIO)

add_executable(snapshot main.cpp)
target_link_libraries(snapshot PRIVATE snapshot_lib)
target_link_options(snapshot PRIVATE "LINKER:--as-needed")
