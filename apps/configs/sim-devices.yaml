# Every device kind Strata drives, each an emulator on the software HAL driven by virtual time (no
# scenario: the RPLIDAR in its 8 m x 5 m room, the gimbal camera a test pattern). Deterministic.
backend: sim
output_dir: out/sim-devices
run:
  duration_s: 60        # simulated seconds; 0 runs until SIGINT/SIGTERM
  pace: fast            # fast: as fast as the CPU allows; realtime: paced to the wall clock
  seed: 1
health:
  period_ms: 1000
  print: true
devices:
  - name: lidar0
    kind: rplidar        # Slamtec RPLIDAR A2: on the sim backend an A2M8 emulator in an 8 m x 5 m room
    model: a2m8          # a2m8 (115200 baud) | a2m12 (256000)
    mode: standard       # standard | express | dense (a2m12) | sensitivity (ultra capsules) | typical
    period_ms: 5         # driver task period
  - name: gnss0
    kind: gnss           # u-blox receiver, UBX NAV-PVT; on the sim backend an emulated receiver
    quality: standard    # standard (metre-level, correlated) | rtk (centimetre-level)
    rate_hz: 5
    period_ms: 20
  - name: cam0
    kind: gimbal         # DroneCAN gimbal holding nadir + camera; on sim an emulated node and a test pattern
    width: 1920
    height: 1080
    fps: 2
  - name: imu0
    kind: bmi055         # Bosch BMI055 on SPI with its INT1 and INT3 data-ready lines; on sim a register-level emulator
    bus: spi
    period_ms: 1
  - name: depth0
    kind: d435i          # RealSense D435i: IMU over HID + Z16 depth over UVC; on sim one emulator for both
    width: 848
    height: 480
    fps: 30
