// A partitioned mesh on disk: a directory of part files (part_file.h) and manifest.json, which
// names the source mesh and its checksum, what the frame set-up needs of the whole mesh (bounds,
// scalar range, longest edge, cell count: render/frame/renderer.h's MeshFrameFacts) and each part
// file with its size, SHA-256 and counts. A process of tetcast-mpi reads the manifest and its own
// part only, never the whole mesh.
//
// The directory is written beside its final name and renamed into place once complete, so an
// interrupted partition leaves no directory that looks like one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "partition/mesh_part.h"
#include "render/frame/renderer.h"

namespace tetcast {

struct PartEntry {
  std::string file;  // relative to the directory
  std::string sha256;
  uint64_t bytes = 0, vertices = 0, tets = 0, interface_faces = 0;
};

struct PartitionManifest {
  std::string path;  // the manifest file (set when read)
  std::string source, source_sha256, scalar_name, partitioner;
  uint64_t vertices = 0, tets = 0, interface_faces = 0;  // interface faces counted once
  MeshFrameFacts facts;
  std::vector<PartEntry> parts;

  // The directory holding the manifest, and part r's file in it.
  std::string Directory() const;
  std::string PartPath(std::size_t r) const;
  nlohmann::json ToJson() const;
};

// Writes `parts` and the manifest (its parts list filled here) into `dir`. An existing partition
// directory (one with a manifest.json, or empty) is replaced; any other existing path is an
// InputError, as is a failure to write.
void WritePartitionDirectory(const std::string& dir, PartitionManifest manifest, const std::vector<MeshPart>& parts);

// Reads DIR/manifest.json (or the manifest file itself): InputError naming it and the key that is
// missing or wrong.
PartitionManifest ReadPartitionManifest(const std::string& dir_or_manifest);

// Loads part r as the manifest describes it: the file's size and SHA-256 must be the manifest's,
// and its part index, part count and counts too (an InputError naming the part file, the manifest
// and what differs).
MeshPart LoadPartOfManifest(const PartitionManifest& manifest, std::size_t r);

}  // namespace tetcast
