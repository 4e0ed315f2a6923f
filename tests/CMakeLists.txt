# tests: Catch2 unit tests (one binary per part) and command-line tests (tests/cli/*.sh).
find_package(Catch2 REQUIRED)
include(Catch)
add_library(qsr_catch_main OBJECT catch_main.cpp)
target_link_libraries(qsr_catch_main PUBLIC Catch2::Catch2)

# One test binary per part, from tests/<part>/*_test.cpp, so a part's tests build alone.
function(qsr_test_binary part)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/*_test.cpp)
  if(srcs)
    add_executable(${part}_tests ${srcs} $<TARGET_OBJECTS:qsr_catch_main>)
    target_link_libraries(${part}_tests PRIVATE Catch2::Catch2 ${ARGN})
    target_include_directories(${part}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}) # scene_helpers.h
    target_compile_definitions(${part}_tests PRIVATE
      QSR_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
      QSR_BUILD_DIR="${CMAKE_BINARY_DIR}"
      QSR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    catch_discover_tests(${part}_tests TEST_PREFIX "${part}: " PROPERTIES TIMEOUT 300)
  endif()
endfunction()

qsr_test_binary(core rtrace_core)
qsr_test_binary(cal qsr_cal rtrace_core)
# Some core tests run the tools themselves.
add_dependencies(core_tests qsrpict genbox xform pcompare)
qsr_test_binary(selective qsr_selective rtrace_core)
if(TARGET recon)
  qsr_test_binary(recon recon rtrace_core)
endif()
if(TARGET snapshot_lib)
  qsr_test_binary(snapshot snapshot_lib rtrace_core)
endif()

# Command-line tests: each script runs real tools; they get the build and data folders.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(t ${cli_tests})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME "cli: ${name}" COMMAND bash ${t})
  set_tests_properties("cli: ${name}" PROPERTIES TIMEOUT 300
    ENVIRONMENT "QSR_BIN=${CMAKE_BINARY_DIR}/bin;QSR_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;QSR_SRC=${CMAKE_SOURCE_DIR}")
endforeach()
# The farm tests exit 77 where Slurm, munge or GNU parallel is missing: ctest shows them Skipped.
foreach(t farm_parallel farm_slurm)
  set_tests_properties("cli: ${t}" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)
endforeach()
# The fuzz test first builds the core again with clang and sanitizers: minutes on two cores.
set_tests_properties("cli: fuzz_brief" PROPERTIES TIMEOUT 900)
# The streamed selective render reads a 400 MB guide several times over: minutes on a loaded machine.
set_tests_properties("cli: selective_stream" PROPERTIES TIMEOUT 600)
