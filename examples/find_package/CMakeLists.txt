# A project of your own using an installed CGAL Polycube:
#   cmake --install <polycube-build> --prefix <prefix>
#   cmake -S examples/find_package -B b -DCMAKE_PREFIX_PATH=<prefix> && cmake --build b
cmake_minimum_required(VERSION 3.16)
project(my_polycube_app LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(CGAL_Polycube 0.1 REQUIRED)
add_executable(my_polycube_app main.cpp)
target_link_libraries(my_polycube_app PRIVATE CGAL_Polycube::Polycube CGAL_Polycube::Polycube_tetgen)
