// Surface and solid writers (see mesh_writers.h).
#include "io/mesh_writers.h"

// libgiftiio is C without extern "C" guards.
extern "C" {
#include <gifti_io.h>
}

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "io/file_io.h"
#include "io/obj_io.h"
#include "io/ply_io.h"

namespace bf::io {
namespace {

bool endsWith(const std::string& s, const char* e) {
  const size_t n = std::strlen(e);
  return s.size() >= n && s.compare(s.size() - n, n, e) == 0;
}

}  // namespace

Status writeGiftiSurface(const std::string& path, const TriangleMesh& mesh, const std::string& structure) {
  const int nv = static_cast<int>(mesh.vertices.size()), nt = static_cast<int>(mesh.triangles.size());
  if (nv == 0 || nt == 0) return Status::fail(path + ": GIFTI surface needs vertices and triangles");
  const int dims[2] = {nv, 3};
  gifti_image* gim = gifti_create_image(2, NIFTI_INTENT_POINTSET, NIFTI_TYPE_FLOAT32, 2, dims, 1);
  if (!gim) return Status::fail(path + ": GIFTI: cannot create the image");
  giiDataArray* points = gim->darray[0];
  giiDataArray* tris = gim->darray[1];
  // The second array was made like the first: retype it to int32 triangles.
  std::free(tris->data);
  tris->intent = NIFTI_INTENT_TRIANGLE;
  tris->datatype = NIFTI_TYPE_INT32;
  tris->dims[0] = nt;
  tris->dims[1] = 3;
  tris->nvals = 3LL * nt;
  gifti_datatype_sizes(tris->datatype, &tris->nbyper, nullptr);
  tris->data = std::calloc(static_cast<size_t>(tris->nvals), static_cast<size_t>(tris->nbyper));
  if (!tris->data) {
    gifti_free_image(gim);
    return Status::fail(path + ": GIFTI: out of memory");
  }
  for (giiDataArray* da : {points, tris}) {
    da->ind_ord = GIFTI_IND_ORD_ROW_MAJOR;
    da->encoding = GIFTI_ENCODING_B64GZ;
    da->endian = gifti_get_this_endian();
  }
  float* p = static_cast<float*>(points->data);
  for (int v = 0; v < nv; ++v)
    for (int c = 0; c < 3; ++c) p[3 * v + c] = static_cast<float>(mesh.vertices[v][c]);
  std::int32_t* t = static_cast<std::int32_t*>(tris->data);
  for (int f = 0; f < nt; ++f)
    for (int c = 0; c < 3; ++c) t[3 * f + c] = mesh.triangles[f][c];
  // World (template RAS) millimetres in and out: identity transform.
  if (gifti_add_empty_CS(points) == 0 && points->numCS > 0) {
    giiCoordSystem* cs = points->coordsys[0];
    cs->dataspace = gifti_strdup("NIFTI_XFORM_TALAIRACH");
    cs->xformspace = gifti_strdup("NIFTI_XFORM_TALAIRACH");
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) cs->xform[i][j] = i == j ? 1.0 : 0.0;
  }
  gifti_add_to_meta(&points->meta, "GeometricType", "Anatomical", 1);
  if (!structure.empty()) gifti_add_to_meta(&points->meta, "AnatomicalStructurePrimary", structure.c_str(), 1);
  const std::string temp = tempPathFor(path) + ".gii";
  gifti_set_zlevel(1);  // a third of the default level's time on a million vertices, and no bigger
  const int rc = gifti_write_image(gim, temp.c_str(), 1);
  gifti_free_image(gim);
  if (rc != 0) {
    discardTempFile(temp);
    return Status::fail(path + ": GIFTI write failed");
  }
  return commitTempFile(temp, path);
}

Status writeVtu(const std::string& path, const TetrahedralSolid& solid) {
  std::ostringstream out;
  out.precision(17);
  const size_t nv = solid.vertices.size(), nt = solid.tetrahedra.size();
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" << nv << "\" NumberOfCells=\"" << nt << "\">\n"
      << "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : solid.vertices) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  out << "        </DataArray>\n      </Points>\n      <Cells>\n"
      << "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& t : solid.tetrahedra) out << t[0] << ' ' << t[1] << ' ' << t[2] << ' ' << t[3] << '\n';
  out << "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (size_t i = 0; i < nt; ++i) out << 4 * (i + 1) << '\n';
  out << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (size_t i = 0; i < nt; ++i) out << "10\n";
  out << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  return writeFileAtomic(path, out.str());
}

Status writeSurfaceByExtension(const std::string& path, const TriangleMesh& mesh, const std::string& structure) {
  if (endsWith(path, ".ply")) return writePlyWithVertexData(path, mesh, {});
  if (endsWith(path, ".obj")) return writeObjMesh(path, mesh);
  if (endsWith(path, ".gii")) return writeGiftiSurface(path, mesh, structure);
  return Status::fail(path + ": unknown surface format (expected .ply, .obj or .surf.gii)");
}

}  // namespace bf::io
