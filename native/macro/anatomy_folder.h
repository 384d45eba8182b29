// Reading the anatomy folder, the input of the macro-element stage (issue 15,
// step 1: docs/formats.md "Gyral anatomy" and the refusals of "Macro
// elements"): the six files written by `brainforest anatomy` loaded into one
// struct and cross-checked, so that the stage's later steps can index gyri,
// vertices and columns without checking again.  Each file is read with its own
// reader (readMesh, readGiftiLabels, readGiftiMetrics, parseAnatomyJson); what
// this file adds is that the six belong together.
//
// Checks, in this order, each failure one line naming the file, the place in it
// and the problem (no partial result):
//  1. every file present ("DIR: missing white.columns.func.gii (not an anatomy
//     folder)"), then each read by its reader (the reader's message, which
//     names the path; anatomy.json's as "DIR/anatomy.json: invalid anatomy: ...",
//     its reader having checked ids, lobes, neighbours and boundaries);
//  2. each surface closed, manifold, oriented outward and of one component
//     (what the anatomy stage requires of its inputs and keeps); each label
//     file has one key per vertex of its surface, the columns file
//     arrays x, y, z of one value per white vertex, all finite;
//  3. every label key is 0 or a gyrus id of anatomy.json;
//  4. on each surface every gyrus that has vertices is one disk (connected,
//     complement connected: gyral_disk_cleaning.h), else the first gyrus that
//     is not is named with its component and hole counts.  That is the disk
//     test of a genus-0 surface (the build's are); on a surface with a handle
//     a gyrus holding the handle would pass it;
//  5. every column end within kColumnEndToleranceMm of the pial surface
//     (the first white vertex farther off is named, with its distance);
//  6. every point of a line of symmetry or rib of the white surface within
//     kLineOnWhiteToleranceMm of the white surface (they were traced on its
//     edges; the pial copies were carried along columns and are not checked).
// The two surfaces may have different vertex counts: the anatomy stage keeps
// each input's vertices, and every per-vertex file is indexed by one surface
// only (the columns by the white).
#pragma once

#include <string>

#include "anatomy/gyral_anatomy.h"
#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

// The anatomy stage writes column ends on the pial surface up to its float32 files' rounding (~1e-5 mm at
// 100 mm) and measures them within 1e-3 mm; 0.01 mm leaves room for that and still catches columns of
// another pial surface (the nesting repair moves vertices by up to 0.25 mm a round).
constexpr double kColumnEndToleranceMm = 0.01;
// Lines traced on the white's edges, written as doubles, against the white read back as float32.
constexpr double kLineOnWhiteToleranceMm = 1e-3;

struct AnatomyFolder {
  std::string hemisphere;  // anatomy.json's: "left" or "right"
  TriangleMesh white, pial;
  // anatomy.json's hierarchy and lines, with its per-vertex arrays filled from the GIFTI files:
  // whiteLabels (#V white), pialLabels (#V pial), each 0 or a gyrus id (gyri[id - 1]), and columnEnds
  // (#V white: where the column starting at each white vertex ends on the pial surface, world mm).
  GyralAnatomy anatomy;
};

// `dir` holds pial.surf.gii, white.surf.gii, pial.gyri.label.gii, white.gyri.label.gii,
// white.columns.func.gii and anatomy.json.  Messages name the files as dir + "/" + file.
Result<AnatomyFolder> readAnatomyFolder(const std::string& dir);

}  // namespace bf
