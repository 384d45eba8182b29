#!/usr/bin/python3
"""The scale of the feature stage on a section-based reconstruction (Colin27 build).

A reconstruction from 0.7 mm coronal sections has terraces one section apart,
and a 2-ring curvature fit measures them rather than the gyri.  This compares
`brainforest curvature` outputs (PLY with vertex properties, one per
--smooth setting) on three counts:
  * spread: p2 .. p98 of the mean curvature H (1/mm);
  * striping: |correlation| of H with the section phase, max over the phase
    phi of corr(H, cos(2 pi y / spacing + phi)) = sqrt(2) |mean(Hc e^{i theta})| / sd(H)
    (theta = 2 pi y / spacing; y is spread over many periods, so cos has variance 1/2),
    and the same at half and twice the frequency as controls;
  * agreement with an independent peer at the gyral scale: VTK's marching cubes
    of the solid the surface reconstructs (out/segment/NAME.nii.gz, level 0.5),
    smoothed with vtkWindowedSincPolyDataFilter, vtkCurvatures' mean curvature,
    taken at our vertices by nearest peer point (scipy cKDTree): Pearson and
    Spearman correlation with our H;
and the area of each smoothed copy (--smoothed-mesh) against the peer's.

usage: feature_scale.py SOLID.nii.gz RECON.ply FEATURES_A.ply [SMOOTHED_A.ply] [FEATURES_B.ply [SMOOTHED_B.ply] ...]
  (a FEATURES file is one written by `brainforest curvature --out X.ply`; a SMOOTHED one by --smoothed-mesh)
Options via environment: SPACING (mm, default 0.7), SINC_ITER (default 20), SINC_PASS (default 0.1).
Prints one JSON object.  Debian's python3 (numpy, scipy, vtk, nibabel).
"""
import json
import os
import sys

import nibabel as nib
import numpy as np
import scipy.spatial
import scipy.stats
import vtk
from vtk.util.numpy_support import numpy_to_vtk, vtk_to_numpy

PLY_TYPES = {'float': '<f4', 'float32': '<f4', 'double': '<f8', 'int': '<i4', 'int32': '<i4', 'uchar': 'u1',
             'uint8': 'u1', 'uint': '<u4', 'short': '<i2', 'ushort': '<u2'}


def read_ply(path):
    """Binary little-endian PLY: vertex properties (dict of arrays) and triangles (#T x 3)."""
    with open(path, 'rb') as f:
        header = []
        while True:
            line = f.readline().decode('ascii').strip()
            header.append(line)
            if line == 'end_header':
                break
        body = f.read()
    assert 'format binary_little_endian 1.0' in header, path
    elements, cur = [], None
    for line in header:
        w = line.split()
        if w[0] == 'element':
            cur = [w[1], int(w[2]), []]
            elements.append(cur)
        elif w[0] == 'property':
            cur[2].append(w[1:])
    off, verts, tris = 0, None, None
    for name, count, props in elements:
        if name == 'vertex':
            dt = np.dtype([(p[1], PLY_TYPES[p[0]]) for p in props])
            verts = np.frombuffer(body, dt, count, off)
            off += dt.itemsize * count
        elif name == 'face':
            assert props[0][0] == 'list' and count > 0
            it = PLY_TYPES[props[0][2]]
            dt = np.dtype([('n', 'u1'), ('i', it, 3)])
            faces = np.frombuffer(body, dt, count, off)
            assert (faces['n'] == 3).all(), 'triangles only'
            tris = faces['i'].astype(np.int64)
            off += dt.itemsize * count
    return {k: np.asarray(verts[k], np.float64) for k in verts.dtype.names}, tris


def area(points, tris):
    a, b, c = points[tris[:, 0]], points[tris[:, 1]], points[tris[:, 2]]
    return 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1).sum()


def peer_surface(nii, iterations, passband):
    img = nib.load(nii)
    data = np.asarray(img.dataobj).astype(np.float32)
    vimg = vtk.vtkImageData()
    vimg.SetDimensions(*data.shape)
    vimg.GetPointData().SetScalars(numpy_to_vtk(data.ravel(order='F'), deep=True))
    mc = vtk.vtkMarchingCubes()
    mc.SetInputData(vimg)
    mc.SetValue(0, 0.5)
    mc.ComputeNormalsOff()
    mc.Update()
    # Voxel indices -> world mm (the solid's affine), before smoothing so that its passband is in mm.
    pts = vtk_to_numpy(mc.GetOutput().GetPoints().GetData()).astype(np.float64)
    world = pts @ img.affine[:3, :3].T + img.affine[:3, 3]
    poly = mc.GetOutput()
    poly.GetPoints().SetData(numpy_to_vtk(world, deep=True))
    raw_area = area(world, vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 3))
    sinc = vtk.vtkWindowedSincPolyDataFilter()
    sinc.SetInputData(poly)
    sinc.SetNumberOfIterations(iterations)
    sinc.SetPassBand(passband)
    sinc.NormalizeCoordinatesOn()
    sinc.BoundarySmoothingOff()
    sinc.FeatureEdgeSmoothingOff()
    sinc.NonManifoldSmoothingOn()
    sinc.Update()
    # Consistent outward triangles, so that vtkCurvatures' mean has our sign (positive on a convex crown).
    normals = vtk.vtkPolyDataNormals()
    normals.SetInputConnection(sinc.GetOutputPort())
    normals.ConsistencyOn()
    normals.AutoOrientNormalsOn()
    normals.SplittingOff()
    normals.Update()
    curv = vtk.vtkCurvatures()
    curv.SetInputConnection(normals.GetOutputPort())
    curv.SetCurvatureTypeToMean()
    curv.Update()
    out = curv.GetOutput()
    p = vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64)
    t = vtk_to_numpy(out.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    h = vtk_to_numpy(out.GetPointData().GetArray('Mean_Curvature')).astype(np.float64)
    return p, t, h, raw_area


def stripe_correlation(h, y, spacing):
    hc = h - h.mean()
    z = np.exp(2j * np.pi * y / spacing)
    return float(np.sqrt(2) * abs(np.mean(hc * z)) / hc.std())


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    spacing = float(os.environ.get('SPACING', 0.7))
    nii, recon = sys.argv[1], sys.argv[2]
    rest = sys.argv[3:]
    rv, rt = read_ply(recon)
    recon_pts = np.stack([rv['x'], rv['y'], rv['z']], 1)
    pp, pt, ph, mc_area = peer_surface(nii, int(os.environ.get('SINC_ITER', 20)), float(os.environ.get('SINC_PASS', 0.1)))
    distance, nearest = scipy.spatial.cKDTree(pp).query(recon_pts)
    peer_h = ph[nearest]
    lo, hi = np.percentile(ph, [2, 98])
    result = {'solid': nii, 'reconstruction': recon, 'vertices': len(recon_pts),
              'reconstruction_area_mm2': area(recon_pts, rt), 'marching_cubes_area_mm2': mc_area,
              'peer': {'area_mm2': area(pp, pt), 'vertices': len(pp), 'mean_p2_p98': [lo, hi],
                       'nearest_distance_mm_p50_p95': list(np.percentile(distance, [50, 95])),
                       'sinc_iterations': int(os.environ.get('SINC_ITER', 20)),
                       'sinc_passband': float(os.environ.get('SINC_PASS', 0.1)),
                       'stripe_corr': stripe_correlation(peer_h, recon_pts[:, 1], spacing)},
              'runs': []}
    i = 0
    while i < len(rest):
        fv, _ = read_ply(rest[i])
        assert len(fv['mean']) == len(recon_pts), rest[i]
        h = fv['mean']
        run = {'features': rest[i], 'mean_p2_p98': list(np.percentile(h, [2, 98])),
               'stripe_corr': stripe_correlation(h, recon_pts[:, 1], spacing),
               'stripe_corr_half_freq': stripe_correlation(h, recon_pts[:, 1], 2 * spacing),
               'stripe_corr_double_freq': stripe_correlation(h, recon_pts[:, 1], spacing / 2),
               'peer_pearson': float(np.corrcoef(h, peer_h)[0, 1]),
               # Pearson without the tails (each clipped to its own p2 .. p98): the bulk's agreement.
               'peer_pearson_clipped': float(np.corrcoef(np.clip(h, *np.percentile(h, [2, 98])),
                                                         np.clip(peer_h, lo, hi))[0, 1]),
               'peer_spearman': float(scipy.stats.spearmanr(h, peer_h)[0]),
               'shape_index_sign_agreement': float(np.mean(np.sign(h) == np.sign(peer_h)))}
        i += 1
        if i < len(rest) and not rest[i].startswith('/dev/null') and 'mean' not in read_ply_header_names(rest[i]):
            sv, st = read_ply(rest[i])
            run['smoothed_area_mm2'] = area(np.stack([sv['x'], sv['y'], sv['z']], 1), st)
            i += 1
        result['runs'].append(run)
    print(json.dumps(result, indent=1))


def read_ply_header_names(path):
    names = []
    with open(path, 'rb') as f:
        for raw in f:
            line = raw.decode('ascii', 'replace').strip()
            if line.startswith('property'):
                names.append(line.split()[-1])
            if line == 'end_header':
                break
    return names


if __name__ == '__main__':
    main()
