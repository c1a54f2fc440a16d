output_dir: o
devices:
  - {name: a, kind: rplidar, port: /dev/ttyUSB0}
  - {name: a, kind: x}
