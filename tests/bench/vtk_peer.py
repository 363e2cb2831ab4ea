#!/usr/bin/python3
"""VTK's CPU ray caster on a scalar NRRD volume, for tests/bench/cpu_peer_bench.sh.

vtkFixedPointVolumeRayCastMapper, trilinear, shaded, 1 mm samples, the front framing
(ResetCamera with the camera on +y, view-up +z, 30 degree view angle), the transfer function
and lighting of an svr view file. Prints the median frame time over --frames renders after a
warm-up, and writes the camera it used as an svr view (--view-out) so svr renders the same frame.

  xvfb-run -a /usr/bin/python3 vtk_peer.py VOLUME.nhdr --tf TF.json --view-out VIEW.json
"""
import argparse
import json
import math
import os
import re
import statistics
import sys
import time

import numpy
import vtk
from vtk.util import numpy_support

NRRD_TYPES = {"int8": "i1", "signed char": "i1", "uint8": "u1", "uchar": "u1",
              "unsigned char": "u1", "int16": "i2", "short": "i2", "uint16": "u2",
              "ushort": "u2", "unsigned short": "u2", "int32": "i4", "int": "i4",
              "uint32": "u4", "float": "f4", "double": "f8"}


def read_nrrd(path):
    """A raw (uncompressed) NRRD with an attached or detached header; the array is (z, y, x)."""
    with open(path, "rb") as f:
        blob = f.read()
    header, _, attached = blob.partition(b"\n\n")
    fields = {}
    for line in header.decode("latin-1").splitlines()[1:]:
        if line.startswith("#") or ":" not in line or ":=" in line:
            continue
        key, value = line.split(":", 1)
        fields[key.strip().lower()] = value.strip()
    if fields.get("encoding", "raw") != "raw":
        sys.exit(f"{path}: only raw NRRD encoding is supported here")
    sizes = [int(v) for v in fields["sizes"].split()]
    if "space directions" in fields:  # the vectors' lengths (svr renders in the volume's frame)
        vectors = re.findall(r"\(([^)]*)\)", fields["space directions"])
        spacing = [math.sqrt(sum(float(c) ** 2 for c in v.split(","))) for v in vectors]
    else:
        spacing = [float(v) for v in fields.get("spacings", "1 1 1").split()]
    kind = NRRD_TYPES.get(fields["type"])
    if kind is None:
        sys.exit(f"{path}: NRRD type {fields['type']} is not supported here")
    order = "<" if fields.get("endian", "little") == "little" else ">"
    if "data file" in fields:
        with open(os.path.join(os.path.dirname(path), fields["data file"]), "rb") as f:
            payload = f.read()
    else:
        payload = attached
    data = numpy.frombuffer(payload, dtype=order + kind, count=sizes[0] * sizes[1] * sizes[2])
    return data.reshape(sizes[2], sizes[1], sizes[0]).astype(data.dtype.newbyteorder("=")), spacing


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("volume")
    ap.add_argument("--tf", required=True, help="svr preset JSON: points [x, r, g, b, a]")
    ap.add_argument("--view-out", required=True)
    ap.add_argument("--width", type=int, default=800)
    ap.add_argument("--height", type=int, default=600)
    ap.add_argument("--frames", type=int, default=10)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--sample-mm", type=float, default=1.0)
    ap.add_argument("--png-out", help="also write VTK's last frame here")
    a = ap.parse_args()

    values, spacing = read_nrrd(a.volume)
    image = vtk.vtkImageData()
    image.SetDimensions(values.shape[2], values.shape[1], values.shape[0])
    image.SetSpacing(*spacing)
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(values.ravel(), deep=True))

    with open(a.tf) as f:
        points = json.load(f)["points"]
    colors = vtk.vtkColorTransferFunction()
    opacity = vtk.vtkPiecewiseFunction()
    for x, r, g, b, alpha in points:
        colors.AddRGBPoint(x, r, g, b)
        opacity.AddPoint(x, alpha)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(colors)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(min(spacing))  # svr: opacity per smallest voxel side
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOn()
    prop.SetAmbient(0.35)
    prop.SetDiffuse(0.65)
    prop.SetSpecular(0.25)
    prop.SetSpecularPower(32)

    mapper = vtk.vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputData(image)
    mapper.SetNumberOfThreads(a.threads)
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetSampleDistance(a.sample_mm)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0, 0, 0)
    renderer.AddVolume(volume)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(a.width, a.height)
    window.AddRenderer(renderer)
    camera = renderer.GetActiveCamera()
    camera.SetFocalPoint(0, 0, 0)
    camera.SetPosition(0, 1, 0)
    camera.SetViewUp(0, 0, 1)
    camera.SetViewAngle(30)
    renderer.ResetCamera()

    window.Render()  # warm-up: the mapper's tables and gradients
    times = []
    for _ in range(a.frames):
        camera.Azimuth(0.0)  # leaves the view as it is, but makes the next Render() render
        renderer.Modified()
        start = time.perf_counter()
        window.Render()
        times.append((time.perf_counter() - start) * 1e3)

    if a.png_out:
        grab = vtk.vtkWindowToImageFilter()
        grab.SetInput(window)
        grab.Update()
        png = vtk.vtkPNGWriter()
        png.SetFileName(a.png_out)
        png.SetInputConnection(grab.GetOutputPort())
        png.Write()

    # VTK puts voxel i at i * spacing; svr puts its centre at (i + 0.5) * spacing.
    shift = [0.5 * s for s in spacing]
    view = {
        "camera": {"position": [p + d for p, d in zip(camera.GetPosition(), shift)],
                   "focalPoint": [p + d for p, d in zip(camera.GetFocalPoint(), shift)],
                   "viewUp": list(camera.GetViewUp()), "viewAngle": camera.GetViewAngle()},
        "transferFunction": {"points": points},
        "lighting": {"ambient": 0.35, "diffuse": 0.65, "specular": 0.25, "shininess": 32},
    }
    with open(a.view_out, "w") as f:
        json.dump(view, f, indent=1)
    print(f"vtk_median_ms {statistics.median(times):.1f}")
    print(f"vtk_frames_ms {' '.join(f'{t:.1f}' for t in times)}")


if __name__ == "__main__":
    main()
