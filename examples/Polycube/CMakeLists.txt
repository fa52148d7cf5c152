# Examples: one per public entry point. Data in examples/data.
add_executable(label_faces_example label_faces_example.cpp)
target_link_libraries(label_faces_example PRIVATE Polycube)
target_compile_definitions(label_faces_example PRIVATE CGAL_POLYCUBE_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/examples/data")
