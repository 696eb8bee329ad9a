add_executable(bench_normals bench_normals.cpp)
target_link_libraries(bench_normals PRIVATE wrinkle::wrinkle benchmark::benchmark wrinkle_flags)
add_executable(bench_subdivision bench_subdivision.cpp)
target_link_libraries(bench_subdivision PRIVATE wrinkle::wrinkle OpenSubdiv::osdCPU benchmark::benchmark wrinkle_flags)
