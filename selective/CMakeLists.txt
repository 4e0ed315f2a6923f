# selective: the paper's selective stage as a library (plans over a guide, the sparse picture,
# ambient anchors, refinement, the corners fill), linked by qsrpict and the tests.
add_library(qsr_selective STATIC
  adaptive_plan.cpp
  anchor_store.cpp
  corners.cpp
  edge_count.cpp
  external.cpp
  guide.cpp
  plan.cpp
  plan_header.cpp
  plan_picture_rows.cpp
  plan_pictures.cpp
  plan_render.cpp
  plan_stream.cpp
  refine.cpp
  refine_bands.cpp
  sampling_plan.cpp
  sparse_ambient.cpp
  stage.cpp
  timed_ambient.cpp
  trace_guide.cpp)
target_include_directories(qsr_selective PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(qsr_selective PUBLIC rtrace_core ${CMAKE_DL_LIBS})
