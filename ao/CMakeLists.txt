# softao::ao — SSAO, HBAO, unsharp masking, blur, metrics and the frame pipeline; uses raster's
# G-buffer. The Embree reference is a separate optional target (softao::raytrace).
add_library(softao_ao
  src/hbao.cpp
  src/hbao_scalar.cpp
  src/hbao_avx2.cpp
  src/hbao_avx512.cpp
  src/ssao.cpp
  src/ssao_scalar.cpp
  src/ssao_avx2.cpp
  src/ssao_avx512.cpp
  src/unsharp.cpp
  src/blur.cpp
  src/blur_scalar.cpp
  src/blur_avx2.cpp
  src/blur_avx512.cpp
  src/frame.cpp
  src/metrics.cpp
  src/downsample.cpp
  src/downsample_scalar.cpp
  src/downsample_avx2.cpp
  src/downsample_avx512.cpp
  src/upsample.cpp
  src/upsample_scalar.cpp
  src/upsample_avx2.cpp
  src/upsample_avx512.cpp
)
add_library(softao::ao ALIAS softao_ao)
set_target_properties(softao_ao PROPERTIES OUTPUT_NAME softao_ao EXPORT_NAME ao
  VERSION ${PROJECT_VERSION} SOVERSION ${SOFTAO_SOVERSION})
target_include_directories(softao_ao
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_link_libraries(softao_ao PUBLIC softao_raster
  PRIVATE $<BUILD_INTERFACE:softao_simd> $<BUILD_INTERFACE:softao_warnings>)
softao_kernel_flags(softao_ao)

# The ray-traced reference AO (softao::raytrace), only when Embree 3 is installed.
if(SOFTAO_WITH_EMBREE)
  find_package(embree 3 CONFIG QUIET GLOBAL)  # GLOBAL: tests and the CLI link it too
  if(embree_FOUND)
    add_subdirectory(raytrace)
  else()
    message(STATUS "softao: Embree 3 not found; ray-traced reference AO (softao::raytrace) not built")
  endif()
endif()
