# rtrace_core/tools: small Radiance-style tools (genbox, xform, pcompare, ...), one .cpp file each,
# and tools of several files, one folder each (rad2pov/).
file(GLOB TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${TOOL_SOURCES})
  get_filename_component(tool ${src} NAME_WE)
  add_executable(${tool} ${src})
  target_link_libraries(${tool} PRIVATE rtrace_core)
endforeach()
file(GLOB RAD2POV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rad2pov/*.cpp)
add_executable(rad2pov ${RAD2POV_SOURCES})
target_link_libraries(rad2pov PRIVATE rtrace_core)
