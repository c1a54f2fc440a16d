# The built-in simulated default: a survey flight over the simulated field (400 x 300 m of rolling
# farmland with roads, buildings, trees and 27 surveyed check targets) at 100 m above ground and
# 16 m/s, every device an emulator on the software HAL driven by virtual time, through its real driver.
# The daemon navigates (IMU + RTK GNSS), maps the gimbal camera's frames into an orthophoto in a tiled
# map held in a fixed 96 MiB budget, and exports it when the flight ends (docs/mapper.md). Deterministic:
# the same seed gives the same outputs.
backend: sim
output_dir: out/sim-default
run:
  duration_s: 0         # 0: the whole flight (about 220 simulated seconds)
  pace: fast            # fast: as fast as the CPU allows; realtime: paced to the wall clock
  seed: 1
health:
  period_ms: 1000
  print: true
sim: {world: field, flight: survey-100}
record: {path: flight.mcap, device_io: false}   # the decoded samples, poses and truth (not the bus traffic)
navigation:
  imu: imu0
  gnss: gnss0
  origin: {latitude_deg: 47.3977, longitude_deg: 8.5456, height_m: 488}   # the map's geodetic anchor
mapping:
  dir: map              # tiles + map.txt, crash-safe; reopened and extended by the next run
  resolution_m: 0.15
  budget_mib: 96
  pose: navigation
  camera: cam0
  ground_height_m: 0    # no surface model in flight yet: the frames drape onto this plane
  export:
    to: export          # the orthophoto as a Cloud-Optimized GeoTIFF, web tiles (z/x/y.png) and MBTiles
    layers: [ortho-tif, xyz, mbtiles]
devices:
  - {name: imu0, kind: bmi055, period_ms: 1}
  - {name: gnss0, kind: gnss, quality: rtk, rate_hz: 5, period_ms: 5}
  - name: cam0
    kind: gimbal        # DroneCAN gimbal holding nadir + a 1280 x 800 camera rendering the field
    width: 1280
    height: 800
    fps: 2
    yaw_deg: 90         # the image's long side across the east-west survey lines
    intrinsics: {fx: 1000, fy: 1000, cx: 639.5, cy: 399.5}
