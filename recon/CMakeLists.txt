# recon: nconv and the image metrics; the maths lives in the `recon` library the tests reach.
# OpenImageIO (push-pull, G-buffers, other formats, Yee) comes through the core's qsr_oiio module,
# loaded only when a run needs it (rtrace_core/image_oiio.h), so that no tool pays its start-up.

# The filter's inner loops are where nconv's time goes; -O3 vectorizes them.
set_source_files_properties(filter.cpp PROPERTIES COMPILE_OPTIONS "-O3")
set_source_files_properties(domain_transform.cpp PROPERTIES COMPILE_OPTIONS "-O3")
add_library(recon STATIC filter.cpp domain_transform.cpp nconv.cpp image_io.cpp metrics.cpp flip.cpp sampling.cpp)
target_include_directories(recon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(recon PUBLIC qsr_selective rtrace_core Threads::Threads)

foreach(tool nconv imgcmp sparsify)
  add_executable(${tool} tools/${tool}.cpp)
  target_link_libraries(${tool} PRIVATE recon)
endforeach()
