"""An independent reader of LAS 1.4 files, written from the ASPRS specification (R15) with struct and
numpy, for the LAS export test. Prints "key values..." lines and writes the decoded points to OUT as
little-endian records (float64 x, y, z; uint16 red, green, blue). The CRS record's WKT goes through
GDAL's OSR (python3-gdal), which names its EPSG code.

usage: export_check_las.py FILE.las OUT.points
"""
import struct
import sys

import numpy as np


def main(path, out_path):
    data = open(path, "rb").read()
    (sig, source_id, encoding) = struct.unpack_from("<4sHH", data, 0)
    major, minor = struct.unpack_from("<BB", data, 24)
    header_size, point_offset, vlr_count, point_format, record_length, legacy_count = struct.unpack_from("<HIIBHI", data, 94)
    legacy_by_return = struct.unpack_from("<5I", data, 111)
    scale = struct.unpack_from("<3d", data, 131)
    offset = struct.unpack_from("<3d", data, 155)
    max_x, min_x, max_y, min_y, max_z, min_z = struct.unpack_from("<6d", data, 179)
    waveform, first_evlr, evlr_count, count = struct.unpack_from("<QQIQ", data, 227)
    by_return = struct.unpack_from("<15Q", data, 255)
    day, year = struct.unpack_from("<HH", data, 90)
    print("signature", sig.decode("ascii", "replace"))
    print("version", f"{major}.{minor}")
    print("header_size", header_size)
    print("global_encoding", encoding)
    print("creation", year, day)
    print("point_format", point_format, record_length)
    print("legacy", legacy_count, *legacy_by_return)
    print("count", count, by_return[0], sum(by_return[1:]))
    print("evlr", evlr_count, first_evlr, waveform)
    print("scale", *(repr(s) for s in scale))
    print("offset", *(repr(o) for o in offset))
    print("header_min", repr(min_x), repr(min_y), repr(min_z))
    print("header_max", repr(max_x), repr(max_y), repr(max_z))

    at = header_size
    wkt = None
    for _ in range(vlr_count):
        user, record_id, length = struct.unpack_from("<16sHH", data, at + 2)
        user = user.rstrip(b"\0").decode("ascii", "replace")
        print("vlr", user, record_id, length)
        if user == "LASF_Projection" and record_id == 2112:
            wkt = data[at + 54 : at + 54 + length].rstrip(b"\0").decode("ascii")
        at += 54 + length
    print("vlr_end", at, point_offset)
    if wkt is not None:
        from osgeo import osr

        srs = osr.SpatialReference()
        ok = srs.ImportFromWkt(wkt) == 0
        print("wkt_parsed", "yes" if ok else "no")
        print("wkt_projected", 1 if srs.IsProjected() else 0)
        print("wkt_epsg", srs.GetAuthorityCode(None) or "none")
        reference = osr.SpatialReference()
        reference.ImportFromEPSG(int(srs.GetAuthorityCode(None) or 4326))
        print("wkt_same_as_epsg", "yes" if srs.IsSame(reference) else "no")
        print("wkt_utm_zone", srs.GetUTMZone())
    else:
        print("wkt_epsg", "none")

    if point_format != 7 or record_length < 36:
        print("error unexpected point format")
        return 1
    print("size_ok", "yes" if point_offset + count * record_length == len(data) else "no")
    record = np.dtype([("x", "<i4"), ("y", "<i4"), ("z", "<i4"), ("intensity", "<u2"), ("returns", "u1"), ("flags", "u1"),
                       ("classification", "u1"), ("user", "u1"), ("angle", "<i2"), ("source", "<u2"), ("time", "<f8"),
                       ("red", "<u2"), ("green", "<u2"), ("blue", "<u2")])
    if record_length > 36:
        record = np.dtype(record.descr + [("extra", f"V{record_length - 36}")])
    points = np.frombuffer(data, dtype=record, count=count, offset=point_offset)
    returns = points["returns"]
    print("returns_ok", "yes" if count == 0 or (np.all(returns & 0x0F == 1) and np.all(returns >> 4 == 1)) else "no")
    xyz = np.stack([points["x"] * scale[0] + offset[0], points["y"] * scale[1] + offset[1], points["z"] * scale[2] + offset[2]], axis=1)
    if count > 0:
        print("points_min", *(repr(v) for v in xyz.min(axis=0)))
        print("points_max", *(repr(v) for v in xyz.max(axis=0)))
    out = np.zeros(count, dtype=np.dtype([("x", "<f8"), ("y", "<f8"), ("z", "<f8"), ("r", "<u2"), ("g", "<u2"), ("b", "<u2")]))
    out["x"], out["y"], out["z"] = xyz[:, 0], xyz[:, 1], xyz[:, 2]
    out["r"], out["g"], out["b"] = points["red"], points["green"], points["blue"]
    out.tofile(out_path)
    print("done")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
