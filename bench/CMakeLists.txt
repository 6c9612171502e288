add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE omninav::sim benchmark::benchmark omninav_warnings)
