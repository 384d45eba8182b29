// PLY reading (ASCII, binary little-endian) and binary writing with vertex
// data (see ply_io.h).  Format: G. Turk, "The PLY polygon file format" (1994).
#include "io/ply_io.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "io/file_io.h"

namespace bf::io {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64, kInvalid };

PlyType plyType(const std::string& s) {
  if (s == "char" || s == "int8") return PlyType::kInt8;
  if (s == "uchar" || s == "uint8") return PlyType::kUint8;
  if (s == "short" || s == "int16") return PlyType::kInt16;
  if (s == "ushort" || s == "uint16") return PlyType::kUint16;
  if (s == "int" || s == "int32") return PlyType::kInt32;
  if (s == "uint" || s == "uint32") return PlyType::kUint32;
  if (s == "float" || s == "float32") return PlyType::kFloat32;
  if (s == "double" || s == "float64") return PlyType::kFloat64;
  return PlyType::kInvalid;
}

int typeSize(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8: return 1;
    case PlyType::kInt16:
    case PlyType::kUint16: return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
    default: return 0;
  }
}

// Little-endian value at p (x86 and WASM are little-endian; memcpy avoids unaligned access).
double readBinary(const char* p, PlyType t) {
  switch (t) {
    case PlyType::kInt8: return static_cast<std::int8_t>(*p);
    case PlyType::kUint8: return static_cast<std::uint8_t>(*p);
    case PlyType::kInt16: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    case PlyType::kUint16: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    case PlyType::kInt32: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
    case PlyType::kUint32: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    case PlyType::kFloat32: { float v; std::memcpy(&v, p, 4); return v; }
    case PlyType::kFloat64: { double v; std::memcpy(&v, p, 8); return v; }
    default: return 0.0;
  }
}

struct Property {
  std::string name;
  PlyType type = PlyType::kInvalid;
  bool list = false;
  PlyType countType = PlyType::kInvalid;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
};

std::vector<std::string> words(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> w;
  for (std::string s; ss >> s;) w.push_back(s);
  return w;
}

// Reads one line from `bytes` at `pos` (without '\n' and a trailing '\r').
bool nextLine(const std::string& bytes, size_t& pos, std::string& line) {
  if (pos >= bytes.size()) return false;
  size_t end = bytes.find('\n', pos);
  if (end == std::string::npos) end = bytes.size();
  line.assign(bytes, pos, end - pos);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  pos = end + 1;
  return true;
}

// Collects vertices and faces as elements are read, with the checks and messages.
struct MeshBuilder {
  const std::string& name;
  TriangleMesh mesh;
  long long vertexCount = 0;
  std::string error;

  bool vertex(long long index, double x, double y, double z, const std::string& where) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      error = name + ": " + where + "vertex " + std::to_string(index) + ": non-finite coordinate";
      return false;
    }
    mesh.vertices.emplace_back(x, y, z);
    return true;
  }
  bool face(long long index, const std::vector<double>& corners, const std::string& where) {
    const std::string place = name + ": " + where + "face " + std::to_string(index) + ": ";
    if (corners.size() < 3) {
      error = place + "has " + std::to_string(corners.size()) + " vertices (at least 3 needed)";
      return false;
    }
    std::vector<int> ids;
    for (double c : corners) {
      if (c != std::floor(c) || c < 0 || c >= static_cast<double>(vertexCount)) {
        std::ostringstream v;
        v << c;
        error = place + "vertex index " + v.str() + " out of range (" + std::to_string(vertexCount) + " vertices)";
        return false;
      }
      ids.push_back(static_cast<int>(c));
    }
    for (size_t k = 1; k + 1 < ids.size(); ++k) {
      if (ids[0] == ids[k] || ids[k] == ids[k + 1] || ids[0] == ids[k + 1]) {
        error = place + "repeats vertex " + std::to_string(ids[0] == ids[k] || ids[0] == ids[k + 1] ? ids[0] : ids[k]);
        return false;
      }
      mesh.triangles.push_back({ids[0], ids[k], ids[k + 1]});
    }
    return true;
  }
};

}  // namespace

Result<TriangleMesh> parsePly(const std::string& bytes, const std::string& name) {
  auto fail = [&](const std::string& m) { return Result<TriangleMesh>::fail(name + ": " + m); };
  size_t pos = 0;
  std::string line;
  int lineNo = 0;
  if (!nextLine(bytes, pos, line) || line != "ply") return fail("line 1: not a PLY file (first line is not \"ply\")");
  ++lineNo;
  enum class Format { kNone, kAscii, kBinaryLE } format = Format::kNone;
  std::vector<Element> elements;
  bool ended = false;
  while (nextLine(bytes, pos, line)) {
    ++lineNo;
    const std::string at = "line " + std::to_string(lineNo) + ": ";
    const auto w = words(line);
    if (w.empty()) continue;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      ended = true;
      break;
    }
    if (w[0] == "format") {
      if (w.size() < 2) return fail(at + "format line without a format");
      if (w[1] == "ascii") format = Format::kAscii;
      else if (w[1] == "binary_little_endian") format = Format::kBinaryLE;
      else if (w[1] == "binary_big_endian") return fail(at + "binary_big_endian PLY is not supported (ASCII and binary_little_endian are)");
      else return fail(at + "unknown format \"" + w[1] + "\"");
    } else if (w[0] == "element") {
      if (w.size() != 3) return fail(at + "expected \"element NAME COUNT\"");
      char* end = nullptr;
      const long long count = std::strtoll(w[2].c_str(), &end, 10);
      if (*end != '\0' || count < 0 || count > (1LL << 31) - 1) return fail(at + "bad element count \"" + w[2] + "\"");
      for (const Element& other : elements)
        if (other.name == w[1]) return fail(at + "element \"" + w[1] + "\" declared twice");
      elements.push_back({w[1], count, {}});
    } else if (w[0] == "property") {
      if (elements.empty()) return fail(at + "property before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        p.list = true;
        p.countType = plyType(w[2]);
        p.type = plyType(w[3]);
        p.name = w[4];
        if (p.countType == PlyType::kInvalid || p.type == PlyType::kInvalid || p.countType == PlyType::kFloat32 ||
            p.countType == PlyType::kFloat64)
          return fail(at + "bad list property types \"" + w[2] + " " + w[3] + "\"");
      } else if (w.size() == 3) {
        p.type = plyType(w[1]);
        p.name = w[2];
        if (p.type == PlyType::kInvalid) return fail(at + "unknown property type \"" + w[1] + "\"");
      } else {
        return fail(at + "expected \"property TYPE NAME\" or \"property list COUNT_TYPE TYPE NAME\"");
      }
      elements.back().properties.push_back(p);
    } else {
      return fail(at + "unknown header keyword \"" + w[0] + "\"");
    }
  }
  if (!ended) return fail("header has no end_header line");
  if (format == Format::kNone) return fail("header has no format line");

  // Where x, y, z and the face list are.
  int vertexElement = -1, faceElement = -1, px = -1, py = -1, pz = -1, pf = -1;
  for (size_t e = 0; e < elements.size(); ++e) {
    const auto& el = elements[e];
    if (el.name == "vertex") {
      vertexElement = static_cast<int>(e);
      for (size_t k = 0; k < el.properties.size(); ++k) {
        if (el.properties[k].list) continue;
        if (el.properties[k].name == "x") px = static_cast<int>(k);
        if (el.properties[k].name == "y") py = static_cast<int>(k);
        if (el.properties[k].name == "z") pz = static_cast<int>(k);
      }
    } else if (el.name == "face") {
      faceElement = static_cast<int>(e);
      for (size_t k = 0; k < el.properties.size(); ++k)
        if (el.properties[k].list && (el.properties[k].name == "vertex_indices" || el.properties[k].name == "vertex_index"))
          pf = static_cast<int>(k);
    }
  }
  if (vertexElement < 0) return fail("header has no \"vertex\" element");
  if (px < 0 || py < 0 || pz < 0) return fail("element \"vertex\" lacks property x, y or z");
  if (faceElement < 0) return fail("header has no \"face\" element");
  if (pf < 0) return fail("element \"face\" has no list property vertex_indices");
  if (faceElement < vertexElement) return fail("element \"face\" comes before \"vertex\" (not supported)");

  MeshBuilder builder{name, {}, elements[vertexElement].count, {}};
  // Every vertex and face takes at least one byte of the file: a header's count cannot make us reserve more.
  builder.mesh.vertices.reserve(std::min<size_t>(elements[vertexElement].count, bytes.size()));
  builder.mesh.triangles.reserve(std::min<size_t>(elements[faceElement].count, bytes.size()));
  std::vector<double> values, corners;
  for (size_t e = 0; e < elements.size(); ++e) {
    const Element& el = elements[e];
    const bool isVertex = static_cast<int>(e) == vertexElement, isFace = static_cast<int>(e) == faceElement;
    for (long long i = 0; i < el.count; ++i) {
      values.clear();
      corners.clear();
      if (format == Format::kAscii) {
        if (!nextLine(bytes, pos, line))
          return fail("unexpected end of file in " + el.name + " " + std::to_string(i) + " (" +
                      std::to_string(el.count) + " expected)");
        ++lineNo;
        const char* s = line.c_str();
        auto number = [&](double& out) {
          while (*s == ' ' || *s == '\t') ++s;
          if (*s == '\0') return false;
          char* end = nullptr;
          out = std::strtod(s, &end);
          if (end == s || (*end != '\0' && *end != ' ' && *end != '\t')) return false;
          s = end;
          return true;
        };
        for (size_t k = 0; k < el.properties.size(); ++k) {
          const Property& p = el.properties[k];
          double v;
          if (!number(v))
            return fail("line " + std::to_string(lineNo) + " (" + el.name + " " + std::to_string(i) +
                        "): expected a number for property " + p.name);
          if (!p.list) {
            values.push_back(v);
            continue;
          }
          if (v < 0 || v != std::floor(v) || v > 1e6)
            return fail("line " + std::to_string(lineNo) + " (" + el.name + " " + std::to_string(i) +
                        "): bad list length for property " + p.name);
          values.push_back(0.0);
          for (int c = 0; c < static_cast<int>(v); ++c) {
            double x;
            if (!number(x))
              return fail("line " + std::to_string(lineNo) + " (" + el.name + " " + std::to_string(i) + "): list " +
                          p.name + " has fewer than " + std::to_string(static_cast<int>(v)) + " entries");
            if (static_cast<int>(k) == pf && isFace) corners.push_back(x);
          }
        }
        while (*s == ' ' || *s == '\t') ++s;
        if (*s != '\0')
          return fail("line " + std::to_string(lineNo) + " (" + el.name + " " + std::to_string(i) +
                      "): extra values after the last property");
      } else {
        for (size_t k = 0; k < el.properties.size(); ++k) {
          const Property& p = el.properties[k];
          auto need = [&](size_t n) { return pos + n <= bytes.size(); };
          if (!p.list) {
            if (!need(typeSize(p.type)))
              return fail("unexpected end of file in " + el.name + " " + std::to_string(i));
            values.push_back(readBinary(bytes.data() + pos, p.type));
            pos += typeSize(p.type);
            continue;
          }
          if (!need(typeSize(p.countType))) return fail("unexpected end of file in " + el.name + " " + std::to_string(i));
          const double n = readBinary(bytes.data() + pos, p.countType);
          pos += typeSize(p.countType);
          if (n < 0) return fail(el.name + " " + std::to_string(i) + ": negative list length");
          const size_t bytesNeeded = static_cast<size_t>(n) * typeSize(p.type);
          if (!need(bytesNeeded)) return fail("unexpected end of file in " + el.name + " " + std::to_string(i));
          if (static_cast<int>(k) == pf && isFace)
            for (int c = 0; c < static_cast<int>(n); ++c) corners.push_back(readBinary(bytes.data() + pos + c * typeSize(p.type), p.type));
          pos += bytesNeeded;
          values.push_back(0.0);
        }
      }
      const std::string prefix = format == Format::kAscii ? "line " + std::to_string(lineNo) + ": " : "";
      if (isVertex && !builder.vertex(i, values[px], values[py], values[pz], prefix))
        return Result<TriangleMesh>::fail(builder.error);
      if (isFace && !builder.face(i, corners, prefix)) return Result<TriangleMesh>::fail(builder.error);
    }
  }
  return std::move(builder.mesh);
}

Result<TriangleMesh> readPly(const std::string& path) {
  auto bytes = readTextFile(path);
  if (!bytes) return Result<TriangleMesh>::fail(bytes.message());
  return parsePly(*bytes, path);
}

Status writePlyWithVertexData(const std::string& path, const TriangleMesh& mesh,
                              const std::vector<NamedVertexArray>& arrays) {
  const size_t nv = mesh.vertices.size();
  for (const auto& a : arrays)
    if (a.values.size() != nv)
      return Status::fail(path + ": vertex array \"" + a.name + "\" has " + std::to_string(a.values.size()) +
                          " values for " + std::to_string(nv) + " vertices");
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment BrainForest\nelement vertex " + std::to_string(nv) +
                    "\nproperty float x\nproperty float y\nproperty float z\n";
  for (const auto& a : arrays) out += std::string("property ") + (a.integer ? "int " : "float ") + a.name + "\n";
  out += "element face " + std::to_string(mesh.triangles.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  const size_t start = out.size();
  out.resize(start + nv * 4 * (3 + arrays.size()) + mesh.triangles.size() * 13);
  char* p = &out[start];
  auto put = [&](const void* src, size_t n) {
    std::memcpy(p, src, n);
    p += n;
  };
  for (size_t v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(mesh.vertices[v][k]);
      put(&f, 4);
    }
    for (const auto& a : arrays) {
      if (a.integer) {
        const std::int32_t i = static_cast<std::int32_t>(a.values[v]);
        put(&i, 4);
      } else {
        const float f = static_cast<float>(a.values[v]);
        put(&f, 4);
      }
    }
  }
  for (const auto& t : mesh.triangles) {
    const std::uint8_t three = 3;
    put(&three, 1);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t i = t[k];
      put(&i, 4);
    }
  }
  return writeFileAtomic(path, out);
}

}  // namespace bf::io
