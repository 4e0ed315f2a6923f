# recon: nconv and the image metrics; the maths lives in the `recon` library the tests reach.
# (rtrace_core/oiio/CMakeLists.txt makes OpenImageIO's imported target usable on Debian 12.)

# The maths, free of OpenImageIO: everything it needs from OIIO goes through oiio_api(). Compiled
# once, into both libraries below. The filter's inner loops are where nconv's time goes; -O3
# vectorizes them.
set_source_files_properties(filter.cpp PROPERTIES COMPILE_OPTIONS "-O3")
add_library(recon_objects OBJECT filter.cpp nconv.cpp image_io.cpp metrics.cpp flip.cpp sampling.cpp)
target_include_directories(recon_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(recon_objects PUBLIC qsr_selective rtrace_core Threads::Threads)

# `recon`: the maths with OpenImageIO bound in directly (tests, imgcmp, sparsify).
add_library(recon STATIC $<TARGET_OBJECTS:recon_objects> oiio_bridge.cpp oiio_direct.cpp)
target_include_directories(recon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(recon PUBLIC qsr_selective rtrace_core OpenImageIO::OpenImageIO Threads::Threads)

# `recon_core`: the maths alone, for nconv, which binds OIIO lazily (tools/oiio_lazy.cpp).
add_library(recon_core STATIC $<TARGET_OBJECTS:recon_objects>)
target_include_directories(recon_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(recon_core PUBLIC qsr_selective rtrace_core Threads::Threads)

# The same binding as a module that nconv loads only when a run needs it: loading OIIO's
# libraries costs ~0.2 s, ten times nconv's whole budget for a 512x512 picture.
add_library(recon_oiio MODULE oiio_bridge.cpp)
target_include_directories(recon_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(recon_oiio PRIVATE OpenImageIO::OpenImageIO)
target_link_options(recon_oiio PRIVATE -Wl,--no-undefined)
set_target_properties(recon_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_executable(nconv tools/nconv.cpp tools/oiio_lazy.cpp)
target_link_libraries(nconv PRIVATE recon_core ${CMAKE_DL_LIBS})
add_dependencies(nconv recon_oiio)
foreach(tool imgcmp sparsify)
  add_executable(${tool} tools/${tool}.cpp)
  target_link_libraries(${tool} PRIVATE recon)
endforeach()
