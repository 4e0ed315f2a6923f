# qsrpict: the rpict-compatible front end over the selective stage (selective/).
add_executable(qsrpict main.cpp checks.cpp header.cpp options.cpp output.cpp report.cpp stats_line.cpp)
target_link_libraries(qsrpict PRIVATE qsr_selective rtrace_core)
