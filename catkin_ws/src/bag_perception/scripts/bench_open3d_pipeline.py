#!/usr/bin/env python3
"""The same grasp pipeline written with Open3D (+ numpy), for a side-by-side benchmark
against the C++ core. Steps and parameters mirror bag_perception's defaults:
RANSAC plane on every 16th point, inliers on all, drop the far side, 5 mm voxel grid,
keep the 25 % nearest, Euclidean clusters (DBSCAN with min_points=1), largest cluster,
radius-15 mm PCA normals toward the camera, k=10 curvature, r_q = 25 mm scores, eq. 8.

  bench_open3d_pipeline.py --repeat N CLOUD.pcd...   -> JSON on stdout
"""
import argparse
import json
import time

import numpy as np
import open3d as o3d

PLANE_THRESHOLD, FIT_STRIDE, ITERATIONS = 0.01, 16, 200
VOXEL, KEEP, CLUSTER_TOL, MIN_CLUSTER = 0.005, 0.25, 0.02, 30
NORMAL_RADIUS, CURV_K, QUERY_RADIUS, K_MIN = 0.015, 10, 0.025, 20


def curvature_knn(points, k):
    tree = o3d.geometry.KDTreeFlann(o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points)))
    idx = np.array([np.asarray(tree.search_knn_vector_3d(p, k)[1]) for p in points])
    nb = points[idx]                                   # (n, k, 3)
    centred = nb - nb.mean(axis=1, keepdims=True)
    cov = np.einsum("nki,nkj->nij", centred, centred) / k
    eig = np.linalg.eigvalsh(cov)                      # ascending
    return eig[:, 0] / np.maximum(eig.sum(axis=1), 1e-30)


def run_once(xyz, strategy):
    t = {}
    t0 = time.perf_counter()
    finite = xyz[np.isfinite(xyz).all(axis=1)]
    t["nan_removal"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    sample = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(finite[::FIT_STRIDE]))
    plane, _ = sample.segment_plane(PLANE_THRESHOLD, 3, ITERATIONS)
    n, d = np.array(plane[:3]), plane[3]
    norm = np.linalg.norm(n)
    n, d = n / norm, d / norm
    if d < 0:  # face the camera at the origin
        n, d = -n, -d
    above = finite[finite @ n + d > PLANE_THRESHOLD]
    t["table_removal"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    voxels = np.asarray(o3d.geometry.PointCloud(o3d.utility.Vector3dVector(above)).voxel_down_sample(VOXEL).points)
    t["voxel_grid"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    keep = int(np.ceil(KEEP * len(voxels)))
    nearest = voxels[np.sort(np.argpartition((voxels ** 2).sum(axis=1), keep - 1)[:keep])]
    t["keep_nearest"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    labels = np.asarray(o3d.geometry.PointCloud(o3d.utility.Vector3dVector(nearest)).cluster_dbscan(CLUSTER_TOL, 1))
    counts = np.bincount(labels[labels >= 0])
    bag = nearest[labels == np.argmax(counts)]
    assert len(bag) >= MIN_CLUSTER
    t["clustering"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(bag))
    pcd.estimate_normals(o3d.geometry.KDTreeSearchParamRadius(NORMAL_RADIUS))
    pcd.orient_normals_towards_camera_location(np.zeros(3))
    normals = np.asarray(pcd.normals)
    curvature = curvature_knn(bag, CURV_K) if strategy == "ascc" else None
    t["normals"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    tree = o3d.geometry.KDTreeFlann(pcd)
    scores = np.full(len(bag), np.inf)
    for q in range(len(bag)):
        idx = np.asarray(tree.search_radius_vector_3d(bag[q], QUERY_RADIUS)[1])
        if len(idx) <= K_MIN:
            continue
        if strategy == "normal_error":
            scores[q] = np.arccos(np.clip(normals[idx] @ normals[q], -1, 1)).mean()
        elif strategy == "z_error":
            scores[q] = np.arccos(np.clip(normals[idx] @ n, -1, 1)).mean()
        else:
            scores[q] = curvature[idx].mean()
    best = int(np.argmin(scores))
    t["scoring"] = time.perf_counter() - t0
    return {k: 1000.0 * v for k, v in t.items()}, bag[best]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("clouds", nargs="+")
    args = parser.parse_args()
    report = []
    for path in args.clouds:
        xyz = np.asarray(o3d.io.read_point_cloud(path, remove_nan_points=False).points)
        for strategy in ("normal_error", "z_error", "ascc"):
            runs = [run_once(xyz, strategy) for _ in range(args.repeat)]
            stages = {k: float(np.median([r[0][k] for r in runs])) for k in runs[0][0]}
            totals = [sum(r[0].values()) for r in runs]
            report.append({"pcd": path, "strategy": strategy, "stage_median_ms": stages,
                           "total_median_ms": float(np.median(totals)),
                           "grasp_position": runs[-1][1].tolist()})
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
