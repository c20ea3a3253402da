# crush_target_warnings(<target>): the warning set and code-generation flags of crush's own
# targets (not imposed on users of the library).
#  -fno-math-errno: sqrt need not set errno, so the bond loop can be vectorised (users get the same
#  speed by adding it to their own flags; see docs/performance.md).
#  CRUSH_NATIVE: -march=native, for benchmarks on the machine that runs them.
function(crush_target_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wshadow -fno-math-errno)
    if(CRUSH_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
    if(CRUSH_NATIVE)
      # GCC 12 warns falsely (maybe-uninitialized) inside its own AVX-512 intrinsics used by Eigen.
      # 512-bit vectors where the CPU has them: the bond kernel is about 10 % faster per step than
      # with GCC's default of 256 (docs/performance.md).
      target_compile_options(${target} PRIVATE -march=native -mprefer-vector-width=512 -Wno-maybe-uninitialized)
    endif()
  endif()
endfunction()
