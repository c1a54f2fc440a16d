#!/usr/bin/env python3
"""What a perfect photogrammetric block would still be off by, given only its GNSS tags.

A survey without ground control takes its position, orientation and scale from the tags. Fit the
similarity that carries the true camera centres onto their tagged positions (least squares, Umeyama):
a block with no error of its own, georeferenced from these tags, would be displaced by exactly that
similarity. Its error at the check points (horizontal) and on a 5 m grid over the flown area
(vertical) is the floor of any GNSS-only survey of this flight, the figure to set the measured RMSE
of `strata eval map` against.

usage: survey_gnss_floor.py IMAGES_DIR EVAL_JSON
  IMAGES_DIR  a folder written by `strata sim field --images` (reads truth/cameras.csv)
  EVAL_JSON   `strata eval map --json` of the survey's map (for the check points, in the map frame)
"""
import csv
import json
import sys

import numpy as np


def read_cameras(path):
    true_m, tagged_m = [], []
    with open(path) as f:
        rows = csv.DictReader(line for line in f if not line.startswith('#'))
        for r in rows:
            p = np.array([float(r['x_m']), float(r['y_m']), float(r['z_m'])])
            e = np.array([float(r['error_east_m']), float(r['error_north_m']), float(r['error_up_m'])])
            true_m.append(p)
            tagged_m.append(p + e)
    if len(true_m) < 3:
        sys.exit(f'{path}: {len(true_m)} cameras; a similarity needs at least 3')
    return np.array(true_m), np.array(tagged_m)


def umeyama(src, dst):
    """s, R, t minimising sum |s R src_i + t - dst_i|^2."""
    mu_s, mu_d = src.mean(0), dst.mean(0)
    a, b = src - mu_s, dst - mu_d
    cov = b.T @ a / len(src)
    u, d, vt = np.linalg.svd(cov)
    sign = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        sign[2, 2] = -1
    r = u @ sign @ vt
    s = np.trace(np.diag(d) @ sign) / (a ** 2).sum(1).mean()
    return s, r, mu_d - s * r @ mu_s


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    true_m, tagged_m = read_cameras(f'{sys.argv[1]}/truth/cameras.csv')
    s, r, t = umeyama(true_m, tagged_m)

    def displacement(p_world):
        return (s * (r @ p_world.T)).T + t - p_world

    evaluation = json.load(open(sys.argv[2]))
    # The survey's map frame is ENU at the first frame's tagged fix (over a few hundred metres the
    # frames differ by that translation to millimetres).
    map_origin_world = tagged_m[0]
    points_world = np.array([p['truth'] for p in evaluation['points']]) + map_origin_world
    horizontal = displacement(points_world)[:, :2]
    rmse_h = np.sqrt((horizontal ** 2).sum(1).mean())

    lo, hi = true_m[:, :2].min(0), true_m[:, :2].max(0)
    xs, ys = np.arange(lo[0], hi[0] + 1e-9, 5.0), np.arange(lo[1], hi[1] + 1e-9, 5.0)
    gx, gy = np.meshgrid(xs, ys)
    ground_z = points_world[:, 2].mean()
    grid = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, ground_z)])
    vertical = displacement(grid)[:, 2]
    rmse_v = np.sqrt((vertical ** 2).mean())

    tag_error = tagged_m - true_m
    print(f'{len(true_m)} cameras; tag error RMS {np.sqrt((tag_error[:, :2] ** 2).sum(1).mean()):.2f} m horizontal, '
          f'{np.sqrt((tag_error[:, 2] ** 2).mean()):.2f} m vertical; mean {tag_error.mean(0).round(2)} m')
    print(f'similarity true -> tags: scale {s - 1:+.4%}, rotation {np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1))):.3f} deg, '
          f'translation {t.round(2)} m')
    print(f'GNSS-only floor: horizontal RMSE {rmse_h:.2f} m at {len(points_world)} check points, '
          f'vertical RMSE {rmse_v:.2f} m on a 5 m grid ({grid.shape[0]} nodes over the flown area)')


if __name__ == '__main__':
    main()
