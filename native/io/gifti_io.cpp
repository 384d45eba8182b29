// GIFTI surface reading and metric writing through libgiftiio (see gifti_io.h).
#include "io/gifti_io.h"

// libgiftiio is C without extern "C" guards.
extern "C" {
#include <gifti_io.h>
}

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "io/file_io.h"

namespace bf::io {
namespace {

// Owns a gifti_image.
struct GiftiImage {
  gifti_image* gim = nullptr;
  ~GiftiImage() {
    if (gim) gifti_free_image(gim);
  }
};

// Value `i` of row `row`, column `col` of a #rows x cols array in either index order.
double at(const giiDataArray* da, long long row, int col, int cols) {
  const long long rows = da->dims[0];
  const long long k = da->ind_ord == GIFTI_IND_ORD_COL_MAJOR ? col * rows + row : row * cols + col;
  switch (da->datatype) {
    case NIFTI_TYPE_FLOAT32: return static_cast<const float*>(da->data)[k];
    case NIFTI_TYPE_FLOAT64: return static_cast<const double*>(da->data)[k];
    case NIFTI_TYPE_INT32: return static_cast<const int*>(da->data)[k];
    case NIFTI_TYPE_UINT32: return static_cast<const unsigned*>(da->data)[k];
    default: return NAN;
  }
}

}  // namespace

Result<TriangleMesh> readGiftiSurface(const std::string& path) {
  if (!std::ifstream(path)) return Result<TriangleMesh>::fail(path + ": cannot open: " + std::strerror(errno));
  gifti_set_verb(0);  // messages are ours
  GiftiImage image;
  image.gim = gifti_read_image(path.c_str(), 1);
  if (!image.gim) return Result<TriangleMesh>::fail(path + ": not a readable GIFTI file (libgiftiio failed to parse it)");
  const giiDataArray* points = nullptr;
  const giiDataArray* triangles = nullptr;
  for (int i = 0; i < image.gim->numDA; ++i) {
    const giiDataArray* da = image.gim->darray[i];
    if (da->intent == NIFTI_INTENT_POINTSET && !points) points = da;
    if (da->intent == NIFTI_INTENT_TRIANGLE && !triangles) triangles = da;
  }
  if (!points) return Result<TriangleMesh>::fail(path + ": no NIFTI_INTENT_POINTSET data array (not a surface; a metric file?)");
  if (!triangles) return Result<TriangleMesh>::fail(path + ": no NIFTI_INTENT_TRIANGLE data array");
  if (points->num_dim != 2 || points->dims[1] != 3 || !points->data)
    return Result<TriangleMesh>::fail(path + ": POINTSET array is not #V x 3");
  if (triangles->num_dim != 2 || triangles->dims[1] != 3 || !triangles->data)
    return Result<TriangleMesh>::fail(path + ": TRIANGLE array is not #T x 3");
  if (points->datatype != NIFTI_TYPE_FLOAT32 && points->datatype != NIFTI_TYPE_FLOAT64)
    return Result<TriangleMesh>::fail(path + ": POINTSET data type " + std::to_string(points->datatype) +
                                      " is not float32 or float64");
  if (triangles->datatype != NIFTI_TYPE_INT32 && triangles->datatype != NIFTI_TYPE_UINT32)
    return Result<TriangleMesh>::fail(path + ": TRIANGLE data type " + std::to_string(triangles->datatype) +
                                      " is not int32");
  TriangleMesh mesh;
  const long long nv = points->dims[0], nt = triangles->dims[0];
  mesh.vertices.resize(nv);
  for (long long v = 0; v < nv; ++v) {
    for (int k = 0; k < 3; ++k) mesh.vertices[v][k] = at(points, v, k, 3);
    if (!mesh.vertices[v].allFinite())
      return Result<TriangleMesh>::fail(path + ": vertex " + std::to_string(v) + ": non-finite coordinate");
  }
  mesh.triangles.resize(nt);
  for (long long t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) {
      const double idx = at(triangles, t, k, 3);
      if (idx < 0 || idx >= static_cast<double>(nv))
        return Result<TriangleMesh>::fail(path + ": triangle " + std::to_string(t) + ": vertex index " +
                                          std::to_string(static_cast<long long>(idx)) + " out of range (" +
                                          std::to_string(nv) + " vertices)");
      mesh.triangles[t][k] = static_cast<int>(idx);
    }
  return mesh;
}

Status writeGiftiMetrics(const std::string& path, const std::vector<NamedVertexArray>& arrays) {
  if (arrays.empty()) return Status::fail(path + ": no arrays to write");
  const size_t nv = arrays[0].values.size();
  for (const auto& a : arrays)
    if (a.values.size() != nv)
      return Status::fail(path + ": array \"" + a.name + "\" has " + std::to_string(a.values.size()) + " values, \"" +
                          arrays[0].name + "\" has " + std::to_string(nv));
  gifti_set_verb(0);
  GiftiImage image;
  const int dims[1] = {static_cast<int>(nv)};
  image.gim = gifti_create_image(static_cast<int>(arrays.size()), NIFTI_INTENT_NONE, NIFTI_TYPE_FLOAT32, 1, dims, 1);
  if (!image.gim) return Status::fail(path + ": libgiftiio could not create the image");
  for (size_t i = 0; i < arrays.size(); ++i) {
    giiDataArray* da = image.gim->darray[i];
    da->encoding = GIFTI_ENCODING_B64GZ;
    da->endian = GIFTI_ENDIAN_LITTLE;
    da->ind_ord = GIFTI_IND_ORD_ROW_MAJOR;
    gifti_add_to_meta(&da->meta, "Name", arrays[i].name.c_str(), 1);
    float* data = static_cast<float*>(da->data);
    for (size_t v = 0; v < nv; ++v) data[v] = static_cast<float>(arrays[i].values[v]);
  }
  const std::string temp = tempPathFor(path);
  if (gifti_write_image(image.gim, temp.c_str(), 1) != 0) {
    discardTempFile(temp);
    return Status::fail(path + ": cannot write GIFTI file");
  }
  return commitTempFile(temp, path);
}

}  // namespace bf::io
