# qsrpict: the rpict-compatible front end over the selective stage.
add_executable(qsrpict main.cpp)
target_link_libraries(qsrpict PRIVATE qsr_selective rtrace_core)
