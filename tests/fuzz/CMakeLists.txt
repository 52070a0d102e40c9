# libFuzzer targets (clang only), built with -DSOFTAO_FUZZ=ON. The top-level CMakeLists adds
# -fsanitize=fuzzer-no-link to every target so the libraries (and the header-only tinygltf
# inside softao_raster) are coverage-instrumented; pair it with -DSOFTAO_SANITIZE=address,undefined
# (.ci/fuzz.sh does) so the fuzzers catch memory errors and undefined behaviour too.
#   fuzz_gltf  glTF/GLB from memory      fuzz_pfm  PFM reader      fuzz_cli  render flag parser
# Seed corpora: `cmake --build <build> --target fuzz_corpus` runs make_corpus.sh into
# <build>/tests/fuzz/corpus/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SOFTAO_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()

function(softao_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE softao::ao softao_warnings)
endfunction()

softao_add_fuzzer(fuzz_gltf fuzz_gltf.cpp)
softao_add_fuzzer(fuzz_pfm fuzz_pfm.cpp)
# The option sources are linked directly (not main.cpp): parsing only, no rendering.
softao_add_fuzzer(fuzz_cli fuzz_cli.cpp ${PROJECT_SOURCE_DIR}/viewer/options.cpp)
target_include_directories(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/viewer)

add_custom_target(fuzz_corpus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.sh ${CMAKE_CURRENT_BINARY_DIR}/corpus
          ${SOFTAO_ASSIMP_GLTF_DIR}
  COMMENT "Seed corpora for the fuzzers in ${CMAKE_CURRENT_BINARY_DIR}/corpus"
  VERBATIM)
