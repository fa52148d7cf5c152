# Examples: one per public entry point. Data in examples/data.
add_executable(label_faces_example label_faces_example.cpp)
target_link_libraries(label_faces_example PRIVATE Polycube)
target_compile_definitions(label_faces_example PRIVATE CGAL_POLYCUBE_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/examples/data")
add_executable(polycube_of_labeling_example polycube_of_labeling_example.cpp)
target_link_libraries(polycube_of_labeling_example PRIVATE Polycube Polycube_tetgen)
target_compile_definitions(polycube_of_labeling_example PRIVATE CGAL_POLYCUBE_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/examples/data")
