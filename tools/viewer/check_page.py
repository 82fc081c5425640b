#!/usr/bin/env python3
"""check_page.py - what tools/viewer/test_viewer.sh checks the viewer's page
against, read independently of the viewer's own C and JavaScript:

  check_page.py pose LOG T        the robot at simulation second T from the
                                  log's robot_state_t events: "x y heading status"
  check_page.py span LOG          first and last robot-state second: "t0 t1"
  check_page.py png FILE          a screenshot's "width height colours inked"
                                  (distinct colours, fraction of non-white pixels)
  check_page.py attrs             <body data-*> of a DOM dump on stdin, as
                                  name=value lines
  check_page.py bad-event LOG OUT LOG with one robot-state event whose data is
                                  cut short (fails the wire check) appended
  check_page.py corrupt LOG OUT   LOG with the 10th event's data length made
                                  absurd (a corrupt frame in the middle)

The log format is LCM's event log (sync word 0xEDA1DA01, event number,
timestamp, channel length, data length, big-endian; then channel and data).
robot_state_t is read by its layout in msgs/gadpp.lcm: 8-byte fingerprint,
header_t (int16, int32, int64 x 3, 16 bytes), then x, y, heading, v, omega,
goal_x, goal_y, radius (doubles), plan_id (int64), status (int8),
collisions (int32). Uses only Python's standard library.
"""
import math
import re
import struct
import sys
import zlib

SYNC = 0xEDA1DA01
STATUS = ["waiting", "driving", "holding", "arrived", "stopped"]
STATE_LEN = 8 + 46 + 64 + 8 + 1 + 4


def events(path):
    """(offset, channel, data) of each whole event."""
    data = open(path, "rb").read()
    at = 0
    while at + 28 <= len(data):
        sync, _num, _ts, chlen, dlen = struct.unpack(">IqqII", data[at:at + 28])
        if sync != SYNC:
            raise SystemExit("check_page: %s: no event at byte %d" % (path, at))
        end = at + 28 + chlen + dlen
        if end > len(data):
            break
        yield at, data[at + 28:at + 28 + chlen].decode("latin-1"), data[at + 28 + chlen:end]
        at = end


def states(path):
    out = []
    for _at, ch, d in events(path):
        if ch != "GADPP_ROBOT_STATE" or len(d) != STATE_LEN:
            continue
        utime = struct.unpack(">q", d[8 + 14:8 + 22])[0]
        x, y, h, v = struct.unpack(">dddd", d[54:86])
        status = d[54 + 64 + 8]
        out.append((utime / 1e6, x, y, h, v, status))
    out.sort(key=lambda s: s[0])
    if not out:
        raise SystemExit("check_page: %s: no robot state" % path)
    return out


def pose(path, t):
    s = states(path)
    i = 0
    for k, st in enumerate(s):
        if st[0] <= t:
            i = k
    a = s[i]
    x, y, h = a[1], a[2], a[3]
    if t > a[0] and i + 1 < len(s) and s[i + 1][0] > a[0]:
        b = s[i + 1]
        u = (t - a[0]) / (b[0] - a[0])
        dh = b[3] - a[3]
        dh -= 2 * math.pi * round(dh / (2 * math.pi))
        x, y, h = a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]), a[3] + u * dh
    st = STATUS[a[5]] if a[5] < len(STATUS) else str(a[5])
    print("%.4f %.4f %.5f %s" % (x, y, h, st))


def png(path):
    """Decodes an 8-bit RGB or RGBA PNG (what Chromium writes)."""
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit("check_page: %s: not a PNG" % path)
    at, idat, w = 8, b"", 0
    while at < len(data):
        n, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _c, _f, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise SystemExit("check_page: %s: PNG type %d/%d not handled" % (path, depth, ctype))
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        at += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev = bytearray(stride)
    colours, inked, at = set(), 0, 0
    for _row in range(h):
        f = raw[at]
        line = bytearray(raw[at + 1:at + 1 + stride])
        at += 1 + stride
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        for i in range(0, stride, bpp * 3):
            px = bytes(line[i:i + 3])
            colours.add(px)
            if min(px) < 235:
                inked += 1
        prev = line
    print("%d %d %d %.4f" % (w, h, len(colours), inked / float(max(1, (w // 3) * h))))


def attrs():
    dom = sys.stdin.read()
    m = re.search(r"<body([^>]*)>", dom)
    if not m:
        raise SystemExit("check_page: no <body> in the DOM dump")
    for name, value in re.findall(r'data-([a-z-]+)="([^"]*)"', m.group(1)):
        print("%s=%s" % (name, value))


def write_events(out, evs):
    with open(out, "wb") as f:
        for n, (ch, d) in enumerate(evs):
            c = ch.encode()
            f.write(struct.pack(">IqqII", SYNC, n, 0, len(c), len(d)) + c + d)


def bad_event(path, out):
    evs = [(ch, d) for _at, ch, d in events(path)]
    good = [d for ch, d in evs if ch == "GADPP_ROBOT_STATE" and len(d) == STATE_LEN]
    evs.append(("GADPP_ROBOT_STATE", good[-1][:STATE_LEN - 7]))
    write_events(out, evs)


def corrupt(path, out):
    data = bytearray(open(path, "rb").read())
    offs = [at for at, _ch, _d in events(path)]
    at = offs[min(9, len(offs) - 1)]
    data[at + 24:at + 28] = struct.pack(">I", 0x7FFFFFF0)
    open(out, "wb").write(bytes(data))


def main(argv):
    if len(argv) == 4 and argv[1] == "pose":
        pose(argv[2], float(argv[3]))
    elif len(argv) == 3 and argv[1] == "span":
        s = states(argv[2])
        print("%.3f %.3f" % (s[0][0], s[-1][0]))
    elif len(argv) == 3 and argv[1] == "png":
        png(argv[2])
    elif len(argv) == 2 and argv[1] == "attrs":
        attrs()
    elif len(argv) == 4 and argv[1] == "bad-event":
        bad_event(argv[2], argv[3])
    elif len(argv) == 4 and argv[1] == "corrupt":
        corrupt(argv[2], argv[3])
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
