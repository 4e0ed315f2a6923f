# tests/fuzz: libFuzzer targets (configure with -DQSR_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++).
foreach(f scene_fuzz picture_fuzz cal_fuzz dat_fuzz octree_fuzz font_fuzz)
  add_executable(${f} ${f}.cpp)
  target_link_libraries(${f} PRIVATE rtrace_core)
  target_link_options(${f} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
