// GIFTI surfaces, metrics and labels through libgiftiio (see gifti_io.h).
#include "io/gifti_io.h"

// libgiftiio is C without extern "C" guards.
extern "C" {
#include <gifti_io.h>
}

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

#include "io/file_io.h"
#include "io/gifti_structure.h"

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

// Opens and parses `path`, or says why not.
Status readImage(const std::string& path, GiftiImage& image, GiftiStructure* structure = nullptr) {
  auto text = readTextFile(path);
  if (!text) return Status::fail(text.message());
  auto checked = checkGiftiStructure(*text, path);
  if (!checked) return Status::fail(checked.message());
  if (structure) *structure = std::move(*checked);
  gifti_set_verb(0);  // messages are ours
  image.gim = gifti_read_image(path.c_str(), 1);
  if (!image.gim) return Status::fail(path + ": not a readable GIFTI file (libgiftiio failed to parse it)");
  return Status::ok();
}

// #V of a per-vertex array: 1-D, or 2-D with one column; -1 otherwise.
long long vertexCount(const giiDataArray* da) {
  if (!da->data) return -1;
  if (da->num_dim == 1) return da->dims[0];
  if (da->num_dim == 2 && da->dims[1] == 1) return da->dims[0];
  return -1;
}

const char* metaValue(const giiMetaData& meta, const char* name) {
  for (int i = 0; i < meta.length; ++i)
    if (meta.name[i] && meta.value[i] && std::strcmp(meta.name[i], name) == 0) return meta.value[i];
  return nullptr;
}

std::string keyText(int key) { return std::to_string(key); }

// The map name Workbench shows: the file name without folders and ".label.gii".
std::string labelMapName(const std::string& path) {
  std::string name = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  const std::string ext = ".label.gii";
  if (name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0)
    name.resize(name.size() - ext.size());
  return name;
}

}  // namespace

Result<TriangleMesh> readGiftiSurface(const std::string& path) {
  GiftiImage image;
  if (Status s = readImage(path, image); !s) return Result<TriangleMesh>::failFrom(s);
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
  // zlib level 1: a third of the default level's time on a million vertices, and no bigger.
  gifti_set_zlevel(1);
  if (gifti_write_image(image.gim, temp.c_str(), 1) != 0) {
    discardTempFile(temp);
    return Status::fail(path + ": cannot write GIFTI file");
  }
  return commitTempFile(temp, path);
}

Result<std::vector<NamedVertexArray>> readGiftiMetrics(const std::string& path) {
  using R = Result<std::vector<NamedVertexArray>>;
  GiftiImage image;
  if (Status s = readImage(path, image); !s) return R::failFrom(s);
  std::vector<NamedVertexArray> arrays;
  for (int i = 0; i < image.gim->numDA; ++i) {
    const giiDataArray* da = image.gim->darray[i];
    if (da->intent == NIFTI_INTENT_POINTSET || da->intent == NIFTI_INTENT_TRIANGLE || da->intent == NIFTI_INTENT_LABEL)
      continue;
    const std::string where = path + ": data array " + std::to_string(i);
    const long long nv = vertexCount(da);
    if (nv < 0) return R::fail(where + ": not one value per vertex (#V or #V x 1)");
    if (da->datatype != NIFTI_TYPE_FLOAT32 && da->datatype != NIFTI_TYPE_FLOAT64 && da->datatype != NIFTI_TYPE_INT32)
      return R::fail(where + ": data type " + std::to_string(da->datatype) + " is not float32, float64 or int32");
    if (!arrays.empty() && static_cast<long long>(arrays[0].values.size()) != nv)
      return R::fail(where + ": " + std::to_string(nv) + " values, array \"" + arrays[0].name + "\" has " +
                     std::to_string(arrays[0].values.size()));
    NamedVertexArray a;
    const char* name = metaValue(da->meta, "Name");
    a.name = name ? name : "";
    a.integer = da->datatype == NIFTI_TYPE_INT32;
    a.values.resize(nv);
    for (long long v = 0; v < nv; ++v) a.values[v] = at(da, v, 0, 1);
    arrays.push_back(std::move(a));
  }
  if (arrays.empty()) {
    for (int i = 0; i < image.gim->numDA; ++i)
      if (image.gim->darray[i]->intent == NIFTI_INTENT_POINTSET)
        return R::fail(path + ": no metric data array (a surface file?)");
    for (int i = 0; i < image.gim->numDA; ++i)
      if (image.gim->darray[i]->intent == NIFTI_INTENT_LABEL)
        return R::fail(path + ": no metric data array (a label file?)");
    return R::fail(path + ": no metric data array");
  }
  return arrays;
}

GiftiLabel labelWithColour(int key, std::string name) {
  GiftiLabel label;
  label.key = key;
  label.name = std::move(name);
  if (key == 0) {
    label.rgba[0] = label.rgba[1] = label.rgba[2] = 0.6f;
    return label;
  }
  constexpr double kGoldenAngleDeg = 137.50776405003785;  // 360 (1 - 1 / phi)
  constexpr double kValue[4] = {0.95, 0.75, 0.85, 0.65};
  const double s = 0.7, v = kValue[((key % 4) + 4) % 4];
  double h = std::fmod(key * kGoldenAngleDeg, 360.0);
  if (h < 0) h += 360.0;
  // HSV to RGB (Foley & van Dam 13.3.4).
  const double c = v * s, hp = h / 60.0, x = c * (1 - std::fabs(std::fmod(hp, 2.0) - 1)), m = v - c;
  double rgb[3];
  switch (static_cast<int>(hp) % 6) {
    case 0: rgb[0] = c, rgb[1] = x, rgb[2] = 0; break;
    case 1: rgb[0] = x, rgb[1] = c, rgb[2] = 0; break;
    case 2: rgb[0] = 0, rgb[1] = c, rgb[2] = x; break;
    case 3: rgb[0] = 0, rgb[1] = x, rgb[2] = c; break;
    case 4: rgb[0] = x, rgb[1] = 0, rgb[2] = c; break;
    default: rgb[0] = c, rgb[1] = 0, rgb[2] = x; break;
  }
  for (int k = 0; k < 3; ++k) label.rgba[k] = static_cast<float>(rgb[k] + m);
  return label;
}

std::vector<GiftiLabel> gyralLabelTable(const GyralAnatomy& anatomy) {
  std::vector<GiftiLabel> table{labelWithColour(0, "non-neocortex")};
  for (const Gyrus& g : anatomy.gyri) table.push_back(labelWithColour(g.id, g.name));
  return table;
}

Status writeGiftiLabels(const std::string& path, const std::vector<int>& keys, const std::vector<GiftiLabel>& table,
                        const std::string& anatomicalStructure) {
  if (keys.empty()) return Status::fail(path + ": no vertices to label");
  if (table.empty()) return Status::fail(path + ": empty label table");
  std::set<int> known;
  for (size_t i = 0; i < table.size(); ++i) {
    const GiftiLabel& l = table[i];
    const std::string where = path + ": label table entry " + std::to_string(i) + " (key " + keyText(l.key) + ")";
    if (!known.insert(l.key).second) return Status::fail(where + ": key repeats an earlier entry");
    for (float c : l.rgba)
      if (!(c >= 0 && c <= 1)) return Status::fail(where + ": colour component " + std::to_string(c) + " is not in [0, 1]");
    if (l.name.find("]]>") != std::string::npos) return Status::fail(where + ": name contains \"]]>\"");
  }
  for (size_t v = 0; v < keys.size(); ++v)
    if (!known.count(keys[v]))
      return Status::fail(path + ": vertex " + std::to_string(v) + ": key " + keyText(keys[v]) + " is not in the label table");

  gifti_set_verb(0);
  GiftiImage image;
  const int dims[1] = {static_cast<int>(keys.size())};
  image.gim = gifti_create_image(1, NIFTI_INTENT_LABEL, NIFTI_TYPE_INT32, 1, dims, 1);
  if (!image.gim) return Status::fail(path + ": libgiftiio could not create the image");
  giiDataArray* da = image.gim->darray[0];
  da->encoding = GIFTI_ENCODING_B64GZ;
  da->endian = GIFTI_ENDIAN_LITTLE;
  da->ind_ord = GIFTI_IND_ORD_ROW_MAJOR;
  gifti_add_to_meta(&da->meta, "Name", labelMapName(path).c_str(), 1);
  if (!anatomicalStructure.empty())
    gifti_add_to_meta(&image.gim->meta, "AnatomicalStructurePrimary", anatomicalStructure.c_str(), 1);
  std::copy(keys.begin(), keys.end(), static_cast<int*>(da->data));
  // gifti_free_image frees the table with free(): allocate it with malloc.
  giiLabelTable& lt = image.gim->labeltable;
  const int n = static_cast<int>(table.size());
  lt.length = n;
  lt.key = static_cast<int*>(std::calloc(n, sizeof(int)));
  lt.label = static_cast<char**>(std::calloc(n, sizeof(char*)));
  lt.rgba = static_cast<float*>(std::calloc(4 * static_cast<size_t>(n), sizeof(float)));
  if (!lt.key || !lt.label || !lt.rgba) return Status::fail(path + ": out of memory for the label table");
  for (int i = 0; i < n; ++i) {
    lt.key[i] = table[i].key;
    lt.label[i] = strdup(table[i].name.c_str());
    if (!lt.label[i]) return Status::fail(path + ": out of memory for the label table");
    for (int c = 0; c < 4; ++c) lt.rgba[4 * i + c] = table[i].rgba[c];
  }
  const std::string temp = tempPathFor(path);
  // zlib level 1: a third of the default level's time on a million vertices, and no bigger.
  gifti_set_zlevel(1);
  if (gifti_write_image(image.gim, temp.c_str(), 1) != 0) {
    discardTempFile(temp);
    return Status::fail(path + ": cannot write GIFTI file");
  }
  return commitTempFile(temp, path);
}

Result<GiftiLabelFile> readGiftiLabels(const std::string& path) {
  using R = Result<GiftiLabelFile>;
  GiftiImage image;
  GiftiStructure structure;
  if (Status s = readImage(path, image, &structure); !s) return R::failFrom(s);
  const giiDataArray* labels = nullptr;
  for (int i = 0; i < image.gim->numDA; ++i) {
    const giiDataArray* da = image.gim->darray[i];
    if (da->intent != NIFTI_INTENT_LABEL) continue;
    if (labels) return R::fail(path + ": more than one NIFTI_INTENT_LABEL data array (expected one)");
    labels = da;
  }
  if (!labels) return R::fail(path + ": no NIFTI_INTENT_LABEL data array (not a label file)");
  const long long nv = vertexCount(labels);
  if (nv < 0) return R::fail(path + ": the label array is not one value per vertex (#V or #V x 1)");
  if (labels->datatype != NIFTI_TYPE_INT32 && labels->datatype != NIFTI_TYPE_UINT32)
    return R::fail(path + ": label data type " + std::to_string(labels->datatype) + " is not int32");
  const giiLabelTable& lt = image.gim->labeltable;
  if (lt.length <= 0 || !lt.key || !lt.label) return R::fail(path + ": no label table (or an empty one)");
  if (lt.length != structure.labels)
    return R::fail(path + ": the label table has " + std::to_string(structure.labels) + " <Label> elements, libgiftiio read " +
                   std::to_string(lt.length));
  GiftiLabelFile file;
  std::map<int, int> entryOfKey;
  for (int i = 0; i < lt.length; ++i) {
    const std::string where = path + ": label table entry " + std::to_string(i) + " (key " + keyText(lt.key[i]) + ")";
    if (!entryOfKey.emplace(lt.key[i], i).second) return R::fail(where + ": key repeats an earlier entry");
    GiftiLabel l = labelWithColour(lt.key[i], lt.label[i] ? lt.label[i] : "");
    // The colours as the structure check read them (libgiftiio's array may be shorter than its count).
    if (structure.labelColours) {
      for (int c = 0; c < 4; ++c) {
        l.rgba[c] = structure.colours[i][c];
        if (!(l.rgba[c] >= 0 && l.rgba[c] <= 1))
          return R::fail(where + ": colour component " + std::to_string(l.rgba[c]) + " is not in [0, 1]");
      }
    }
    file.table.push_back(std::move(l));
  }
  file.keys.resize(nv);
  for (long long v = 0; v < nv; ++v) {
    const double key = at(labels, v, 0, 1);
    if (key > 2147483647.0 || !entryOfKey.count(static_cast<int>(key)))
      return R::fail(path + ": vertex " + std::to_string(v) + ": key " + std::to_string(static_cast<long long>(key)) +
                     " is not in the label table");
    file.keys[v] = static_cast<int>(key);
  }
  return file;
}

}  // namespace bf::io
