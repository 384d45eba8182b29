// The contour stage: serial sections of a solid -> contour stack (thesis
// Chapter II-B contour extraction and Chapter VII-B "B-spline Contourer").
//
// The solid is cut by planes perpendicular to a world axis at a fixed
// spacing (default coronal, 0.7 mm as the thesis's cryosections).  In each
// plane the trilinearly interpolated mask is sampled on a square grid (step =
// the smallest voxel size), its 0.5 iso-line is extracted by marching squares,
// each contour is replaced by a periodic smoothing cubic B-spline resampled at
// uniform arc length, contacts introduced by smoothing are corrected,
// contours are nested and oriented, and adjacent sections are linked.
#pragma once

#include <string>

#include "contours/contour_smoothing.h"
#include "contours/contour_stack.h"
#include "core/result.h"
#include "volume/volume.h"

namespace bf {

struct ContourOptions {
  int axis = 1;                  // section normal: 0 world x (sagittal), 1 y (coronal), 2 z (axial)
  double spacing = 0.7;          // mm between sections (> 0)
  double pointSpacing = 0.5;     // mm between contour points along the arc (> 0)
  double relativeSmoothing = kDefaultRelativeSmoothing;  // RMS fit deviation / sample spacing (>= 0); see contour_smoothing.h
  int samplesPerVoxel = 1;       // in-plane sample grid step = smallest voxel edge / this (1..16)
  std::string name;              // stack name, e.g. "pial"
};

struct ContourStats {
  int sections = 0;        // sections written (empty ones at both ends trimmed)
  int contours = 0;        // contours written
  int points = 0;          // points written
  int droppedSmall = 0;    // iso-lines below the minimum area (kMinContourAreaCells)
  int refits = 0;          // refits with less smoothing after an intersection or contact
  int rawFallbacks = 0;    // contours written as the raw iso-line polygon
  int fitFailures = 0;     // spline fits that failed (included in rawFallbacks)
  double sampleSpacing = 0;  // in-plane grid step used, mm
  int corrections() const { return refits + rawFallbacks; }
};

// The frame for sections perpendicular to world axis `axis`: normal = +axis,
// origin = world origin (so a section's offset is its world coordinate along
// the axis), and in-plane axes chosen right-handed with v "up" where possible:
//   x (sagittal): u = +y, v = +z;   y (coronal): u = -x, v = +z;
//   z (axial):    u = +x, v = +y.
SectionFrame sectionFrameForAxis(int axis);

// Cut `solid` (nonzero voxels inside) into a normalized contour stack with
// links.  Sections are at offsets k·spacing (integer k) covering the solid's
// extent; leading and trailing sections without contours are left out.
// Fails on an empty mask, a singular voxel-to-world transform, or bad options.
// Progress is reported once per section (stage "contours").
Result<ContourStack> extractContours(const MaskVolume& solid, const ContourOptions& options,
                                     const Progress& progress = {}, ContourStats* stats = nullptr);

}  // namespace bf
