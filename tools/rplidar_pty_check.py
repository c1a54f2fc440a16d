#!/usr/bin/env python3
"""An RPLIDAR client that is not Strata's code: asks a device (or `strata devsim rplidar --pty PATH`)
for its info and health, starts a standard scan and decodes 400 nodes, using only Python's standard
library and the protocol as Slamtec documents it. Usage: tools/rplidar_pty_check.py /tmp/rplidar"""
import os, select, sys, time, tty

def read_exactly(fd, n, timeout_s=2.0):
    data, start = b"", time.time()
    while len(data) < n and time.time() - start < timeout_s:
        ready, _, _ = select.select([fd], [], [], 0.2)
        if ready:
            data += os.read(fd, n - len(data))
    return data

def main(path):
    fd = os.open(path, os.O_RDWR | os.O_NOCTTY)
    tty.setraw(fd)
    os.write(fd, bytes([0xA5, 0x50]))
    info = read_exactly(fd, 27)
    if info[:2] != b"\xa5\x5a" or info[6] != 0x04:
        sys.exit("GET_INFO: bad answer %s" % info.hex())
    print("model 0x%02x firmware %d.%02d hardware %d serial %s" % (info[7], info[9], info[8], info[10], info[11:27].hex()))
    os.write(fd, bytes([0xA5, 0x52]))
    health = read_exactly(fd, 10)
    print("health status %d error code %d" % (health[7], health[8] | health[9] << 8))
    os.write(fd, bytes([0xA5, 0x20]))
    data = read_exactly(fd, 7 + 5 * 400, timeout_s=5.0)
    if data[:7] != bytes.fromhex("a55a0500004081"):
        sys.exit("SCAN: bad descriptor %s" % data[:7].hex())
    bad = 0
    for i in range(7, len(data) - 4, 5):
        b = data[i:i + 5]
        if ((b[0] ^ (b[0] >> 1)) & 1) == 0 or (b[1] & 1) == 0:
            bad += 1
    print("nodes %d, check-bit failures %d, first: %.2f deg %.0f mm" %
          ((len(data) - 7) // 5, bad, ((data[8] | data[9] << 8) >> 1) / 64.0, (data[10] | data[11] << 8) / 4.0))
    os.write(fd, bytes([0xA5, 0x25]))
    sys.exit(1 if bad else 0)

if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/rplidar")
