"""Writes a grey-scale PNG from rows of byte values (no dependency beyond the standard
library), for the map scripts beside it."""
import struct
import zlib


def chunk(kind, data):
    c = kind + data
    return struct.pack(">I", len(data)) + c + struct.pack(">I", zlib.crc32(c) & 0xFFFFFFFF)


def write(path, img):
    """Writes `img` (rows of values 0 to 255, row 0 the top) to `path` as an 8-bit PNG."""
    h, w = len(img), len(img[0])
    raw = b"".join(b"\x00" + bytes(row) for row in img)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)
