#include "io/vtk_legacy.h"

#include <algorithm>
#include <cctype>
#include <limits>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/file_bytes.h"
#include "io/text_scanner.h"

namespace tetcast {
namespace {

std::string Upper(std::string_view s) {
  std::string u(s);
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

const char* VtkCellTypeName(int64_t type) {
  switch (type) {
    case 1: return "vertex";
    case 3: return "line";
    case 5: return "triangle";
    case 9: return "quad";
    case 10: return "tetra";
    case 12: return "hexahedron";
    case 13: return "wedge";
    case 14: return "pyramid";
    case 24: return "quadratic tetra";
    default: return "other";
  }
}

bool LooksNumeric(std::string_view t) {
  return !t.empty() && (std::isdigit(static_cast<unsigned char>(t[0])) || t[0] == '-' || t[0] == '+' ||
                        t[0] == '.');
}

// tuples * components, both read from the file: rejected when negative or when the product would
// overflow (signed overflow is undefined behaviour, and the product sizes what we read next).
int64_t ValueCount(const TextScanner& sc, int64_t tuples, int64_t components, const char* what) {
  if (tuples < 0 || components < 0) sc.Fail(std::string("negative size for ") + what);
  if (components != 0 && tuples > std::numeric_limits<int64_t>::max() / components)
    sc.Fail(std::string("size of ") + what + " overflows (corrupt header?)");
  return tuples * components;
}

// The data type after an array header ("float", "vtktypeint64", ...). Checked because a missing
// type would silently take the first value in its place and shift every value after it.
void SkipDataType(TextScanner& sc, const char* after) {
  const std::string_view t = sc.Next();
  if (t.empty()) sc.Fail(std::string("file ends where the data type of ") + after + " was expected (truncated?)");
  if (LooksNumeric(t))
    sc.Fail(std::string("expected a data type (float, double, int, ...) after ") + after + ", found '" +
            std::string(t.substr(0, 40)) + "'");
}

// Reads past `n` values of a data array (used for arrays we skip).
void SkipValues(TextScanner& sc, int64_t n, const char* what) {
  sc.CheckCountFits(n, 2, what);
  for (int64_t i = 0; i < n; ++i)
    if (sc.Next().empty()) sc.Fail(std::string("file ends inside ") + what + " (truncated?)");
}

}  // namespace

Mesh ParseVtkLegacy(const std::string& text, const std::string& name, const std::string& scalar_name) {
  TextScanner sc(text, name);
  const std::string_view magic = sc.RestOfLine();
  if (magic.rfind("# vtk DataFile Version", 0) != 0)
    sc.Fail("not a VTK legacy file (first line must start with '# vtk DataFile Version')");
  // Version 5.x stores cells as OFFSETS + CONNECTIVITY arrays; older versions as counted lists.
  const bool v5 = magic.find("5.") != std::string_view::npos;
  sc.SkipLine();
  sc.SkipLine();  // title
  const std::string format = Upper(sc.Next());
  if (format == "BINARY") sc.Fail("binary VTK legacy files are not supported; save it as ASCII");
  if (format != "ASCII") sc.Fail("expected ASCII or BINARY, found '" + format.substr(0, 40) + "'");
  sc.Expect("DATASET");
  const std::string dataset = Upper(sc.Next());
  if (dataset != "UNSTRUCTURED_GRID")
    sc.Fail("dataset type " + dataset.substr(0, 40) + " is not supported; tetcast reads UNSTRUCTURED_GRID");

  Mesh m;
  m.source = name;
  int64_t npoints = -1;
  bool have_cells = false, have_types = false;
  std::vector<int64_t> offsets, conn;  // cell i uses conn[offsets[i] .. offsets[i+1])
  std::vector<int64_t> types;
  bool have_scalars = false;
  // A 1-component POINT_DATA FIELD array, used only if no SCALARS array qualifies (VTK 9 writes
  // point arrays that are not the active scalars as FIELD arrays).
  std::vector<double> field_scalars;
  std::string field_name;
  std::string section;  // POINT_DATA or CELL_DATA
  int64_t section_n = 0;

  while (!sc.AtEnd()) {
    const std::string kw = Upper(sc.Next());
    if (kw == "POINTS") {
      if (npoints >= 0) sc.Fail("second POINTS section");
      npoints = sc.NextInt("point count");
      SkipDataType(sc, "POINTS");
      sc.CheckCountFits(npoints, 6, "point");
      if (npoints > std::numeric_limits<uint32_t>::max()) sc.Fail("too many points for 32-bit indices");
      m.points.resize(static_cast<std::size_t>(npoints));
      for (auto& p : m.points) {
        p.x = sc.NextDouble("point x");
        p.y = sc.NextDouble("point y");
        p.z = sc.NextDouble("point z");
      }
    } else if (kw == "CELLS") {
      if (have_cells) sc.Fail("second CELLS section");
      have_cells = true;
      const int64_t a = sc.NextInt("cell count");
      const int64_t b = sc.NextInt("cell list size");
      if (v5) {
        // 5.x: CELLS <noffsets> <nconn>, then OFFSETS and CONNECTIVITY arrays.
        sc.CheckCountFits(a, 2, "cell offset");
        sc.CheckCountFits(b, 2, "cell connectivity");
        if (Upper(sc.Peek()) != "OFFSETS")
          sc.Fail("expected OFFSETS after CELLS in a version 5 file, found '" +
                  std::string(sc.Peek().substr(0, 40)) + "' (is the version line right?)");
        sc.Next();
        SkipDataType(sc, "OFFSETS");
        offsets.resize(static_cast<std::size_t>(a));
        for (auto& o : offsets) o = sc.NextInt("cell offset");
        sc.Expect("CONNECTIVITY");
        SkipDataType(sc, "CONNECTIVITY");
        conn.resize(static_cast<std::size_t>(b));
        for (auto& c : conn) c = sc.NextInt("cell connectivity");
        if (a < 1 || offsets.front() != 0 || offsets.back() != b)
          sc.Fail("cell OFFSETS do not match the CONNECTIVITY size " + std::to_string(b) +
                  " (they must start at 0 and end at it)");
        for (std::size_t i = 1; i < offsets.size(); ++i)
          if (offsets[i] < offsets[i - 1])
            sc.Fail("cell OFFSETS are not increasing (at offset " + std::to_string(i) + ")");
      } else {
        sc.CheckCountFits(a, 4, "cell");
        sc.CheckCountFits(b, 2, "cell list entry");
        offsets.assign(1, 0);
        offsets.reserve(static_cast<std::size_t>(a) + 1);
        conn.clear();
        conn.reserve(static_cast<std::size_t>(b));
        int64_t read = 0;
        for (int64_t c = 0; c < a; ++c) {
          const int64_t k = sc.NextInt("cell vertex count");
          // Written as a subtraction: read + 1 + k could overflow for a corrupt k.
          if (k < 0 || k > b - read - 1)
            sc.Fail("cell " + std::to_string(c) + " (" + std::to_string(k) +
                    " vertices) overruns the CELLS size " + std::to_string(b));
          for (int64_t i = 0; i < k; ++i) conn.push_back(sc.NextInt("cell vertex index"));
          read += 1 + k;
          offsets.push_back(static_cast<int64_t>(conn.size()));
        }
        if (read != b)
          sc.Fail("CELLS size " + std::to_string(b) + " disagrees with the cells read (" +
                  std::to_string(read) + " values)");
      }
    } else if (kw == "CELL_TYPES") {
      if (have_types) sc.Fail("second CELL_TYPES section");
      have_types = true;
      const int64_t n = sc.NextInt("cell type count");
      sc.CheckCountFits(n, 2, "cell type");
      types.resize(static_cast<std::size_t>(n));
      for (auto& t : types) t = sc.NextInt("cell type");
    } else if (kw == "POINT_DATA" || kw == "CELL_DATA") {
      section = kw;
      section_n = sc.NextInt("data count");
      if (section_n < 0) sc.Fail(kw + " count " + std::to_string(section_n) + " is negative");
      if (kw == "POINT_DATA" && npoints < 0) sc.Fail("POINT_DATA before POINTS");
      if (kw == "POINT_DATA" && section_n != npoints)
        sc.Fail("POINT_DATA count " + std::to_string(section_n) + " differs from the " +
                std::to_string(npoints) + " points");
    } else if (kw == "SCALARS") {
      if (section.empty()) sc.Fail("SCALARS outside POINT_DATA or CELL_DATA");
      const std::string arr(sc.Next());
      SkipDataType(sc, "SCALARS");
      int64_t ncomp = 1;
      if (Upper(sc.Peek()) != "LOOKUP_TABLE") ncomp = sc.NextInt("component count");
      if (ncomp < 1 || ncomp > 4) sc.Fail("SCALARS component count must be 1 to 4");
      if (Upper(sc.Peek()) == "LOOKUP_TABLE") {
        sc.Next();
        sc.Next();
      }
      const int64_t nvalues = ValueCount(sc, section_n, ncomp, "a SCALARS array");
      const bool want = section == "POINT_DATA" && !have_scalars &&
                        (scalar_name.empty() || scalar_name == arr);
      if (want) {
        sc.CheckCountFits(nvalues, 2, "scalar");
        m.scalars.resize(static_cast<std::size_t>(section_n));
        for (auto& s : m.scalars) {
          s = sc.NextDouble("scalar value");
          for (int64_t c = 1; c < ncomp; ++c) sc.NextDouble("scalar component");
        }
        m.scalar_name = arr;
        have_scalars = true;
      } else {
        SkipValues(sc, nvalues, "a SCALARS array");
      }
    } else if (kw == "VECTORS" || kw == "NORMALS" || kw == "TENSORS") {
      if (section.empty()) sc.Fail(kw + " outside POINT_DATA or CELL_DATA");
      sc.Next();
      SkipDataType(sc, kw.c_str());
      SkipValues(sc, ValueCount(sc, section_n, kw == "TENSORS" ? 9 : 3, "a VECTORS array"),
                 "a VECTORS array");
    } else if (kw == "COLOR_SCALARS" || kw == "TEXTURE_COORDINATES") {
      if (section.empty()) sc.Fail(kw + " outside POINT_DATA or CELL_DATA");
      sc.Next();
      const int64_t nc = sc.NextInt("component count");
      if (kw == "TEXTURE_COORDINATES") SkipDataType(sc, "TEXTURE_COORDINATES");
      SkipValues(sc, ValueCount(sc, section_n, nc, "an array"), "an array");
    } else if (kw == "FIELD") {
      sc.Next();
      const int64_t narrays = sc.NextInt("field array count");
      if (narrays < 0 || narrays > 10000) sc.Fail("implausible FIELD array count");
      for (int64_t a = 0; a < narrays; ++a) {
        // VTK 9 follows an array with its METADATA block, also inside a FIELD.
        while (Upper(sc.Peek()) == "METADATA") {
          sc.Next();
          sc.SkipPastBlankLine();
        }
        const std::string arr(sc.Next());
        const int64_t nc = sc.NextInt("field components");
        const int64_t nt = sc.NextInt("field tuples");
        SkipDataType(sc, "a FIELD array");
        const int64_t nvalues = ValueCount(sc, nt, nc, "a FIELD array");
        const bool candidate = section == "POINT_DATA" && nt == npoints && nc == 1 &&
                               field_name.empty() && (scalar_name.empty() || scalar_name == arr);
        if (candidate) {
          sc.CheckCountFits(nvalues, 2, "scalar");
          field_scalars.resize(static_cast<std::size_t>(nt));
          for (auto& s : field_scalars) s = sc.NextDouble("scalar value");
          field_name = arr;
        } else {
          SkipValues(sc, nvalues, "a FIELD array");
        }
      }
    } else if (kw == "LOOKUP_TABLE") {
      // A colour table of its own (RGBA per entry), not the LOOKUP_TABLE line of SCALARS.
      sc.Next();
      const int64_t n = sc.NextInt("lookup table size");
      SkipValues(sc, ValueCount(sc, n, 4, "a LOOKUP_TABLE"), "a LOOKUP_TABLE");
    } else if (kw == "METADATA") {
      sc.SkipPastBlankLine();
    } else if (LooksNumeric(kw)) {
      sc.Fail("unexpected number '" + kw.substr(0, 40) +
              "' where a section keyword was expected: the section before it has more values than "
              "its count says");
    } else {
      sc.Fail("unexpected keyword '" + kw.substr(0, 40) + "'");
    }
  }

  if (npoints < 0) sc.Fail("no POINTS section");
  if (!have_cells) sc.Fail("no CELLS section");
  if (!have_types) sc.Fail("no CELL_TYPES section");
  const std::size_t ncells = offsets.size() - 1;
  if (types.size() != ncells)
    sc.Fail("CELL_TYPES lists " + std::to_string(types.size()) + " cells but CELLS has " +
            std::to_string(ncells));
  if (!have_scalars && !field_name.empty()) {
    m.scalars = std::move(field_scalars);
    m.scalar_name = field_name;
    have_scalars = true;
  }
  if (!have_scalars)
    sc.Fail(scalar_name.empty()
                ? std::string("no POINT_DATA SCALARS array: missing scalars (tetcast needs a scalar per vertex)")
                : "no POINT_DATA SCALARS array named '" + scalar_name + "' (missing scalars)");
  // Tetrahedra (VTK type 10) and hexahedra (type 12, whose vertex order is tetcast's); each goes
  // to its own array, in file order.
  std::size_t ntets = 0;
  for (std::size_t c = 0; c < ncells; ++c) ntets += types[c] == 10;
  m.tets.reserve(ntets);
  m.hexes.reserve(ncells - ntets);
  for (std::size_t c = 0; c < ncells; ++c) {
    if (types[c] != 10 && types[c] != 12)
      throw InputError(name, "cell " + std::to_string(c),
                       "VTK cell type " + std::to_string(types[c]) + " (" + VtkCellTypeName(types[c]) +
                           ") is not a tetrahedron or a hexahedron; tetcast reads tetrahedra (type 10) and "
                           "hexahedra (type 12)");
    const bool tet = types[c] == 10;
    const int64_t want = tet ? 4 : 8;
    if (offsets[c + 1] - offsets[c] != want)
      throw InputError(name, "cell " + std::to_string(c),
                       std::string(tet ? "tetrahedron" : "hexahedron") + " has " +
                           std::to_string(offsets[c + 1] - offsets[c]) + " vertices instead of " +
                           std::to_string(want));
    uint32_t ids[8];
    for (int k = 0; k < want; ++k) {
      const int64_t v = conn[offsets[c] + k];
      if (v < 0 || v >= npoints)
        throw InputError(name, "cell " + std::to_string(c),
                         "vertex index " + std::to_string(v) + " out of range for " +
                             std::to_string(npoints) + " points (VTK indices are 0-based)");
      ids[k] = static_cast<uint32_t>(v);
    }
    if (tet) m.tets.push_back({ids[0], ids[1], ids[2], ids[3]});
    else m.hexes.push_back({ids[0], ids[1], ids[2], ids[3], ids[4], ids[5], ids[6], ids[7]});
  }
  return m;
}

Mesh ReadVtkLegacy(const std::string& path, const std::string& scalar_name) {
  return ParseVtkLegacy(ReadFileBytes(path), path, scalar_name);
}

void WriteVtkLegacy(const Mesh& mesh, const std::string& path) {
  if (mesh.scalars.size() != mesh.points.size())
    throw InputError(path, "", "cannot write a mesh with " + std::to_string(mesh.points.size()) +
                                   " vertices but " + std::to_string(mesh.scalars.size()) + " scalars");
  // VTK array names are single tokens.
  std::string name = mesh.scalar_name.empty() ? "scalar" : mesh.scalar_name;
  std::replace_if(name.begin(), name.end(), [](unsigned char c) { return std::isspace(c) != 0; }, '_');
  const std::size_t tets = mesh.tets.size(), hexes = mesh.hexes.size();
  WriteFileAtomically(path, [&](std::FILE* f) {
    std::fprintf(f, "# vtk DataFile Version 4.2\n%s\nASCII\nDATASET UNSTRUCTURED_GRID\n", "tetcast mesh");
    std::fprintf(f, "POINTS %zu double\n", mesh.points.size());
    for (const Vec3& p : mesh.points) std::fprintf(f, "%.17g %.17g %.17g\n", p.x, p.y, p.z);
    std::fprintf(f, "CELLS %zu %zu\n", tets + hexes, tets * 5 + hexes * 9);
    for (const Tet& t : mesh.tets) std::fprintf(f, "4 %u %u %u %u\n", t[0], t[1], t[2], t[3]);
    for (const Hex& h : mesh.hexes)
      std::fprintf(f, "8 %u %u %u %u %u %u %u %u\n", h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7]);
    std::fprintf(f, "CELL_TYPES %zu\n", tets + hexes);
    for (std::size_t i = 0; i < tets; ++i) std::fputs("10\n", f);
    for (std::size_t i = 0; i < hexes; ++i) std::fputs("12\n", f);
    std::fprintf(f, "POINT_DATA %zu\nSCALARS %s double 1\nLOOKUP_TABLE default\n", mesh.points.size(), name.c_str());
    for (double s : mesh.scalars) std::fprintf(f, "%.17g\n", s);
  });
}

}  // namespace tetcast
