// The folded anatomy phantom: a white/pial surface pair whose fundi and
// crests are analytic circles, an atlas whose region borders are displaced a
// known arc from the fundi, and an unlabelled medial wall, for the tests of
// the anatomy, macro-element and element stages (thesis V-B/C/D, VI-A/B: the
// sulcal boundaries follow the fundi, the atlas only names the gyri).
//
// The pieces, one per part of the construction:
//   anatomy_phantom_profile.h  options, the phantom record, the analytic profile
//   anatomy_phantom_fused.h    the fused-sulcus variant and its closed forms
//   anatomy_phantom_truth.h    the truth queries, circles and fold depths
//   anatomy_phantom_mesh.h     the icosphere meshes and the fused pial's rings
//   anatomy_phantom_atlas.h    the label table and the atlas volume
//   anatomy_phantom_make.h     validatePhantomOptions, makeAnatomyPhantom
//
// Header-only, core types only (no CGAL, no native IO).
#pragma once

#include "anatomy_phantom_atlas.h"
#include "anatomy_phantom_fused.h"
#include "anatomy_phantom_make.h"
#include "anatomy_phantom_mesh.h"
#include "anatomy_phantom_profile.h"
#include "anatomy_phantom_truth.h"
