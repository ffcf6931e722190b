# The x86-64 instruction-set level the code is compiled for (TETCAST_ARCH).
#
# "auto" picks x86-64-v3 (AVX2, FMA, BMI2) when both the compiler and the build host have it, else
# the compiler's default. Not -march=native: Valgrind 3.19 has no AVX-512, and the perf gate runs
# the binary under it. The level and the flags below are part of the recorded build flags.
#
# Floating-point contraction is off everywhere (-ffp-contract=off): with it, the compiler fuses
# a * b + c differently in two code paths that do the same maths (ME-Ray's stored face parameters
# against EME-Ray's recomputed ones), and the images stop being bit-identical; results would also
# change with the ISA level. So every renderer's image is the same on v3 as on baseline x86-64,
# and only evfray-fast fuses, explicitly, where it chooses to (core/mul_add.h): on blunt at 1024
# that is about 16% of its frame time.
set(TETCAST_ARCH "auto" CACHE STRING "x86-64 ISA level to compile for: auto, default, x86-64, x86-64-v2, x86-64-v3")

# TETCAST_ISA_FLAGS: every flag this file adds, for the recorded build flags.
set(TETCAST_ISA_FLAGS -ffp-contract=off)
if(TETCAST_ARCH STREQUAL "auto")
  set(_level "default")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND EXISTS /proc/cpuinfo)
    file(STRINGS /proc/cpuinfo _flags REGEX "^flags" LIMIT_COUNT 1)
    set(_has_all TRUE)
    foreach(_f avx avx2 fma bmi1 bmi2 f16c movbe lzcnt)
      # /proc/cpuinfo calls lzcnt "abm".
      set(_name ${_f})
      if(_f STREQUAL "lzcnt")
        set(_name abm)
      endif()
      if(NOT _flags MATCHES " ${_name}( |$)")
        set(_has_all FALSE)
      endif()
    endforeach()
    include(CheckCXXCompilerFlag)
    check_cxx_compiler_flag(-march=x86-64-v3 TETCAST_COMPILER_HAS_X86_64_V3)
    if(_has_all AND TETCAST_COMPILER_HAS_X86_64_V3)
      set(_level "x86-64-v3")
    endif()
  endif()
else()
  set(_level "${TETCAST_ARCH}")
endif()
if(NOT _level STREQUAL "default")
  list(PREPEND TETCAST_ISA_FLAGS "-march=${_level}")
endif()
add_compile_options(${TETCAST_ISA_FLAGS})
list(JOIN TETCAST_ISA_FLAGS " " TETCAST_ISA_FLAGS_TEXT)
# For the results' provenance (analysis/provenance.py reads it from CMakeCache.txt).
set(TETCAST_ISA_LEVEL "${_level}" CACHE INTERNAL "ISA level the build compiles for")
message(STATUS "tetcast: ISA level ${_level} (TETCAST_ARCH=${TETCAST_ARCH})")
