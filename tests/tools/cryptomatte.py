"""Decodes an EXR's Cryptomatte layers as a compositor would, independently of painterly: the
OpenEXR Python package reads the channels and the header, the mmh3 package hashes the names.

For each Cryptomatte layer in the header (cryptomatte/<key>/name), it checks the key, the hash
and conversion names and that each manifest entry is the name's MurmurHash3_32 with the
specification's exponent rule; then, for every name, it sums over the layer's ranks the
coverage where a rank's id is that name's, and writes the matte as raw little-endian float32
(TYPE.NAME-INDEX.f32, rows from the top) into a folder. Prints a JSON report."""
import json
import struct
import sys

import mmh3
import numpy as np
import OpenEXR


def id_bits(name):
    h = mmh3.hash(name, signed=False)
    exponent = (h >> 23) & 0xFF
    if exponent in (0, 0xFF):
        h ^= 1 << 23
    return h


path, out = sys.argv[1], sys.argv[2]
report = {}
with OpenEXR.File(path, separate_channels=True) as f:
    header = f.header()
    channels = f.channels()
    for attribute, type_name in header.items():
        if not (attribute.startswith("cryptomatte/") and attribute.endswith("/name")):
            continue
        key = attribute.split("/")[1]
        prefix = f"cryptomatte/{key}/"
        manifest = json.loads(header[prefix + "manifest"])
        layer = {
            "key_ok": key == f"{id_bits(type_name):08x}"[:7],
            "hash": header[prefix + "hash"],
            "conversion": header[prefix + "conversion"],
            "names": list(manifest),
            "manifest_ok": all(int(v, 16) == id_bits(n) for n, v in manifest.items()),
        }
        # The rank channels: TYPE00.R/G (rank 0), TYPE00.B/A (rank 1), TYPE01.R/G, ...
        ranks = []
        level = 0
        while f"{type_name}{level:02}.R" in channels:
            for id_c, cov_c in (("R", "G"), ("B", "A")):
                ids = channels[f"{type_name}{level:02}.{id_c}"].pixels.astype("<f4")
                cov = channels[f"{type_name}{level:02}.{cov_c}"].pixels.astype("<f4")
                ranks.append((ids.view("<u4"), cov))
            level += 1
        layer["ranks"] = len(ranks)
        total = np.zeros_like(ranks[0][1])
        for i, name in enumerate(manifest):
            bits = id_bits(name)
            matte = np.zeros_like(ranks[0][1])
            for ids, cov in ranks:
                matte += np.where(ids == bits, cov, 0.0)
            total += matte
            matte.astype("<f4").tofile(f"{out}/{type_name}.{i}.f32")
        layer["max_total"] = float(total.max())
        # Ids that no manifest name hashes to (where coverage is not zero).
        known = {id_bits(n) for n in manifest}
        unknown = 0
        for ids, cov in ranks:
            unknown += int(np.sum((cov > 0) & ~np.isin(ids, list(known))))
        layer["unknown_ids"] = unknown
        report[type_name] = layer
print(json.dumps(report))
