// Writers for reconstructed surfaces and solids that io/ply_io.h and
// io/obj_io.h do not cover: GIFTI .surf.gii surfaces (libgiftiio; open in
// Connectome Workbench) and VTK XML UnstructuredGrid .vtu for tetrahedra
// (written by hand), plus a writer choosing the format by extension.  Every
// writer is atomic (io/file_io.h): on failure nothing is left at `path`.
// Formats and conventions: docs/formats.md "Surfaces".
#pragma once

#include <string>

#include "core/result.h"
#include "surfaces/tetrahedral_solid.h"
#include "surfaces/triangle_mesh.h"

namespace bf::io {

// Two data arrays: NIFTI_INTENT_POINTSET (float32 #V x 3, world mm) and
// NIFTI_INTENT_TRIANGLE (int32 #T x 3), GZip base64, with `structure` as
// AnatomicalStructurePrimary (e.g. "CortexRight"; empty: not written).
Status writeGiftiSurface(const std::string& path, const TriangleMesh& mesh, const std::string& structure = "");
// VTK XML UnstructuredGrid, ASCII, cell type 10 (VTK_TETRA).
Status writeVtu(const std::string& path, const TetrahedralSolid& solid);

// By the extension of `path`: .ply (binary little-endian, io/ply_io.h), .obj
// (io/obj_io.h), .surf.gii / .gii; anything else fails.
Status writeSurfaceByExtension(const std::string& path, const TriangleMesh& mesh, const std::string& structure = "");

}  // namespace bf::io
