#!/usr/bin/python3
"""Side by side: a survey's orthomosaic next to a reference picture (Seneca's offline ODM preview),
both scaled to one height, on white, as a PNG. For docs and reviews; needs Debian's python3-gdal.

    tools/survey_side_by_side.py OUT/ortho.tif ../shared/data/seneca/mosaic.jpg docs/images/seneca_vs_odm.png
"""
import sys

import numpy as np
from osgeo import gdal


def read_rgb(path, height):
    ds = gdal.Open(path)
    if ds is None:
        sys.exit(f"{path}: cannot open")
    width = max(1, round(ds.RasterXSize * height / ds.RasterYSize))
    small = gdal.Translate("/vsimem/side.tif", ds, width=width, height=height, resampleAlg="average")
    bands = [small.GetRasterBand(i + 1).ReadAsArray() for i in range(small.RasterCount)]
    rgb = np.dstack(bands[:3]).astype(np.uint8)
    if len(bands) >= 4:  # alpha: nothing there is white
        rgb[bands[3] == 0] = 255
    gdal.Unlink("/vsimem/side.tif")
    return rgb


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    height = 450
    left, right = read_rgb(sys.argv[1], height), read_rgb(sys.argv[2], height)
    gap = np.full((height, 20, 3), 255, np.uint8)
    image = np.concatenate([left, gap, right], axis=1)
    driver = gdal.GetDriverByName("MEM")
    out = driver.Create("", image.shape[1], image.shape[0], 3, gdal.GDT_Byte)
    for i in range(3):
        out.GetRasterBand(i + 1).WriteArray(image[:, :, i])
    gdal.GetDriverByName("PNG").CreateCopy(sys.argv[3], out)


if __name__ == "__main__":
    main()
