add_executable(bench_normals bench_normals.cpp)
target_link_libraries(bench_normals PRIVATE wrinkle::wrinkle benchmark::benchmark wrinkle_flags)
