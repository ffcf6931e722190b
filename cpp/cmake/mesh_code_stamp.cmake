# Writes the mesh-code stamp: a hash of every source that decides the bytes of a mesh file
# `tetcast mesh` writes (the readers, the converters, refinement, the binary format, the mesh
# subcommand), with the compiler and flags. The workflow's mesh jobs depend on this file instead
# of the binary, so a change to a renderer relinks `tetcast` without rebuilding every mesh. The
# file is rewritten only when its content changes, so its time stamp moves only then.
# Run at every build by the tetcast_mesh_code target; also runnable alone:
#   cmake -DSOURCE_DIR=cpp -DOUTPUT=stamp "-DFLAGS=..." "-DCOMPILER=..." -P cpp/cmake/mesh_code_stamp.cmake
file(GLOB sources LIST_DIRECTORIES false
     ${SOURCE_DIR}/src/mesh/*.cpp ${SOURCE_DIR}/src/mesh/*.h
     ${SOURCE_DIR}/src/io/*.cpp ${SOURCE_DIR}/src/io/*.h
     ${SOURCE_DIR}/src/core/*.cpp ${SOURCE_DIR}/src/core/*.h
     ${SOURCE_DIR}/apps/tetcast/cmd_mesh.cpp ${SOURCE_DIR}/apps/tetcast/main.cpp
     ${SOURCE_DIR}/apps/tetcast/commands.h)
# Images are not meshes; build_info holds the commit, which changes at every commit.
list(FILTER sources EXCLUDE REGEX "/(image_io|build_info)\\.(cpp|h)$")
list(SORT sources)
set(listing "")
foreach(f ${sources})
  file(SHA256 ${f} h)
  file(RELATIVE_PATH rel ${SOURCE_DIR} ${f})
  string(APPEND listing "${h}  ${rel}\n")
endforeach()
string(SHA256 digest "${listing}")
set(content "mesh code ${digest}\ncompiler ${COMPILER}\nflags ${FLAGS}\n${listing}")
include(${CMAKE_CURRENT_LIST_DIR}/write_if_changed.cmake)
write_if_changed(${OUTPUT} "${content}")
