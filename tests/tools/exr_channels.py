"""Reads an EXR with the OpenEXR Python package (an independent reader) and writes each
channel as raw little-endian float32 into a folder: NAME.f32, rows from the top. Prints the
channel names, their types and the image size as JSON."""
import json
import sys

import numpy as np
import OpenEXR

path, out = sys.argv[1], sys.argv[2]
with OpenEXR.File(path, separate_channels=True) as f:
    info = {}
    for name, channel in f.channels().items():
        pixels = channel.pixels
        info[name] = {"type": str(pixels.dtype), "shape": list(pixels.shape)}
        pixels.astype("<f4").tofile(f"{out}/{name}.f32")
    header = f.header()
    texts = {k: v for k, v in header.items() if isinstance(v, str)}
    print(json.dumps({"channels": info, "compression": str(header["compression"]),
                      "texts": texts}))
