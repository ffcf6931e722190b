// The file of one mesh part (.tcpart), written by `tetcast mesh partition` and read by the one
// process of tetcast-mpi that renders the part (docs/cluster.md).
//
// Layout (little-endian), in the manner of the binary mesh (.tcm, io/binary_mesh.h):
//   char[8]  magic "TCPART\0\1"
//   u32      version (1)        u32 endianness tag 0x01020304
//   u32      part index         u32 parts
//   u64      vertices V         u64 tets T         u64 interface faces F
//   u32      scalar name length (<= 256), then that many bytes
//   f64[3V]  positions          f64[V] scalars     u32[4T] tets (local vertex numbers)
//   u32[V]   global vertex ids  u32[T] global tet ids
//   u32[3F]  interface faces: local tet, local face, neighbouring part
//   u8[32]   SHA-256 of every preceding byte
#pragma once

#include <string>

#include "partition/mesh_part.h"

namespace tetcast {

// The part's bytes, as written.
std::string MeshPartBytes(const MeshPart& part);
// Parses and checks a part file's bytes (layout, checksum, index ranges): InputError naming `name`
// and what is wrong. The part's mesh is validated and oriented as LoadMesh does.
MeshPart ParseMeshPart(const std::string& bytes, const std::string& name);

}  // namespace tetcast
