# Benchmarks (not tests): cmake -DPOLYCUBE_BUILD_BENCHMARKS=ON
get_filename_component(POLYCUBE_BENCH_SHARED_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(POLYCUBE_BENCH_SHARED_DIR "${POLYCUBE_BENCH_SHARED_DIR_DEFAULT}" CACHE PATH "Folder holding data/meshes")

add_executable(bench_graph_cut bench_graph_cut.cpp)
target_link_libraries(bench_graph_cut PRIVATE Polycube)
target_compile_definitions(bench_graph_cut PRIVATE POLYCUBE_SHARED_DIR="${POLYCUBE_BENCH_SHARED_DIR}")

# Energy weighting study (issue 4): bench/weighting_study.cpp, results in bench/RESULTS.md
add_executable(weighting_study weighting_study.cpp)
target_link_libraries(weighting_study PRIVATE Polycube)
