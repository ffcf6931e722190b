#include "partition/part_file.h"

#include <cstdint>
#include <cstring>

#include "core/checksum.h"
#include "core/error.h"
#include "io/mesh_io.h"

namespace tetcast {
namespace {

constexpr char kMagic[8] = {'T', 'C', 'P', 'A', 'R', 'T', '\0', '\1'};
constexpr uint32_t kVersion = 1, kEndianTag = 0x01020304;
constexpr std::size_t kMaxNameBytes = 256;
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 4 + 4 + 8 + 8 + 8 + 4;

void Put(std::string& b, const void* p, std::size_t n) {
  if (n > 0) b.append(static_cast<const char*>(p), n);
}

// Reads from the bytes at a position, each read checked against their end.
class Reader {
 public:
  Reader(const std::string& b, const std::string& name) : b_(b), name_(name) {}
  void Copy(void* dst, std::size_t n, const char* what) {
    if (n > b_.size() - pos_ || pos_ > b_.size())
      throw InputError(name_, "byte " + std::to_string(pos_), std::string("truncated in its ") + what);
    if (n > 0) std::memcpy(dst, b_.data() + pos_, n);
    pos_ += n;
  }
  template <typename T>
  T Get(const char* what) {
    T v;
    Copy(&v, sizeof(T), what);
    return v;
  }
  std::size_t Pos() const { return pos_; }

 private:
  const std::string& b_;
  const std::string& name_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string MeshPartBytes(const MeshPart& part) {
  static_assert(sizeof(Vec3) == 24 && sizeof(Tet) == 16 && sizeof(InterfaceFace) == 12);
  const Mesh& m = part.mesh;
  const uint64_t nv = m.points.size(), nt = m.tets.size(), nf = part.interfaces.size();
  if (m.scalars.size() != nv || part.global_vertices.size() != nv || part.global_tets.size() != nt)
    throw std::logic_error("MeshPartBytes: the part's arrays disagree in size");
  const std::string name = m.scalar_name.substr(0, kMaxNameBytes);
  const uint32_t name_len = static_cast<uint32_t>(name.size());
  std::string b;
  b.reserve(kHeaderBytes + name_len + nv * 36 + nt * 20 + nf * 12 + 32);
  Put(b, kMagic, 8);
  Put(b, &kVersion, 4);
  Put(b, &kEndianTag, 4);
  Put(b, &part.index, 4);
  Put(b, &part.parts, 4);
  Put(b, &nv, 8);
  Put(b, &nt, 8);
  Put(b, &nf, 8);
  Put(b, &name_len, 4);
  Put(b, name.data(), name_len);
  Put(b, m.points.data(), nv * sizeof(Vec3));
  Put(b, m.scalars.data(), nv * sizeof(double));
  Put(b, m.tets.data(), nt * sizeof(Tet));
  Put(b, part.global_vertices.data(), nv * 4);
  Put(b, part.global_tets.data(), nt * 4);
  Put(b, part.interfaces.data(), nf * sizeof(InterfaceFace));
  const std::string digest = Sha256Bytes(b.data(), b.size());  // hex
  for (std::size_t i = 0; i < 32; ++i) b.push_back(static_cast<char>(std::stoi(digest.substr(2 * i, 2), nullptr, 16)));
  return b;
}

MeshPart ParseMeshPart(const std::string& b, const std::string& name) {
  if (b.size() < kHeaderBytes + 32 || std::memcmp(b.data(), kMagic, 8) != 0)
    throw InputError(name, "", "not a tetcast mesh part file (no TCPART header); write parts with `tetcast mesh partition`");
  // The checksum first: a truncated or damaged file is reported as such, not as whatever its
  // damaged counts would make of it.
  const std::string digest = Sha256Bytes(b.data(), b.size() - 32);
  for (std::size_t i = 0; i < 32; ++i)
    if (static_cast<unsigned char>(b[b.size() - 32 + i]) != std::stoi(digest.substr(2 * i, 2), nullptr, 16))
      throw InputError(name, "", "checksum mismatch: the file is truncated or damaged; partition the mesh again");
  Reader r(b, name);
  char magic[8];
  r.Copy(magic, 8, "header");
  if (r.Get<uint32_t>("header") != kVersion) throw InputError(name, "byte 8", "unsupported part file version");
  if (r.Get<uint32_t>("header") != kEndianTag) throw InputError(name, "byte 12", "written on a machine of other endianness");
  MeshPart part;
  part.index = r.Get<uint32_t>("header");
  part.parts = r.Get<uint32_t>("header");
  if (part.parts < 1 || part.index >= part.parts)
    throw InputError(name, "byte 16", "part " + std::to_string(part.index) + " of " + std::to_string(part.parts) +
                                          ": the part index must be below the number of parts");
  const uint64_t nv = r.Get<uint64_t>("header"), nt = r.Get<uint64_t>("header"), nf = r.Get<uint64_t>("header");
  const uint32_t name_len = r.Get<uint32_t>("header");
  if (name_len > kMaxNameBytes) throw InputError(name, "byte 48", "scalar name longer than 256 bytes");
  // Exact size check before allocating: counts from a damaged header must not allocate terabytes.
  const long double expected = static_cast<long double>(kHeaderBytes) + name_len + 36.0L * nv + 20.0L * nt +
                               12.0L * nf + 32;
  if (expected != static_cast<long double>(b.size()))
    throw InputError(name, "", "its size (" + std::to_string(b.size()) + " bytes) does not match its counts (" +
                                   std::to_string(nv) + " vertices, " + std::to_string(nt) + " tets, " +
                                   std::to_string(nf) + " interface faces)");
  part.mesh.scalar_name.resize(name_len);
  r.Copy(part.mesh.scalar_name.data(), name_len, "scalar name");
  part.mesh.points.resize(nv);
  part.mesh.scalars.resize(nv);
  part.mesh.tets.resize(nt);
  part.global_vertices.resize(nv);
  part.global_tets.resize(nt);
  part.interfaces.resize(nf);
  r.Copy(part.mesh.points.data(), nv * sizeof(Vec3), "positions");
  r.Copy(part.mesh.scalars.data(), nv * sizeof(double), "scalars");
  r.Copy(part.mesh.tets.data(), nt * sizeof(Tet), "tets");
  r.Copy(part.global_vertices.data(), nv * 4, "global vertex ids");
  r.Copy(part.global_tets.data(), nt * 4, "global tet ids");
  r.Copy(part.interfaces.data(), nf * sizeof(InterfaceFace), "interface faces");
  for (std::size_t i = 0; i < nf; ++i) {
    const InterfaceFace& f = part.interfaces[i];
    if (f.tet >= nt || f.face > 3 || f.neighbour_part >= part.parts || f.neighbour_part == part.index)
      throw InputError(name, "interface face " + std::to_string(i),
                       "names tet " + std::to_string(f.tet) + ", face " + std::to_string(f.face) + ", part " +
                           std::to_string(f.neighbour_part) + ": out of range");
  }
  part.mesh.source = name;
  ValidateForRendering(part.mesh);  // index ranges, finite values; orients (a no-op on a written part)
  return part;
}

}  // namespace tetcast
