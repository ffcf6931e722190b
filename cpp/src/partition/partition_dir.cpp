#include "partition/partition_dir.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/atomic_file.h"
#include "core/checksum.h"
#include "core/error.h"
#include "io/file_bytes.h"
#include "partition/part_file.h"

namespace tetcast {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormat = "tetcast-mesh-partition";
constexpr int kVersion = 1;

std::string PartFileName(std::size_t r) { return "part-" + std::to_string(r) + ".tcpart"; }

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InputError(path, "", "cannot create it");
  const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size() && std::fflush(f) == 0 &&
                  fsync(fileno(f)) == 0;
  if (std::fclose(f) != 0 || !ok) throw InputError(path, "", "could not write it (disk full?)");
}

template <typename T>
T Key(const nlohmann::json& j, const char* key, const std::string& file) {
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(file, key, "missing or of the wrong type; write the partition again with `tetcast mesh partition`");
  }
}

}  // namespace

std::string PartitionManifest::Directory() const { return fs::path(path).parent_path().string(); }

std::string PartitionManifest::PartPath(std::size_t r) const {
  return (fs::path(path).parent_path() / parts.at(r).file).string();
}

nlohmann::json PartitionManifest::ToJson() const {
  nlohmann::json files = nlohmann::json::array();
  for (std::size_t r = 0; r < parts.size(); ++r)
    files.push_back({{"part", r},
                     {"file", parts[r].file},
                     {"sha256", parts[r].sha256},
                     {"bytes", parts[r].bytes},
                     {"vertices", parts[r].vertices},
                     {"tets", parts[r].tets},
                     {"interface_faces", parts[r].interface_faces}});
  const Bounds& b = facts.bounds;
  return {{"format", kFormat},
          {"version", kVersion},
          {"source", source},
          {"source_sha256", source_sha256},
          {"partitioner", partitioner},
          {"vertices", vertices},
          {"tets", tets},
          {"interface_faces", interface_faces},
          {"scalar_name", scalar_name},
          {"bounds", {{"lo", {b.lo.x, b.lo.y, b.lo.z}}, {"hi", {b.hi.x, b.hi.y, b.hi.z}}}},
          {"scalar_range", {facts.scalar_range[0], facts.scalar_range[1]}},
          {"longest_edge", facts.longest_edge},
          {"cells", facts.cells},
          {"parts", files}};
}

void WritePartitionDirectory(const std::string& dir, PartitionManifest manifest, const std::vector<MeshPart>& parts) {
  const fs::path target = fs::absolute(dir).lexically_normal();
  std::error_code ec;
  if (fs::exists(target, ec)) {
    const bool empty_dir = fs::is_directory(target, ec) && fs::is_empty(target, ec);
    if (!empty_dir && !fs::exists(target / "manifest.json", ec))
      throw InputError(dir, "", "exists and is not a partition directory (no manifest.json): will not replace it");
  }
  const fs::path tmp = target.string() + ".tmp." + std::to_string(getpid());
  fs::remove_all(tmp, ec);
  try {
    if (!fs::create_directories(tmp, ec) || ec) throw InputError(tmp.string(), "", "cannot create it: " + ec.message());
    manifest.parts.clear();
    manifest.interface_faces = 0;
    for (std::size_t r = 0; r < parts.size(); ++r) {
      const std::string bytes = MeshPartBytes(parts[r]);
      PartEntry e;
      e.file = PartFileName(r);
      e.sha256 = Sha256Bytes(bytes.data(), bytes.size());
      e.bytes = bytes.size();
      e.vertices = parts[r].mesh.NumVertices();
      e.tets = parts[r].mesh.NumTets();
      e.interface_faces = parts[r].interfaces.size();
      manifest.interface_faces += e.interface_faces;
      WriteBytes((tmp / e.file).string(), bytes);
      manifest.parts.push_back(e);
    }
    manifest.interface_faces /= 2;  // each is listed by the parts on both of its sides
    WriteTextAtomically((tmp / "manifest.json").string(), manifest.ToJson().dump(2) + "\n");
    // Into place: an old partition is moved aside first (a directory cannot be renamed over a
    // non-empty one), then removed.
    const fs::path old = target.string() + ".old." + std::to_string(getpid());
    const bool had_old = fs::exists(target, ec);
    if (had_old) {
      fs::rename(target, old, ec);
      if (ec) throw InputError(dir, "", "cannot move the old partition aside: " + ec.message());
    }
    fs::rename(tmp, target, ec);
    if (ec) {
      if (had_old) fs::rename(old, target);
      throw InputError(dir, "", "cannot rename the new partition into place: " + ec.message());
    }
    if (had_old) fs::remove_all(old, ec);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

PartitionManifest ReadPartitionManifest(const std::string& dir_or_manifest) {
  std::error_code ec;
  const std::string file =
      fs::is_directory(dir_or_manifest, ec) ? (fs::path(dir_or_manifest) / "manifest.json").string() : dir_or_manifest;
  if (!fs::exists(file, ec))
    throw InputError(file, "", "no partition manifest here; write one with `tetcast mesh partition MESH --parts P -o DIR`");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadFileBytes(file, std::size_t{64} << 20));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != kFormat)
    throw InputError(file, "format", std::string("not a tetcast mesh partition manifest (format must be '") + kFormat + "')");
  if (Key<int>(j, "version", file) != kVersion) throw InputError(file, "version", "unsupported manifest version");
  PartitionManifest m;
  m.path = file;
  m.source = Key<std::string>(j, "source", file);
  m.source_sha256 = Key<std::string>(j, "source_sha256", file);
  m.partitioner = Key<std::string>(j, "partitioner", file);
  m.scalar_name = Key<std::string>(j, "scalar_name", file);
  m.vertices = Key<uint64_t>(j, "vertices", file);
  m.tets = Key<uint64_t>(j, "tets", file);
  m.interface_faces = Key<uint64_t>(j, "interface_faces", file);
  const auto lo = Key<std::array<double, 3>>(Key<nlohmann::json>(j, "bounds", file), "lo", file);
  const auto hi = Key<std::array<double, 3>>(Key<nlohmann::json>(j, "bounds", file), "hi", file);
  m.facts.bounds.lo = {lo[0], lo[1], lo[2]};
  m.facts.bounds.hi = {hi[0], hi[1], hi[2]};
  m.facts.scalar_range = Key<std::array<double, 2>>(j, "scalar_range", file);
  m.facts.longest_edge = Key<double>(j, "longest_edge", file);
  m.facts.cells = Key<uint64_t>(j, "cells", file);
  const nlohmann::json parts = Key<nlohmann::json>(j, "parts", file);
  if (!parts.is_array() || parts.empty()) throw InputError(file, "parts", "must list at least one part");
  uint64_t tets = 0;
  for (std::size_t r = 0; r < parts.size(); ++r) {
    const nlohmann::json& p = parts[r];
    if (Key<uint64_t>(p, "part", file) != r)
      throw InputError(file, "parts[" + std::to_string(r) + "]", "the parts must be listed in order 0, 1, ...");
    PartEntry e;
    e.file = Key<std::string>(p, "file", file);
    if (e.file.empty() || e.file.find('/') != std::string::npos || e.file[0] == '.')
      throw InputError(file, "parts[" + std::to_string(r) + "].file", "must be a plain file name in the directory");
    e.sha256 = Key<std::string>(p, "sha256", file);
    e.bytes = Key<uint64_t>(p, "bytes", file);
    e.vertices = Key<uint64_t>(p, "vertices", file);
    e.tets = Key<uint64_t>(p, "tets", file);
    e.interface_faces = Key<uint64_t>(p, "interface_faces", file);
    tets += e.tets;
    m.parts.push_back(e);
  }
  if (tets != m.tets)
    throw InputError(file, "parts", "the parts hold " + std::to_string(tets) + " tets, but the mesh has " +
                                        std::to_string(m.tets));
  return m;
}

MeshPart LoadPartOfManifest(const PartitionManifest& m, std::size_t r) {
  const PartEntry& e = m.parts.at(r);
  const std::string path = m.PartPath(r);
  const std::string bytes = ReadFileBytes(path);
  const std::string mismatch = "does not match the manifest " + m.path + ": ";
  const std::string again = "; partition the mesh again";
  if (bytes.size() != e.bytes)
    throw InputError(path, "", mismatch + "it has " + std::to_string(bytes.size()) + " bytes, the manifest says " +
                                   std::to_string(e.bytes) + again);
  const std::string sha = Sha256Bytes(bytes.data(), bytes.size());
  if (sha != e.sha256)
    throw InputError(path, "", mismatch + "its SHA-256 is " + sha + ", the manifest says " + e.sha256 + again);
  MeshPart part = ParseMeshPart(bytes, path);
  if (part.index != r || part.parts != m.parts.size())
    throw InputError(path, "", mismatch + "it is part " + std::to_string(part.index) + " of " +
                                   std::to_string(part.parts) + ", the manifest lists it as part " + std::to_string(r) +
                                   " of " + std::to_string(m.parts.size()) + again);
  if (part.mesh.NumTets() != e.tets || part.mesh.NumVertices() != e.vertices || part.interfaces.size() != e.interface_faces)
    throw InputError(path, "", mismatch + "its counts differ" + again);
  return part;
}

}  // namespace tetcast
