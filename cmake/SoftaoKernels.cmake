# Kernel sources: `*_avx2.cpp` files hold the AVX2 + FMA variant of a kernel and are the only
# translation units compiled with those instructions; the dispatcher picks them at run time after
# CPUID, so the rest of the binary runs on any x86-64.
function(softao_kernel_flags target)
  get_target_property(sources ${target} SOURCES)
  foreach(source IN LISTS sources)
    if(source MATCHES "_avx2\\.cpp$")
      set_source_files_properties(${source} TARGET_DIRECTORY ${target}
        PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-mbmi;-mbmi2;-mf16c")
    endif()
  endforeach()
  # Scalar and AVX2 kernels must round identically: no implicit a*b+c contraction anywhere.
  target_compile_options(${target} PRIVATE -ffp-contract=off)
endfunction()
