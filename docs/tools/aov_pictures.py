"""The README's pictures of an AOV EXR's layers, in false colour: reads FILE.exr with the OpenEXR
Python package and writes PREFIX-base.png (the Gooch shading, back to sRGB), PREFIX-depth.png
(Z, near light to far dark, the background black), PREFIX-normal.png (N mapped as 0.5 + 0.5 N),
PREFIX-direction.png (the direction's angle as hue, its confidence as brightness),
PREFIX-object.png (one colour per object id) and PREFIX-stroke.png (one colour per stroke id);
with the Cryptomatte layers, PREFIX-cryptomatte.png (CryptoObject's ranks, each id's colour
weighted by its coverage, as a compositor's preview shows it) and PREFIX-matte.png (the matte
of the manifest's first object, its coverage as grey).

    python docs/tools/aov_pictures.py spot.exr docs/images/aov-spot
"""
import json
import struct
import sys
import zlib

import numpy as np
import OpenEXR


def write_png(path, rgb):
    """rgb: (h, w, 3) uint8."""
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def to_srgb(linear):
    v = np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * np.power(np.maximum(linear, 0), 1 / 2.4) - 0.055)
    return (np.clip(v, 0, 1) * 255 + 0.5).astype(np.uint8)


def hsv(h, s, v):
    """h in [0, 1), arrays; returns (..., 3) floats."""
    i = np.floor(h * 6).astype(int) % 6
    f = h * 6 - np.floor(h * 6)
    p, q, t = v * (1 - s), v * (1 - f * s), v * (1 - (1 - f) * s)
    choices = [(v, t, p), (q, v, p), (p, v, t), (p, q, v), (t, p, v), (v, p, q)]
    out = np.zeros(h.shape + (3,))
    for k, (r, g, b) in enumerate(choices):
        m = i == k
        out[m] = np.stack([r[m], g[m], b[m]], axis=-1)
    return out


path, prefix = sys.argv[1], sys.argv[2]
with OpenEXR.File(path, separate_channels=True) as f:
    c = {name: np.asarray(ch.pixels, dtype=np.float32) for name, ch in f.channels().items()}
    header = dict(f.header())

base = np.stack([c["base.R"], c["base.G"], c["base.B"]], axis=-1)
write_png(f"{prefix}-base.png", to_srgb(base))

z = c["Z"]
on = np.isfinite(z)
near, far = z[on].min(), z[on].max()
shade = np.zeros_like(z)
shade[on] = 1.0 - 0.85 * (z[on] - near) / max(far - near, 1e-12)
write_png(f"{prefix}-depth.png", (np.stack([shade] * 3, axis=-1) * 255).astype(np.uint8))

dx, dy = c["direction.X"], c["direction.Y"]
conf = np.sqrt(dx * dx + dy * dy)
angle = np.arctan2(dy, dx)  # (-90, 90] degrees: a line field
hue = (angle / np.pi) % 1.0
write_png(f"{prefix}-direction.png", (hsv(hue, np.ones_like(hue), np.clip(conf, 0, 1)) * 255).astype(np.uint8))

n = np.stack([c["N.X"], c["N.Y"], c["N.Z"]], axis=-1)
lit = np.linalg.norm(n, axis=-1) > 0
write_png(f"{prefix}-normal.png", (np.where(lit[..., None], 0.5 + 0.5 * n, 0.0) * 255 + 0.5).astype(np.uint8))


def false_colour(ids, saturation):
    golden = (ids * 0.618034) % 1.0
    return (hsv(golden, np.full(golden.shape, saturation), np.where(ids > 0, 0.95, 0.0)) * 255).astype(np.uint8)


write_png(f"{prefix}-object.png", false_colour(c["object.id"].astype(np.int64), 0.65))
strokes = c["stroke.id"].astype(np.int64)
write_png(f"{prefix}-stroke.png", false_colour(strokes, 0.8))
if "CryptoObject00.R" in c:
    ranks = []
    level = 0
    while f"CryptoObject{level:02}.R" in c:
        for i, cov in (("R", "G"), ("B", "A")):
            ranks.append((c[f"CryptoObject{level:02}.{i}"].view(np.uint32), c[f"CryptoObject{level:02}.{cov}"]))
        level += 1
    preview = np.zeros(ranks[0][1].shape + (3,))
    for bits, cov in ranks:
        # A colour from the id's bits, as compositors' previews make one.
        hue = (bits & 0xFFFF) / 65536.0
        preview += cov[..., None] * hsv(hue, np.full(hue.shape, 0.7), np.full(hue.shape, 0.95))
    write_png(f"{prefix}-cryptomatte.png", (np.clip(preview, 0, 1) * 255 + 0.5).astype(np.uint8))
    key = next(k for k, v in header.items() if k.endswith("/name") and v == "CryptoObject")
    manifest = json.loads(header[key.replace("/name", "/manifest")])
    name, hex_id = next(iter(manifest.items()))
    matte = sum(np.where(bits == int(hex_id, 16), cov, 0.0) for bits, cov in ranks)
    write_png(f"{prefix}-matte.png", (np.stack([matte] * 3, axis=-1) * 255 + 0.5).astype(np.uint8))
    print(f"wrote {prefix}-cryptomatte.png, -matte.png (the matte of '{name}')")

print(
    f"wrote {prefix}-base.png, -depth.png (Z {near:.3f} to {far:.3f}), -normal.png, -direction.png, "
    f"-object.png, -stroke.png ({len(np.unique(strokes[strokes > 0]))} strokes on top somewhere)"
)
