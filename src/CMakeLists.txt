# The TetGen wrapper: the only translation unit that includes tetgen.h.
add_library(Polycube_tetgen STATIC tetgen_wrapper.cpp)
add_library(CGAL_Polycube::Polycube_tetgen ALIAS Polycube_tetgen)
target_include_directories(Polycube_tetgen PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(Polycube_tetgen SYSTEM PRIVATE ${TETGEN_INCLUDE_DIR})
target_compile_definitions(Polycube_tetgen PRIVATE TETLIBRARY)
target_link_libraries(Polycube_tetgen PUBLIC ${TETGEN_LIBRARY})
set_target_properties(Polycube_tetgen PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The polycut command: a thin layer over the headers.
add_executable(polycut polycut/main.cpp)
target_link_libraries(polycut PRIVATE Polycube Polycube_tetgen)
target_compile_definitions(polycut PRIVATE POLYCUBE_VERSION="${PROJECT_VERSION}")
