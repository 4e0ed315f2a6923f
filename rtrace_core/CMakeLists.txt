# rtrace_core: the library every qsr tool links (scene, geometry, shading, view, pictures).
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rtrace_core STATIC ${CORE_SOURCES})
target_include_directories(rtrace_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(rtrace_core PUBLIC Threads::Threads ${CMAKE_DL_LIBS})
# The function language, a part of its own (rtrace_core/cal).
add_subdirectory(cal)
target_link_libraries(rtrace_core PUBLIC qsr_cal)
# The OpenImageIO module that image_file.cpp loads on demand (formats beyond Radiance and PNM).
add_subdirectory(oiio)
add_dependencies(rtrace_core qsr_oiio)
target_compile_definitions(rtrace_core PRIVATE QSR_OIIO_MODULE="$<TARGET_FILE:qsr_oiio>")
target_compile_definitions(rtrace_core PUBLIC QSR_VERSION="${PROJECT_VERSION}")
add_subdirectory(tools)
