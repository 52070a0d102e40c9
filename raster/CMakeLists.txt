# softao::raster — scene, camera, clipping, binning, tile rasterization, G-buffer, shading.
# Depends on GLM, tinygltf (header-only build, so fuzzing instruments the parser), stb.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED stb)
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_path(NLOHMANN_JSON_INCLUDE_DIR nlohmann/json.hpp REQUIRED)

# Internal 8-lane SIMD wrappers shared by raster and ao kernels (never installed).
add_library(softao_simd INTERFACE)
target_include_directories(softao_simd INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/simd>)

add_library(softao_raster
  src/thread_pool.cpp
  src/context.cpp
  src/scene.cpp
  src/gltf_loader.cpp
  src/builtin_scenes.cpp
  src/camera.cpp
  src/gbuffer.cpp
  src/normal_code.cpp
  src/image_io.cpp
  src/rasterizer.cpp
  # Each kernel's scalar build comes before its AVX builds. Should a kernel instantiate a shared
  # template out of line (std::vector growth, glm), every build emits a COMDAT copy and the
  # linker keeps the first, so the scalar path never runs an AVX copy. (None does today: `nm`
  # lists only the kernels' own namespaced functions as weak symbols.)
  src/setup_scalar.cpp
  src/setup_avx2.cpp
  src/setup_avx512.cpp
  src/tile_kernel_scalar.cpp
  src/tile_kernel_avx2.cpp
  src/tile_kernel_avx512.cpp
  src/shade.cpp
  src/shade_scalar.cpp
  src/shade_avx2.cpp
)
add_library(softao::raster ALIAS softao_raster)
set_target_properties(softao_raster PROPERTIES OUTPUT_NAME softao_raster EXPORT_NAME raster
  VERSION ${PROJECT_VERSION} SOVERSION ${SOFTAO_SOVERSION})
target_include_directories(softao_raster
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_include_directories(softao_raster SYSTEM PRIVATE ${TINYGLTF_INCLUDE_DIR} ${NLOHMANN_JSON_INCLUDE_DIR} ${STB_INCLUDE_DIRS})
target_link_libraries(softao_raster PUBLIC glm::glm Threads::Threads
  PRIVATE $<BUILD_INTERFACE:softao_simd> $<BUILD_INTERFACE:softao_warnings>)
softao_kernel_flags(softao_raster)
# GLB writer (softao/gltf_writer.hpp), used by `softao bake`.
target_sources(softao_raster PRIVATE src/gltf_writer.cpp)
