# Kernel sources: `*_avx2.cpp` files hold the AVX2 + FMA variant of a kernel and `*_avx512.cpp`
# files its 16-lane AVX-512 variant; they are the only translation units compiled with those
# instructions. The dispatcher picks them at run time after CPUID, so the rest of the binary runs
# on any x86-64.
function(softao_kernel_flags target)
  get_target_property(sources ${target} SOURCES)
  foreach(source IN LISTS sources)
    if(source MATCHES "_avx2\\.cpp$")
      set_source_files_properties(${source} TARGET_DIRECTORY ${target}
        PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;-mbmi;-mbmi2;-mf16c")
    elseif(source MATCHES "_avx512\\.cpp$")
      # F/BW/DQ/VL is the common AVX-512 subset of every AVX-512 CPU since Skylake-SP and Zen 4.
      # GCC 12's own intrinsics (_mm512_min_ps, _mm512_sqrt_ps, ...) pass _mm512_undefined_ps()
      # through and trip -Wmaybe-uninitialized (GCC bug 105593), so that warning is off here (GCC
      # only: clang has no such option).
      set_source_files_properties(${source} TARGET_DIRECTORY ${target}
        PROPERTIES COMPILE_OPTIONS
        "-mavx512f;-mavx512bw;-mavx512dq;-mavx512vl;-mavx2;-mfma;-mbmi;-mbmi2;-mf16c;$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
    endif()
  endforeach()
  # Scalar and AVX2 kernels must round identically: no implicit a*b+c contraction anywhere.
  target_compile_options(${target} PRIVATE -ffp-contract=off)
endfunction()
