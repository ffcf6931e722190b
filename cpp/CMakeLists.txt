cmake_minimum_required(VERSION 3.25)
project(tetcast LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TETCAST_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TETCAST_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(TETCAST_TESTS "Build the unit tests" ON)
option(TETCAST_APPS "Build the command-line tools" ON)
option(TETCAST_PYTHON "Build the Python extension tetcast._core (nanobind; pip install . sets it)" OFF)
option(TETCAST_CACHE_STUDY "Cache-study build: EVF-Ray's kernel steps as separate, non-inlined functions (thesis ch. 8)" OFF)

add_compile_options(-Wall -Wextra)
include(cmake/isa_level.cmake)
if(TETCAST_CACHE_STUDY)
  # One Callgrind entry per step of the thesis's decomposition (TFIZ, BBox, PVF, CVFC, CPxInF, CZS,
  # RGB, CmpNxFc, RdFc, FCBT, CmpFc, ClnBf, CmT); -O2 as the thesis compiled its measured code,
  # with line tables for the per-function attribution (-g1: debug information never changes the
  # code, and full -g only made the build slower). The optimised build is unchanged.
  add_compile_definitions("TETCAST_EVF_STEP=[[gnu::noinline]]" "TETCAST_RASTER_STEP=[[gnu::noinline]]"
                          "TETCAST_EVF_CORE=[[gnu::noinline]]")
  set(CMAKE_CXX_FLAGS_RELEASE "-O2 -g1 -DNDEBUG" CACHE STRING "" FORCE)
endif()
if(TETCAST_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_library(QHULL_R qhull_r REQUIRED)
# PAPI is optional: without it the counters are recorded as missing with that reason.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PAPI QUIET IMPORTED_TARGET papi)
endif()
find_path(QHULL_INCLUDE libqhull_r/qhull_ra.h REQUIRED)

if(TETCAST_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TETCAST_FUZZ needs clang's libFuzzer: configure with CC=clang CXX=clang++ "
                        "(scripts/fuzz.sh does)")
  endif()
  # Every undefined-behaviour report aborts, so that libFuzzer keeps the input as a finding
  # instead of printing a warning and going on.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The git commit of the build, refreshed at every build (see cmake/build_info.cmake).
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
set(TETCAST_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}} ${TETCAST_ISA_FLAGS_TEXT}")
set(BUILD_INFO_CPP ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(tetcast_build_info ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUTPUT=${BUILD_INFO_CPP}
          "-DFLAGS=${TETCAST_FLAGS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${BUILD_INFO_CPP}
  COMMENT "Recording git commit")

# Every fuzz target links the whole core: the differential target (fuzz/fuzz_renderers.cpp) runs
# every renderer, the scene target renders a frame.
file(GLOB_RECURSE TETCAST_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The distributed frame needs MPI: its own library, built only with MPI (below).
list(FILTER TETCAST_CORE_SOURCES EXCLUDE REGEX "/src/distributed/")
# So does METIS, which only `tetcast mesh partition` calls (below); the part files are core.
list(FILTER TETCAST_CORE_SOURCES EXCLUDE REGEX "/src/partition/metis_partition.cpp$")
add_library(tetcast_core STATIC ${TETCAST_CORE_SOURCES} ${BUILD_INFO_CPP})
add_dependencies(tetcast_core tetcast_build_info)
target_include_directories(tetcast_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${QHULL_INCLUDE})
target_link_libraries(tetcast_core PUBLIC OpenSSL::Crypto PNG::PNG yaml-cpp nlohmann_json::nlohmann_json
                                          ${QHULL_R} Threads::Threads)
if(PAPI_FOUND)
  target_link_libraries(tetcast_core PUBLIC PkgConfig::PAPI)
  target_compile_definitions(tetcast_core PRIVATE TETCAST_HAVE_PAPI=1)
  message(STATUS "PAPI found: ${PAPI_VERSION}")
else()
  message(STATUS "PAPI not found: hardware counters will be recorded as missing")
endif()
if(TETCAST_PYTHON)
  # Linked into a shared module. Position-independent code changes how globals are addressed, not
  # the floating-point maths: the images stay those of the CLI (tests/python/test_python_package.py).
  set_target_properties(tetcast_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
target_compile_definitions(tetcast_core PRIVATE
  TETCAST_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  TETCAST_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

if(TETCAST_APPS)
  file(GLOB TETCAST_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/tetcast/*.cpp)
  set(TETCAST_CLI_MAIN ${CMAKE_CURRENT_SOURCE_DIR}/apps/tetcast/main.cpp)
  list(REMOVE_ITEM TETCAST_APP_SOURCES ${TETCAST_CLI_MAIN})
  # The CLI's commands, compiled once for tetcast, tetcast-perfinject and tetcast-mpi (which reuses
  # render's arguments); each program has its own main.
  add_library(tetcast_cli OBJECT ${TETCAST_APP_SOURCES})
  target_link_libraries(tetcast_cli PUBLIC tetcast_core CLI11::CLI11)
  target_include_directories(tetcast_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/apps/tetcast)
  # METIS for `tetcast mesh partition` (docs/cluster.md), when found: optional, as MPI is; without
  # it the command says how to get it.
  find_path(METIS_INCLUDE_DIR metis.h)
  find_library(METIS_LIBRARY metis)
  if(METIS_INCLUDE_DIR AND METIS_LIBRARY)
    add_library(tetcast_metis STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/partition/metis_partition.cpp)
    target_include_directories(tetcast_metis PUBLIC ${METIS_INCLUDE_DIR})
    target_link_libraries(tetcast_metis PUBLIC tetcast_core ${METIS_LIBRARY})
    target_link_libraries(tetcast_cli PUBLIC tetcast_metis)
    target_compile_definitions(tetcast_cli PUBLIC TETCAST_HAVE_METIS=1)
    message(STATUS "METIS found (${METIS_LIBRARY}): tetcast mesh partition is built")
  else()
    message(STATUS "METIS not found: tetcast mesh partition is not built (Debian: libmetis-dev)")
  endif()
  add_executable(tetcast ${TETCAST_CLI_MAIN})
  target_link_libraries(tetcast PRIVATE tetcast_cli)
  # The perf gate's self-test binary (make build-perfinject, not built by default): the CLI with
  # bunyk's and the reference renderer's sources compiled again with TETCAST_PERF_INJECTION, so that
  # TETCAST_INJECT_SLOWDOWN=N adds work to their inner loops (render/frame/perf_injection.h). Those two
  # objects come before libtetcast_core.a on the link line, so the archive's own copies are never
  # pulled in. Everything else is shared with tetcast: no second build of the whole tree.
  add_executable(tetcast-perfinject EXCLUDE_FROM_ALL ${TETCAST_CLI_MAIN} ${CMAKE_CURRENT_SOURCE_DIR}/src/render/bunyk/bunyk.cpp
                                                    ${CMAKE_CURRENT_SOURCE_DIR}/src/render/reference/reference.cpp)
  target_compile_definitions(tetcast-perfinject PRIVATE TETCAST_PERF_INJECTION=1)
  target_link_libraries(tetcast-perfinject PRIVATE tetcast_cli)
  # bin/tetcast.mesh-code: what the workflow's mesh jobs depend on (cmake/mesh_code_stamp.cmake).
  add_custom_target(tetcast_mesh_code ALL
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
            -DOUTPUT=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tetcast.mesh-code "-DFLAGS=${TETCAST_FLAGS}"
            "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/mesh_code_stamp.cmake
    BYPRODUCTS ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/tetcast.mesh-code
    COMMENT "Hashing the mesh code")
  # The distributed frame and tetcast-mpi (docs/cluster.md), when MPI is found: optional, so that
  # a machine without it still builds the rest.
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    file(GLOB TETCAST_DISTRIBUTED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/distributed/*.cpp)
    add_library(tetcast_distributed STATIC ${TETCAST_DISTRIBUTED_SOURCES})
    target_link_libraries(tetcast_distributed PUBLIC tetcast_core MPI::MPI_CXX)
    add_executable(tetcast-mpi ${CMAKE_CURRENT_SOURCE_DIR}/apps/mpi/main.cpp)
    target_link_libraries(tetcast-mpi PRIVATE tetcast_cli tetcast_distributed)
    message(STATUS "MPI found (MPI ${MPI_CXX_VERSION}): building tetcast-mpi")
  else()
    message(STATUS "MPI not found: tetcast-mpi is not built (Debian: libopenmpi-dev openmpi-bin)")
  endif()
  find_package(benchmark REQUIRED)
  add_executable(tetcast-bench ${CMAKE_CURRENT_SOURCE_DIR}/apps/bench/main.cpp)
  target_link_libraries(tetcast-bench PRIVATE tetcast_core CLI11::CLI11 benchmark::benchmark)
endif()

if(TETCAST_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB TETCAST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(tetcast_tests ${TETCAST_TEST_SOURCES})
  target_link_libraries(tetcast_tests PRIVATE tetcast_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(tetcast_tests PRIVATE
    TETCAST_DATA_DIR="${TETCAST_DATA_DIR}" TETCAST_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/tests")
  include(GoogleTest)
  gtest_discover_tests(tetcast_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "TETCAST_DATA_DIR=${TETCAST_DATA_DIR}")
endif()

if(TETCAST_FUZZ)
  file(GLOB TETCAST_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*.cpp)
  foreach(src ${TETCAST_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE tetcast_core)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
  endforeach()
endif()

if(TETCAST_PYTHON)
  add_subdirectory(python)
endif()
