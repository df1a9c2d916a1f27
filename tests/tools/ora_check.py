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
    size = tuple(report["size"])
    report["layers"], report["groups"], ops, modes = [], [], set(), []

    def flatten(stack):
        """The stack's children composited bottom to top onto transparency (a nested stack
        is a group: flattened by itself first, then composited)."""
        out = Image.new("RGBA", size, (0, 0, 0, 0))
        for child in reversed(list(stack)):
            if child.tag == "stack":
                report["groups"].append(child.get("name"))
                im = flatten(child)
            else:
                report["layers"].append(child.get("name"))
                ops.add(child.get("composite-op", "svg:src-over"))
                im = Image.open(io.BytesIO(z.read(child.get("src"))))
                modes.append(im.mode)
                im = im.convert("RGBA")
            out = Image.alpha_composite(out, im)
        return out

    flat = flatten(root.find("stack"))
    report["layers"].reverse()  # top first, as stack.xml lists them
    report["ops"], report["modes"] = sorted(ops), modes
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
# The stroke layer's share of transparent pixels (the strokes' gaps and the background), where
# the file has one stroke layer; where it has one per coarse-to-fine layer, each one's share
# of covered pixels, coarsest first.
with zipfile.ZipFile(ora) as z:
    if "data/strokes.png" in z.namelist():
        top = np.asarray(Image.open(io.BytesIO(z.read("data/strokes.png"))).convert("RGBA"))
        report["strokes_transparent"] = float((top[..., 3] == 0).mean())
    layered = sorted(n for n in z.namelist() if n.startswith("data/strokes-"))
    report["stroke_layers_covered"] = [
        float((np.asarray(Image.open(io.BytesIO(z.read(n))).convert("RGBA"))[..., 3] > 0).mean())
        for n in layered
    ]
print(json.dumps(report))
