"""An independent check of a Wavefront OBJ mesh of a DSM, for the mesh export test: parses the OBJ, its
MTL and its texture (through GDAL), and prints "key values..." lines:
  counts, references, texture coordinates in [0, 1], faces counter-clockwise seen from above, degenerate
  or duplicate faces, edges shared by more than two faces or twice in one direction, the Euler
  characteristic, and, against TRUTH (float64 x, y, z per observed cell, in the OBJ's frame): cells
  outside every face, cells strictly inside two faces, the largest vertical error; HOLES (float64 x, y)
  inside any face; and for each query "x,y" the texture colour at the face's interpolated (u, v).

A cell within SLACK metres of a face counts as on it: in UTM, a face's straight edge passes within a
fraction of a millimetre of the border cells it joins in the map grid, not through them.

usage: export_check_obj.py MESH.obj TRUTH HOLES SLACK [x,y ...]
"""
import os
import sys

import numpy as np


def parse_obj(path):
    v, vt, faces, mtllib = [], [], [], None
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts or parts[0].startswith("#"):
                continue
            if parts[0] == "v":
                v.append([float(p) for p in parts[1:4]])
            elif parts[0] == "vt":
                vt.append([float(p) for p in parts[1:3]])
            elif parts[0] == "f":
                face = []
                for corner in parts[1:]:
                    fields = corner.split("/")
                    face.append((int(fields[0]), int(fields[1]) if len(fields) > 1 and fields[1] else 0))
                faces.append(face)
            elif parts[0] == "mtllib":
                mtllib = parts[1]
    return np.array(v, dtype=float).reshape(-1, 3), np.array(vt, dtype=float).reshape(-1, 2), faces, mtllib


def texture_of(obj_path, mtllib):
    if mtllib is None:
        return None, None
    texture = None
    with open(os.path.join(os.path.dirname(obj_path), mtllib)) as f:
        for line in f:
            parts = line.split()
            if parts and parts[0] == "map_Kd":
                texture = parts[-1]
    if texture is None:
        return None, None
    from osgeo import gdal

    ds = gdal.Open(os.path.join(os.path.dirname(obj_path), texture))
    return texture, ds.ReadAsArray()  # bands x rows x columns, row 0 at the top


def main(obj_path, truth_path, holes_path, slack, queries):
    v, vt, faces, mtllib = parse_obj(obj_path)
    print("counts", len(v), len(vt), len(faces))
    refs_ok = all(len(f) == 3 and all(1 <= a <= len(v) and 1 <= b <= len(vt) for a, b in f) for f in faces)
    print("refs_ok", "yes" if refs_ok else "no")
    if not refs_ok or not faces:
        return 1
    fv = np.array([[a - 1 for a, _ in f] for f in faces])
    ft = np.array([[b - 1 for _, b in f] for f in faces])
    print("uv_in_range", "yes" if vt.size == 0 or (vt.min() >= 0.0 and vt.max() <= 1.0) else "no")
    a, b, c = v[fv[:, 0]], v[fv[:, 1]], v[fv[:, 2]]
    area2 = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])
    print("cw_faces", int(np.sum(area2 < 0)))
    print("degenerate_faces", int(np.sum(np.abs(area2) < 1e-8)))
    print("duplicate_faces", len(faces) - len({tuple(sorted(f)) for f in fv.tolist()}))
    print("duplicate_vertices", len(v) - len({tuple(p) for p in v.tolist()}))
    used = np.unique(fv)
    print("unused_vertices", len(v) - len(used))
    directed = {}
    for f in fv.tolist():
        for k in range(3):
            e = (f[k], f[(k + 1) % 3])
            directed[e] = directed.get(e, 0) + 1
    undirected = {}
    for (p, q), n in directed.items():
        key = (min(p, q), max(p, q))
        undirected[key] = undirected.get(key, 0) + n
    print("edges", len(undirected), sum(1 for n in undirected.values() if n == 2), sum(1 for n in undirected.values() if n == 1))
    print("bad_edges", sum(1 for n in undirected.values() if n > 2) + sum(1 for n in directed.values() if n > 1))
    print("euler", len(used) - len(undirected) + len(faces))

    # Every observed cell against the faces over it.
    truth = np.fromfile(truth_path, dtype="<f8").reshape(-1, 3)
    holes = np.fromfile(holes_path, dtype="<f8").reshape(-1, 2)
    points = np.vstack([truth[:, :2], holes])
    size = max(1e-3, float(np.sqrt(np.median(np.abs(area2)))) * 2.0)
    lo = points.min(axis=0)
    bucket = np.floor((points - lo) / size).astype(np.int64)
    nbx = int(bucket[:, 0].max()) + 1
    keys = bucket[:, 1] * nbx + bucket[:, 0]
    order = np.argsort(keys, kind="stable")
    sorted_keys = keys[order]
    closed = np.zeros(len(points), dtype=np.int64)
    strict = np.zeros(len(points), dtype=np.int64)
    dz = np.zeros(len(points))
    for t in range(len(faces)):
        pa, pb, pc = a[t], b[t], c[t]
        x0, y0 = np.floor((np.minimum(np.minimum(pa, pb), pc)[:2] - lo) / size).astype(np.int64)
        x1, y1 = np.floor((np.maximum(np.maximum(pa, pb), pc)[:2] - lo) / size).astype(np.int64)
        x0, y0 = max(x0, 0), max(y0, 0)
        idx = []
        for by in range(y0, y1 + 1):
            s = np.searchsorted(sorted_keys, by * nbx + x0, side="left")
            e = np.searchsorted(sorted_keys, by * nbx + min(x1, nbx - 1), side="right")
            idx.append(order[s:e])
        idx = np.concatenate(idx) if idx else np.zeros(0, dtype=np.int64)
        if idx.size == 0:
            continue
        p = points[idx]
        w0 = (pb[0] - p[:, 0]) * (pc[1] - p[:, 1]) - (pb[1] - p[:, 1]) * (pc[0] - p[:, 0])
        w1 = (pc[0] - p[:, 0]) * (pa[1] - p[:, 1]) - (pc[1] - p[:, 1]) * (pa[0] - p[:, 0])
        w2 = area2[t] - w0 - w1
        # w_k / |edge k| is the distance from the edge opposite vertex k, positive inside.
        lengths = [np.hypot(*(pc - pb)[:2]), np.hypot(*(pa - pc)[:2]), np.hypot(*(pb - pa)[:2])]
        eps = [slack * n + 1e-12 * abs(area2[t]) for n in lengths]
        inside = (w0 >= -eps[0]) & (w1 >= -eps[1]) & (w2 >= -eps[2])
        closed[idx[inside]] += 1
        strict[idx[(w0 > eps[0]) & (w1 > eps[1]) & (w2 > eps[2])]] += 1
        cells = idx[inside & (idx < len(truth))]
        if cells.size:
            q = truth[cells]
            z = (w0[inside & (idx < len(truth))] * pa[2] + w1[inside & (idx < len(truth))] * pb[2] + w2[inside & (idx < len(truth))] * pc[2]) / area2[t]
            np.maximum.at(dz, cells, np.abs(z - q[:, 2]))
    n = len(truth)
    print("cells", n, "uncovered", int(np.sum(closed[:n] == 0)), "overlapped", int(np.sum(strict[:n] > 1)))
    print("max_dz", repr(float(dz[:n].max()) if n else 0.0))
    print("holes", len(holes), "covered", int(np.sum(strict[n:] > 0)))

    name, image = texture_of(obj_path, mtllib)
    print("texture", name or "none", *(image.shape if image is not None else ()))
    for query in queries:
        x, y = (float(s) for s in query.split(","))
        w0 = (b[:, 0] - x) * (c[:, 1] - y) - (b[:, 1] - y) * (c[:, 0] - x)
        w1 = (c[:, 0] - x) * (a[:, 1] - y) - (c[:, 1] - y) * (a[:, 0] - x)
        w2 = area2 - w0 - w1
        hits = np.nonzero((w0 >= 0) & (w1 >= 0) & (w2 >= 0))[0]
        if hits.size == 0 or image is None:
            print("query", query, "none")
            continue
        t = hits[0]
        uv = (w0[t] * vt[ft[t, 0]] + w1[t] * vt[ft[t, 1]] + w2[t] * vt[ft[t, 2]]) / area2[t]
        bands, rows, cols = image.shape
        col = min(cols - 1, int(np.floor(uv[0] * cols)))
        row = min(rows - 1, int(np.floor((1.0 - uv[1]) * rows)))
        print("query", query, *(int(image[k, row, col]) for k in range(3)), repr(float(uv[0])), repr(float(uv[1])))
    print("done")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), sys.argv[5:]))
