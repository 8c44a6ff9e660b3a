"""A minimal OpenEXR reader in the Python standard library (no numpy, no OpenEXR module), for
the scanline FLOAT images `skylut render --out FILE.exr` writes: uncompressed, ZIPS or ZIP
(OpenEXR's file layout and its zip predictor: openexr.com "OpenEXR File Layout"). Anything else
is refused with a message."""
import struct
import zlib

_LINES_PER_CHUNK = {0: 1, 2: 1, 3: 16}  # NO_COMPRESSION, ZIPS_COMPRESSION, ZIP_COMPRESSION


def _undo_zip(data, expected):
    raw = bytearray(zlib.decompress(data)) if len(data) < expected else bytearray(data)
    if len(data) >= expected:
        return bytes(raw)  # stored uncompressed: OpenEXR keeps the smaller of the two
    for i in range(1, len(raw)):  # the predictor: each byte stored as a difference + 128
        raw[i] = (raw[i - 1] + raw[i] - 128) & 0xFF
    half = (len(raw) + 1) // 2
    out = bytearray(len(raw))
    out[0::2] = raw[:half]
    out[1::2] = raw[half:]
    return bytes(out)


def read_rgb(path):
    """Returns (width, height, pixels): pixels[y][x] = (R, G, B) floats, row 0 the first scanline."""
    with open(path, "rb") as f:
        b = f.read()
    if b[:4] != b"\x76\x2f\x31\x01":
        raise ValueError(f"{path}: not an OpenEXR file")
    if b[5] & 0x1E:  # tiled, long names, deep or multi-part
        raise ValueError(f"{path}: not a single-part scanline file")
    pos, attrs = 8, {}
    while b[pos] != 0:
        end = b.index(0, pos)
        name = b[pos:end].decode()
        tend = b.index(0, end + 1)
        kind = b[end + 1:tend].decode()
        (size,) = struct.unpack_from("<i", b, tend + 1)
        attrs[name] = (kind, b[tend + 5:tend + 5 + size])
        pos = tend + 5 + size
    pos += 1
    x0, y0, x1, y1 = struct.unpack("<4i", attrs["dataWindow"][1])
    width, height = x1 - x0 + 1, y1 - y0 + 1
    compression = attrs["compression"][1][0]
    if compression not in _LINES_PER_CHUNK:
        raise ValueError(f"{path}: compression {compression}; this reader decodes none, ZIPS and ZIP")
    channels, c = [], attrs["channels"][1]
    i = 0
    while c[i] != 0:
        end = c.index(0, i)
        (ptype,) = struct.unpack_from("<i", c, end + 1)
        if ptype != 2:
            raise ValueError(f"{path}: channel {c[i:end].decode()} is not FLOAT")
        channels.append(c[i:end].decode())
        i = end + 17
    lines = _LINES_PER_CHUNK[compression]
    chunks = (height + lines - 1) // lines
    offsets = struct.unpack_from(f"<{chunks}Q", b, pos)
    planes = {name: [None] * height for name in channels}
    for off in offsets:
        y, size = struct.unpack_from("<ii", b, off)
        n = min(lines, y1 + 1 - y)
        expected = n * len(channels) * width * 4
        data = b[off + 8:off + 8 + size]
        raw = data if compression == 0 else _undo_zip(data, expected)
        k = 0
        for row in range(n):
            for name in channels:  # stored in the channel list's (sorted) order
                planes[name][y - y0 + row] = struct.unpack_from(f"<{width}f", raw, k)
                k += width * 4
    for want in ("R", "G", "B"):
        if want not in planes:
            raise ValueError(f"{path}: no channel {want}")
    return width, height, [[(planes["R"][y][x], planes["G"][y][x], planes["B"][y][x]) for x in range(width)]
                           for y in range(height)]
