# The field survey at 100 m flown by the simulated IMU and an RTK GNSS receiver, navigated by the
# daemon (docs/estimator.md, "Navigation in the daemon"): the log gets /navigation/pose beside the
# truth, /truth/pose. Change quality to standard for metre-level fixes.
backend: sim
output_dir: out/sim-field-rtk
run: {duration_s: 150, seed: 1}
health: {period_ms: 1000, print: false}
sim: {world: field, flight: survey-100}
record: {path: nav.mcap, device_io: false}
navigation: {imu: imu0, gnss: gnss0, origin: {latitude_deg: 47.3977, longitude_deg: 8.5456, height_m: 488}}
devices:
  - {name: imu0, kind: bmi055}
  - {name: gnss0, kind: gnss, rate_hz: 5, period_ms: 5, quality: rtk}
