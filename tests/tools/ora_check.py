"""Reads an OpenRaster file as a painting program would, independently of painterly: Python's
zipfile opens the container, xml.etree its stack.xml and Pillow each PNG; Pillow's own
alpha_composite flattens the layers bottom to top. Compares the result with PNG (the frame
painterly wrote beside it) and prints a JSON report.

    python ora_check.py FILE.ora FRAME.png"""
import io
import json
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
from PIL import Image

ora, png = sys.argv[1], sys.argv[2]
report = {}
with zipfile.ZipFile(ora) as z:
    infos = z.infolist()
    report["first"] = infos[0].filename
    report["mimetype"] = z.read("mimetype").decode()
    report["mimetype_stored"] = infos[0].compress_type == zipfile.ZIP_STORED
    root = ET.fromstring(z.read("stack.xml"))
    report["size"] = [int(root.get("w")), int(root.get("h"))]
    layers = root.find("stack").findall("layer")
    report["layers"] = [l.get("name") for l in layers]  # top first
    report["ops"] = sorted({l.get("composite-op", "svg:src-over") for l in layers})
    images = []
    for l in reversed(layers):  # bottom first
        im = Image.open(io.BytesIO(z.read(l.get("src"))))
        report.setdefault("modes", []).append(im.mode)
        images.append(im.convert("RGBA"))
    flat = images[0]
    for im in images[1:]:
        flat = Image.alpha_composite(flat, im)
    merged = Image.open(io.BytesIO(z.read("mergedimage.png"))).convert("RGBA")
    thumb = Image.open(io.BytesIO(z.read("Thumbnails/thumbnail.png")))
    report["thumbnail"] = list(thumb.size)
frame = np.asarray(Image.open(png).convert("RGBA"), dtype=np.int32)
flat = np.asarray(flat, dtype=np.int32)
diff = np.abs(flat[..., :3] - frame[..., :3])
report["mean_diff"] = float(diff.mean())
report["p99_diff"] = float(np.percentile(diff, 99))
report["max_diff"] = int(diff.max())
report["merged_is_frame"] = bool((np.asarray(merged, dtype=np.int32) == frame).all())
# The stroke layer's share of transparent pixels (the strokes' gaps and the background).
top = np.asarray(images[-1])
report["strokes_transparent"] = float((top[..., 3] == 0).mean())
print(json.dumps(report))
