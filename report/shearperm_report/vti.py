"""VTK XML ImageData (.vti) reader: ASCII, binary (base64) and appended (raw or base64) arrays, uncompressed."""
import base64
import re

import numpy as np

from .common import NotRun

VTK_TYPES = {"Int8": "i1", "UInt8": "u1", "Int16": "i2", "UInt16": "u2", "Int32": "i4", "UInt32": "u4",
             "Int64": "i8", "UInt64": "u8", "Float32": "f4", "Float64": "f8"}


def xml_attrs(text):
    return {k.decode(): v.decode() for k, v in re.findall(rb'(\w+)="([^"]*)"', text)}


def read_vti(path):
    """A VTK XML ImageData file: (dims of its cells, spacing, origin, {name: array [z, y, x, comp]})."""
    raw = path.read_bytes()
    start = raw.find(b"<AppendedData")
    head = raw if start < 0 else raw[:start]
    root = xml_attrs(re.search(rb"<VTKFile\b([^>]*)>", head).group(1))
    if root.get("compressor"):
        raise NotRun(f"{path.name}: compressed VTK data is not read by this script")
    image = xml_attrs(re.search(rb"<ImageData\b([^>]*)>", head).group(1))
    ext = [int(v) for v in image["WholeExtent"].split()]
    cells = (ext[1] - ext[0], ext[3] - ext[2], ext[5] - ext[4])
    arrays = {}
    for kind, body in re.findall(rb"<(CellData|PointData)\b[^>]*>(.*?)</\1>", head, re.S):
        dims = cells if kind == b"CellData" else tuple(n + 1 for n in cells)
        for attrs, text in re.findall(rb"<DataArray\b([^>]*?)(?:/>|>(.*?)</DataArray>)", body, re.S):
            a = xml_attrs(attrs)
            values = vti_array(a, text, raw, start, root)
            comps = int(a.get("NumberOfComponents", 1))
            arrays[a.get("Name", f"array{len(arrays)}")] = values.reshape(dims[2], dims[1], dims[0], comps)
    spacing = [float(v) for v in image.get("Spacing", "1 1 1").split()]
    origin = [float(v) for v in image.get("Origin", "0 0 0").split()]
    return cells, spacing, origin, arrays


def vti_array(attrs, text, raw, appended_at, root):
    order = ">" if root.get("byte_order") == "BigEndian" else "<"
    dtype = np.dtype(order + VTK_TYPES[attrs.get("type", "Float32")])
    header = np.dtype(order + VTK_TYPES[root.get("header_type", "UInt32")])
    form = attrs.get("format", "ascii")
    if form == "ascii":
        return np.array(text.split(), dtype=float).astype(dtype)
    if form == "binary":
        blob = base64.b64decode(b"".join(text.split()))
        n = int(np.frombuffer(blob[:header.itemsize], header)[0])
        return np.frombuffer(blob[header.itemsize:header.itemsize + n], dtype)
    section = raw[appended_at:]
    tag_end = section.find(b">")
    encoding = xml_attrs(section[:tag_end]).get("encoding", "raw")
    base = appended_at + raw[appended_at:].find(b"_") + 1
    offset = int(attrs.get("offset", 0))
    if encoding == "base64":
        chunk = base64.b64decode(raw[base + offset:].split(b"<")[0].strip())
    else:
        chunk = raw[base + offset:]
    n = int(np.frombuffer(chunk[:header.itemsize], header)[0])
    return np.frombuffer(chunk[header.itemsize:header.itemsize + n], dtype)
