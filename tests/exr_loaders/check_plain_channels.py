#!/usr/bin/env python3
"""Reads a baked directory's tables as a web or Python integrator would, with PyPI's OpenEXR
(not skylut's reader), and checks what three.js's EXRLoader requires of them (its parser's
rules: channels R, G, B, A, Y only and R, G, B present, a compression it decodes, one scanline
part, FLOAT or HALF pixels), that every double attribute is also in the string attribute
skylut:metadata_json (EXRLoader skips doubles), and that the pixels looked up by channel name
hash to skylut:content_hash (docs/lut_format.md "Content hash"). Exit 0 when all hold, 1 with
the first problem, 77 when the OpenEXR module is missing (the test is skipped)."""
import hashlib
import json
import os
import sys

try:
    import numpy as np
    import OpenEXR
except ImportError as e:
    print(f"skipped: PyPI OpenEXR / numpy not importable ({e}); "
          "pip install OpenEXR numpy into build/pyenv", file=sys.stderr)
    sys.exit(77)

# three.js r176 EXRLoader: the channel names it accepts and the compressions it decodes.
EXRLOADER_CHANNELS = {"R", "G", "B", "A", "Y"}
EXRLOADER_COMPRESSIONS = {"NO_COMPRESSION", "RLE_COMPRESSION", "ZIPS_COMPRESSION", "ZIP_COMPRESSION",
                          "PIZ_COMPRESSION", "PXR24_COMPRESSION", "DWAA_COMPRESSION", "DWAB_COMPRESSION"}


def fail(path, what):
    print(f"{path}: {what}", file=sys.stderr)
    sys.exit(1)


def check_file(path, manifest_entry):
    with OpenEXR.File(path, separate_channels=True) as f:
        if len(f.parts) != 1:
            fail(path, f"{len(f.parts)} parts; EXRLoader reads single-part files")
        header = f.header()
        channels = f.channels()
        names = set(channels)
        if not names <= EXRLOADER_CHANNELS or not {"R", "G", "B"} <= names:
            fail(path, f"channels {sorted(names)}; EXRLoader needs R, G, B (A, Y) only")
        compression = str(header["compression"]).split(".")[-1]
        if compression not in EXRLOADER_COMPRESSIONS:
            fail(path, f"compression {compression}: EXRLoader cannot decode it")
        if str(header.get("type", "scanlineimage")).split(".")[-1] not in ("scanlineimage", "Storage.scanlineimage"):
            fail(path, f"type {header.get('type')}; expected a scanline image")
        meta = json.loads(header["skylut:metadata_json"])
        for key, value in header.items():
            if not key.startswith("skylut:") or key == "skylut:metadata_json":
                continue
            name = key[len("skylut:"):]
            if isinstance(value, np.ndarray) or isinstance(value, float):  # a double attribute
                if name not in meta or float(meta[name]) != float(np.asarray(value).reshape(-1)[0]):
                    fail(path, f"{key} = {value} is not in skylut:metadata_json as the same number")
        if meta["content_hash"] != header["skylut:content_hash"]:
            fail(path, "skylut:metadata_json's content_hash differs from skylut:content_hash")
        # The pixels by channel name, in the documented order R, G, B; rows first scanline first.
        planes = [channels[c].pixels for c in ("R", "G", "B")]
        dtype = planes[0].dtype
        if dtype not in (np.float32, np.float16):
            fail(path, f"pixel type {dtype}; expected FLOAT or HALF")
        interleaved = np.stack(planes, axis=-1).astype(dtype.newbyteorder("<"))
        width, height = meta["size_mu"], meta["size_r"]
        if meta["table"] == "scattering":
            width, height = meta["size_nu"] * meta["size_mu_s"], meta["size_r"] * meta["size_mu"]
        if interleaved.shape != (height, width, 3):
            fail(path, f"image {interleaved.shape[1]} x {interleaved.shape[0]}; the sizes give {width} x {height}")
        if not np.all(np.isfinite(interleaved)):
            fail(path, "a texel is not finite")
        digest = "sha256:" + hashlib.sha256(interleaved.tobytes()).hexdigest()
        if digest != header["skylut:content_hash"]:
            fail(path, f"pixels read by channel name hash to {digest}; skylut:content_hash is "
                       f"{header['skylut:content_hash']}")
        if digest != manifest_entry["content_hash"]:
            fail(path, "the manifest's content_hash differs from the file's")
    return len(names)


def main():
    if len(sys.argv) != 2:
        print("usage: check_plain_channels.py BAKED_DIR", file=sys.stderr)
        return 2
    directory = sys.argv[1]
    with open(os.path.join(directory, "skylut.json")) as f:
        manifest = json.load(f)
    for key, entry in manifest["tables"].items():
        path = os.path.join(directory, entry["file"])
        check_file(path, entry)
        print(f"{entry['file']}: R, G, B; metadata in strings; content hash matches")
    if "params_std140_base64" not in manifest:
        fail(directory, "the manifest has no params_std140_base64")
    return 0


if __name__ == "__main__":
    sys.exit(main())
