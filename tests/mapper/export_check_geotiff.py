"""What GIS tools see in a Strata GeoTIFF export: gdalinfo -json's view and the COG validator's verdict.

Usage: python3 export_check_geotiff.py FILE
Prints "key value" lines (size, geotransform, epsg, layout, compression, overviews, nodata, band types
and colour interpretations, cog_valid) for the C++ test to compare; exits 1 if gdalinfo rejects the file.
"""
import json
import re
import subprocess
import sys


def main():
    path = sys.argv[1]
    info = subprocess.run(["gdalinfo", "-json", path], capture_output=True, text=True)
    if info.returncode != 0:
        print(f"gdalinfo rejected {path}: {info.stderr}", file=sys.stderr)
        return 1
    doc = json.loads(info.stdout)
    print("driver", doc["driverShortName"])
    print("size", *doc["size"])
    print("geotransform", *(repr(v) for v in doc["geoTransform"]))
    ids = re.findall(r'ID\["EPSG",(\d+)\]\]\s*$', doc["coordinateSystem"]["wkt"])
    print("epsg", ids[-1] if ids else "none")
    structure = doc.get("metadata", {}).get("IMAGE_STRUCTURE", {})
    print("layout", structure.get("LAYOUT", "none"))
    print("compression", structure.get("COMPRESSION", "none"))
    print("area_or_point", doc.get("metadata", {}).get("", {}).get("AREA_OR_POINT", "none"))
    corners = doc["cornerCoordinates"]
    print("upper_left", *(repr(v) for v in corners["upperLeft"]))
    print("lower_right", *(repr(v) for v in corners["lowerRight"]))
    for n, band in enumerate(doc["bands"], start=1):
        print(f"band{n}", band["type"], band.get("colorInterpretation", "none"), len(band.get("overviews", [])),
              band.get("noDataValue", "none"), *band.get("block", []))
    check = subprocess.run([sys.executable, "-m", "osgeo_utils.samples.validate_cloud_optimized_geotiff", "-q", path],
                           capture_output=True, text=True)
    print("cog_valid", "yes" if check.returncode == 0 else "no")
    if check.returncode != 0:
        print("cog_errors", (check.stdout + check.stderr).replace("\n", " | "))
    return 0


if __name__ == "__main__":
    sys.exit(main())
