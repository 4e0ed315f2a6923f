# rtrace_core/oiio: OpenImageIO behind a small C interface, as a module loaded only when an image
# format of its own is asked for. Linking OIIO itself would cost every tool about 0.3 s and 130 MB
# at start-up (Debian's OIIO pulls in some 250 libraries: OpenCV, ffmpeg, OpenVDB, DCMTK...).
# Debian 12's OIIO CMake config lists /usr/include/opencv4, which is not installed and not needed:
# drop it so that CMake accepts the imported target (here once, for every part that uses it).
get_target_property(_oiio_alias OpenImageIO::OpenImageIO ALIASED_TARGET)
if(NOT _oiio_alias)
  foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
    get_target_property(_dirs OpenImageIO::OpenImageIO ${_prop})
    if(_dirs)
      list(FILTER _dirs EXCLUDE REGEX "opencv4")
      set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${_prop} "${_dirs}")
    endif()
  endforeach()
endif()
add_library(qsr_oiio MODULE oiio_module.cpp)
target_link_libraries(qsr_oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(qsr_oiio PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
