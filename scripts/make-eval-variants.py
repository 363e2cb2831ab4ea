#!/usr/bin/env python3
"""The evaluation's own variants of the samples (issue 13), in other voxel types:

  mri-float32.nii.gz   the Colin27 T1 (ch2.nii.gz) as float32: v * 13.7 - 250 (negative values)
  atlas-int16.nii.gz   the AAL atlas (aal.nii.gz) as signed int16 labels: label v -> 251 v + 7
                       (0 stays 0, the background; labels are integers >= 0), NIfTI intent "label"

Usage: scripts/make-eval-variants.py SAMPLES_DIR OUT_DIR   (files already there are kept)
Standard library only: the NIfTI-1 header is copied with its type, size and offset changed.
"""
import array
import gzip
import os
import struct
import sys


def read_nifti(path):
    blob = gzip.open(path).read()
    if struct.unpack("<i", blob[0:4])[0] != 348:
        sys.exit(f"{path}: not a little-endian NIfTI-1 file")
    datatype, bitpix = struct.unpack("<hh", blob[70:74])
    offset = int(struct.unpack("<f", blob[108:112])[0])
    if datatype != 2 or bitpix != 8:
        sys.exit(f"{path}: expected uint8 voxels (datatype 2), found datatype {datatype}")
    return bytearray(blob[:348]), blob[offset:]


def write_nifti(path, header, datatype, bitpix, intent, payload):
    header[68:70] = struct.pack("<h", intent)
    header[70:74] = struct.pack("<hh", datatype, bitpix)
    header[108:112] = struct.pack("<f", 352.0)
    header[112:120] = struct.pack("<ff", 0.0, 0.0)  # no scaling: the values are the data
    tmp = path + ".tmp"
    with gzip.open(tmp, "wb") as f:
        f.write(bytes(header) + b"\0\0\0\0" + payload)
    os.replace(tmp, path)
    print(f"wrote {path}")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    samples, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    mri = os.path.join(out, "mri-float32.nii.gz")
    if not os.path.exists(mri):
        header, voxels = read_nifti(os.path.join(samples, "ch2.nii.gz"))
        write_nifti(mri, header, 16, 32, 0, array.array("f", (v * 13.7 - 250.0 for v in voxels)).tobytes())
    else:
        print(f"kept  {mri}")
    atlas = os.path.join(out, "atlas-int16.nii.gz")
    if not os.path.exists(atlas):
        header, voxels = read_nifti(os.path.join(samples, "aal.nii.gz"))
        write_nifti(atlas, header, 4, 16, 1002, array.array("h", (251 * v + 7 if v else 0 for v in voxels)).tobytes())
    else:
        print(f"kept  {atlas}")


if __name__ == "__main__":
    main()
