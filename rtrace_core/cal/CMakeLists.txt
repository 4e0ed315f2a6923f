# rtrace_core/cal: Radiance's function language (.cal files, expressions, ray variables, .dat data).
file(GLOB CAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(qsr_cal STATIC ${CAL_SOURCES})
target_include_directories(qsr_cal PUBLIC ${PROJECT_SOURCE_DIR})
# Uses the core's errors and transforms; the core links it in turn (a static-library cycle).
target_link_libraries(qsr_cal PUBLIC rtrace_core)
target_compile_definitions(qsr_cal PRIVATE QSR_LIB_DIR="${PROJECT_SOURCE_DIR}/lib")
