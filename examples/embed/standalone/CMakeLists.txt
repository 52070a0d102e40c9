# The embedding example built against an installed softao: find_package(softao) and link the
# exported targets. CI builds this after `cmake --install`.
cmake_minimum_required(VERSION 3.25)
project(softao_embed_standalone LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(softao REQUIRED CONFIG)
add_executable(softao_embed_standalone ../embed.cpp)
target_link_libraries(softao_embed_standalone PRIVATE softao::ao)
