// Independent reader of Strata's GeoTIFF exports (geotiff.js, no GDAL): prints the georeference and
// the pixel values of a window, so the C++ tests can check what another library reads.
//
// Usage: node read_geotiff.mjs FILE COL ROW WIDTH HEIGHT
// Prints "key values..." lines: width, height, origin (x y of the outer top-left corner), resolution
// (x y), epsg (ProjectedCSTypeGeoKey), bands, images (IFDs: the full image and its overviews), then one
// "pixel" line per pixel of the window with its band values, row by row. Exits 1 with a message on
// stderr if the file is rejected.
import { fromFile } from "geotiff";

async function main() {
  const [path, col, row, width, height] = process.argv.slice(2);
  if (!path || height === undefined) throw new Error("usage: node read_geotiff.mjs FILE COL ROW WIDTH HEIGHT");
  const tiff = await fromFile(path);
  const image = await tiff.getImage();
  const [c, r, w, h] = [col, row, width, height].map(Number);
  const rasters = await image.readRasters({ window: [c, r, c + w, r + h] });
  const keys = image.getGeoKeys();
  const lines = [
    `width ${image.getWidth()}`,
    `height ${image.getHeight()}`,
    `origin ${image.getOrigin().slice(0, 2).join(" ")}`,
    `resolution ${image.getResolution().slice(0, 2).join(" ")}`,
    `epsg ${keys.ProjectedCSTypeGeoKey ?? "none"}`,
    `bands ${image.getSamplesPerPixel()}`,
    `images ${await tiff.getImageCount()}`,
  ];
  for (let k = 0; k < w * h; ++k) lines.push(`pixel ${rasters.map((band) => band[k]).join(" ")}`);
  console.log(lines.join("\n"));
}

main().catch((err) => {
  console.error(`read_geotiff: ${err.message}`);
  process.exit(1);
});
