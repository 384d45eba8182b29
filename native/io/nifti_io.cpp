// NIfTI-1 reading and writing through niftiio (see nifti_io.h).
//
// niftiio reports problems by printing to stderr and returning null, so the
// file is checked here first (exists, readable, header magic) to turn the
// common failures into one clear message, and niftiio's own chatter is muted.
#include "io/nifti_io.h"

#include <nifti1_io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>

#include "core/json.h"
#include "io/file_io.h"

namespace bf::io {
namespace {

struct NiftiDeleter {
  void operator()(nifti_image* p) const { nifti_image_free(p); }
};
using NiftiPtr = std::unique_ptr<nifti_image, NiftiDeleter>;

Eigen::Matrix4d toEigen(const mat44& m) {
  Eigen::Matrix4d e;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) e(r, c) = m.m[r][c];
  return e;
}

mat44 toMat44(const Eigen::Matrix4d& e) {
  mat44 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.m[r][c] = static_cast<float>(e(r, c));
  return m;
}

Result<NiftiPtr> openImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return Result<NiftiPtr>::fail(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) return Result<NiftiPtr>::fail(path + ": is a directory");
  nifti_set_debug_level(0);
  if (is_nifti_file(path.c_str()) <= 0)
    return Result<NiftiPtr>::fail(path + ": not a NIfTI-1 file (bad header or magic)");
  // Header first; the voxel data is read here rather than by niftiio, which
  // silently zero-fills a truncated file.
  NiftiPtr nim(nifti_image_read(path.c_str(), 0));
  if (!nim) return Result<NiftiPtr>::fail(path + ": cannot read the NIfTI header (corrupt file)");
  if (nim->ndim < 3 && nim->nz < 1) return Result<NiftiPtr>::fail(path + ": not a 3D volume");
  if (nim->nt > 1 || nim->nu > 1) return Result<NiftiPtr>::fail(path + ": 4D volumes are not supported (nt=" +
                                                                std::to_string(nim->nt) + ")");
  if (nim->nx < 1 || nim->ny < 1 || nim->nz < 1) return Result<NiftiPtr>::fail(path + ": empty volume");
  const size_t need = static_cast<size_t>(nim->nvox) * static_cast<size_t>(nim->nbyper);
  znzFile f = znzopen(nim->iname, "rb", nifti_is_gzfile(nim->iname));
  if (znz_isnull(f)) return Result<NiftiPtr>::fail(path + ": cannot open the voxel data");
  if (znzseek(f, nim->iname_offset, SEEK_SET) < 0) {
    znzclose(f);
    return Result<NiftiPtr>::fail(path + ": voxel data offset " + std::to_string(nim->iname_offset) + " is past the end");
  }
  // The header's dimensions are a claim: an uncompressed file must hold the
  // bytes they imply, and a compressed one is read in chunks into a buffer
  // that grows with what actually arrives, so a corrupt header cannot make us
  // allocate gigabytes.
  const bool gz = nifti_is_gzfile(nim->iname);
  if (!gz) {
    const auto size = std::filesystem::file_size(nim->iname, ec);
    const auto offset = static_cast<uintmax_t>(std::max<int64_t>(0, nim->iname_offset));
    if (!ec && (size < offset || size - offset < need)) {
      znzclose(f);
      return Result<NiftiPtr>::fail(path + ": truncated: the header's dimensions need " + std::to_string(need) +
                                    " bytes of voxel data, the file holds " +
                                    std::to_string(size < offset ? 0 : size - offset));
    }
  }
  constexpr size_t kChunk = size_t(64) << 20;
  size_t capacity = std::max<size_t>(1, gz ? std::min(need, kChunk) : need), got = 0;
  nim->data = std::malloc(capacity);
  while (nim->data && got < need) {
    if (got == capacity) {
      capacity = std::min(need, 2 * capacity);
      void* grown = std::realloc(nim->data, capacity);
      if (!grown) break;  // the old block stays owned by nim, freed with it
      nim->data = grown;
    }
    const size_t n = znzread(static_cast<char*>(nim->data) + got, 1, std::min(capacity - got, kChunk), f);
    if (n == 0) break;
    got += n;
  }
  znzclose(f);
  if (!nim->data || (got < need && got == capacity))
    return Result<NiftiPtr>::fail(path + ": out of memory for " + std::to_string(need) + " bytes of voxel data");
  if (got < need)
    return Result<NiftiPtr>::fail(path + ": truncated: " + std::to_string(got) + " of " + std::to_string(need) +
                                  " bytes of voxel data");
  if (nim->byteorder != nifti_short_order() && nim->swapsize > 1)
    nifti_swap_Nbytes(nim->nvox, nim->swapsize, nim->data);
  return nim;
}

// The sform when set, else the qform, else the voxel sizes alone (NIfTI
// "method 1"), so that every file gets a world frame in millimetres.
Eigen::Matrix4d worldTransform(const nifti_image& nim) {
  if (nim.sform_code > 0) return toEigen(nim.sto_xyz);
  if (nim.qform_code > 0) return toEigen(nim.qto_xyz);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = nim.dx > 0 ? nim.dx : 1;
  m(1, 1) = nim.dy > 0 ? nim.dy : 1;
  m(2, 2) = nim.dz > 0 ? nim.dz : 1;
  return m;
}

// Converts n stored values; false (with the first offending voxel in `bad`)
// when a value, once scaled, lies outside what Out can hold (converting it
// would be undefined behaviour; such a value in a label or intensity volume
// is corruption).  Non-finite intensities read as 0, as before.
template <class Out, class In>
bool convert(const void* data, size_t n, std::vector<Out>& out, double slope, double inter, bool mask, size_t& bad,
             double& badValue) {
  const In* p = static_cast<const In*>(data);
  const double lo = static_cast<double>(std::numeric_limits<Out>::lowest());
  const double hi = static_cast<double>(std::numeric_limits<Out>::max());
  for (size_t i = 0; i < n; ++i) {
    double v = static_cast<double>(p[i]);
    if (mask) {
      out[i] = static_cast<Out>(v != 0 && std::isfinite(v) ? 1 : 0);
      continue;
    }
    v = v * slope + inter;
    if (!std::isfinite(v)) v = 0;
    if (v < lo || v > hi) {
      bad = i;
      badValue = v;
      return false;
    }
    out[i] = static_cast<Out>(v);
  }
  return true;
}

template <class T>
Result<Volume<T>> readVolume(const std::string& path, bool mask, bool integer) {
  auto opened = openImage(path);
  if (!opened) return Result<Volume<T>>::failFrom(opened);
  nifti_image& nim = **opened;
  Volume<T> vol({static_cast<int>(nim.nx), static_cast<int>(nim.ny), static_cast<int>(nim.nz)},
                worldTransform(nim));
  double slope = (nim.scl_slope != 0 && std::isfinite(nim.scl_slope)) ? nim.scl_slope : 1.0;
  double inter = std::isfinite(nim.scl_inter) ? nim.scl_inter : 0.0;
  if (integer) { slope = 1.0; inter = 0.0; }  // labels are stored values, not scaled intensities
  const size_t n = vol.size();
  size_t bad = 0;
  double badValue = 0;
  bool ok = true;
  switch (nim.datatype) {
    case DT_UINT8: ok = convert<T, uint8_t>(nim.data, n, vol.data, slope, inter, mask, bad, badValue); break;
    case DT_INT8: ok = convert<T, int8_t>(nim.data, n, vol.data, slope, inter, mask, bad, badValue); break;
    case DT_INT16: ok = convert<T, int16_t>(nim.data, n, vol.data, slope, inter, mask, bad, badValue); break;
    case DT_UINT16: ok = convert<T, uint16_t>(nim.data, n, vol.data, slope, inter, mask, bad, badValue); break;
    case DT_INT32: ok = convert<T, int32_t>(nim.data, n, vol.data, slope, inter, mask, bad, badValue); break;
    case DT_UINT32: ok = convert<T, uint32_t>(nim.data, n, vol.data, slope, inter, mask, bad, badValue); break;
    case DT_INT64: ok = convert<T, int64_t>(nim.data, n, vol.data, slope, inter, mask, bad, badValue); break;
    case DT_UINT64: ok = convert<T, uint64_t>(nim.data, n, vol.data, slope, inter, mask, bad, badValue); break;
    case DT_FLOAT32: ok = convert<T, float>(nim.data, n, vol.data, slope, inter, mask, bad, badValue); break;
    case DT_FLOAT64: ok = convert<T, double>(nim.data, n, vol.data, slope, inter, mask, bad, badValue); break;
    default:
      return Result<Volume<T>>::fail(path + ": unsupported NIfTI datatype " + std::to_string(nim.datatype) +
                                     " (" + nifti_datatype_string(nim.datatype) + ")");
  }
  if (!ok) {
    const size_t i = bad % vol.dims[0], j = (bad / vol.dims[0]) % vol.dims[1],
                 k = bad / (static_cast<size_t>(vol.dims[0]) * vol.dims[1]);
    return Result<Volume<T>>::fail(path + ": voxel (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                                   std::to_string(k) + ") holds " + formatNumber(badValue) + ", outside the " +
                                   (integer ? "32-bit label" : "32-bit float") + " range");
  }
  return vol;
}

template <class T>
Status writeVolume(const std::string& path, const Volume<T>& vol, int datatype) {
  if (vol.size() == 0) return Status::fail(path + ": refusing to write an empty volume");
  int dims[8] = {3, vol.dims[0], vol.dims[1], vol.dims[2], 1, 1, 1, 1};
  NiftiPtr nim(nifti_make_new_nim(dims, datatype, 0));
  if (!nim) return Status::fail(path + ": cannot create NIfTI header");
  const Eigen::Vector3d spacing = vol.spacing();
  nim->dx = nim->pixdim[1] = static_cast<float>(spacing.x());
  nim->dy = nim->pixdim[2] = static_cast<float>(spacing.y());
  nim->dz = nim->pixdim[3] = static_cast<float>(spacing.z());
  nim->xyz_units = NIFTI_UNITS_MM;
  nim->sform_code = NIFTI_XFORM_SCANNER_ANAT;
  nim->qform_code = NIFTI_XFORM_SCANNER_ANAT;
  nim->sto_xyz = toMat44(vol.voxelToWorld);
  nim->sto_ijk = nifti_mat44_inverse(nim->sto_xyz);
  nifti_mat44_to_quatern(nim->sto_xyz, &nim->quatern_b, &nim->quatern_c, &nim->quatern_d, &nim->qoffset_x,
                         &nim->qoffset_y, &nim->qoffset_z, nullptr, nullptr, nullptr, &nim->qfac);
  nim->qto_xyz = nifti_quatern_to_mat44(nim->quatern_b, nim->quatern_c, nim->quatern_d, nim->qoffset_x,
                                        nim->qoffset_y, nim->qoffset_z, nim->dx, nim->dy, nim->dz, nim->qfac);
  nim->qto_ijk = nifti_mat44_inverse(nim->qto_xyz);
  // niftiio frees `data` with the image; hand it a malloc'd copy.
  nim->data = std::malloc(vol.size() * sizeof(T));
  if (!nim->data) return Status::fail(path + ": out of memory");
  std::memcpy(nim->data, vol.data.data(), vol.size() * sizeof(T));

  // niftiio would print its own error for a missing directory; say it once, here.
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code dirError;
  if (!parent.empty() && !std::filesystem::is_directory(parent, dirError))
    return Status::fail(path + ": cannot write: directory " + parent.string() + " does not exist");
  const std::string temp = tempPathFor(path);
  if (nifti_set_filenames(nim.get(), temp.c_str(), 0, 1) != 0) return Status::fail(path + ": bad file name");
  nifti_image_write(nim.get());
  std::error_code ec;
  // A NIfTI-1 header alone is 348 bytes; gzip can make a small volume shorter.
  const bool gz = temp.size() > 3 && temp.compare(temp.size() - 3, 3, ".gz") == 0;
  const uintmax_t minimum = gz ? 20 : 348;
  if (!std::filesystem::exists(temp, ec) || std::filesystem::file_size(temp, ec) < minimum) {
    discardTempFile(temp);
    return Status::fail(path + ": cannot write NIfTI file");
  }
  return commitTempFile(temp, path);
}

}  // namespace

Result<ScalarVolume> readScalarVolume(const std::string& path) { return readVolume<float>(path, false, false); }
Result<MaskVolume> readMaskVolume(const std::string& path) { return readVolume<uint8_t>(path, true, false); }
Result<LabelVolume> readLabelVolume(const std::string& path) { return readVolume<int32_t>(path, false, true); }

Status writeMaskVolume(const std::string& path, const MaskVolume& v) { return writeVolume(path, v, DT_UINT8); }
Status writeLabelVolume(const std::string& path, const LabelVolume& v) { return writeVolume(path, v, DT_INT32); }
Status writeScalarVolume(const std::string& path, const ScalarVolume& v) {
  return writeVolume(path, v, DT_FLOAT32);
}

}  // namespace bf::io
