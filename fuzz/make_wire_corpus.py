#!/usr/bin/env python3
"""Writes the seed corpus of wire_decode_fuzz (fuzz/corpus/wire_decode/) from the format as
docs/lab-link.md specifies it, with Python's own struct packing and zlib CRC-32 (an encoder
independent of rths/lablink/wire.cc): one valid datagram of each type and a few invalid ones."""
import os
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus", "wire_decode")


def datagram(mtype, session, seq, tick, count, payload, version=1, magic=b"RTHS"):
    body = magic + struct.pack("<HHIIQH", version, mtype, session, seq, tick, count) + payload
    return body + struct.pack("<I", zlib.crc32(body) & 0xFFFFFFFF)


def layout(rate, command, feedback):
    b = struct.pack("<dBB", rate, len(command), len(feedback))
    for n in command + feedback:
        b += bytes([len(n)]) + n.encode()
    return b


def values(mtype, tick, xs):
    return datagram(mtype, 0x1234ABCD, tick + 1, tick, len(xs), struct.pack("<%dd" % len(xs), *xs))


def main():
    os.makedirs(OUT, exist_ok=True)
    lay = layout(1024.0, ["x_cmd_m", "current_A"], ["force_N", "x_meas_m"])
    seeds = {
        "hello": datagram(1, 0x1234ABCD, 0, 0, len(lay), lay),
        "welcome": datagram(2, 0x1234ABCD, 0, 0, len(lay), lay),
        "reject": datagram(3, 0x1234ABCD, 0, 0, 12, b"layout: rate"),
        "command_2ch": values(4, 41, [0.0125, 0.8]),
        "feedback_2ch": values(5, 41, [-1.5e5, 0.0124]),
        "command_32ch": values(4, 7, [float(i) for i in range(32)]),
        "bye": datagram(6, 0x1234ABCD, 99, 2000, 0, b""),
        # invalid: bad CRC, truncated, wrong version, count beyond the length, NaN value
        "bad_crc": values(4, 1, [1.0])[:-1] + b"\x00",
        "truncated": values(5, 1, [1.0, 2.0])[:-5],
        "version2": datagram(4, 1, 1, 1, 1, struct.pack("<d", 1.0), version=2),
        "bad_count": datagram(4, 1, 1, 1, 3, struct.pack("<d", 1.0)),
        "nan_value": datagram(5, 1, 1, 1, 1, struct.pack("<d", float("nan"))),
        "hello_bad_layout": datagram(1, 5, 0, 0, 11, struct.pack("<dBB", 1024.0, 1, 1) + b"\x05"),
    }
    for name, data in seeds.items():
        with open(os.path.join(OUT, name), "wb") as f:
            f.write(data)
    print(f"wrote {len(seeds)} seeds to {OUT}")


if __name__ == "__main__":
    sys.exit(main())
