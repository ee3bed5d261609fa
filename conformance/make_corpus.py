#!/usr/bin/env python3
"""Regenerates the conformance corpus of conformance/ (conformance/README.md).

    python3 conformance/make_corpus.py --morphpack build/gltf-tools/morphpack \
        --validate build/conformance/morphpack-validate

Valid files are `morphpack pack` output of `morphpack sample` sequences and of small glTF
inputs generated here (several meshes, primitives, clips, seams, a primitive without
indices). Each invalid file is one of them with one small edit that breaks exactly one rule
of spec/README.md section 6 (or, for the stream/ area, one bitstream rule of Appendix A,
reported under R21). Every case is written as <area>/<case>.glb|.gltf beside
<case>.report.json, the complete report of morphpack-validate (Khronos messages included
when the Khronos validator is installed), and listed in corpus.json with the rule it passes
or breaks. The generator checks that each valid case has no error and that each invalid case
reports its rule's code and no other error code of the extension.
"""
import argparse
import base64
import copy
import json
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

EXT = "EXT_morph_pca_compression"
HERE = os.path.dirname(os.path.abspath(__file__))
AREAS = ["valid", "extension", "sections", "header", "primitives", "clips", "data", "stream", "connectivity",
         "file"]
RULE_CODES = {
    "R1": "EXT_NOT_DECLARED", "R2": "EXT_REQUIRED_WITHOUT_FALLBACK", "R3": "EXT_PROPERTY_INVALID",
    "R4": "SECTION_VIEW_INVALID", "R5": "SECTION_VIEW_SHARED", "R6": "SECTION_COUNT_MISMATCH",
    "R7": "HEADER_MISMATCH", "R8": "STEP_MISMATCH", "R9": "PRIMITIVE_COUNT_MISMATCH",
    "R10": "PRIMITIVE_MODE_NOT_TRIANGLES", "R11": "VERTEX_MAP_INVALID",
    "R12": "VERTEX_MAP_OUT_OF_RANGE", "R13": "TRIANGLE_COUNT_MISMATCH",
    "R14": "TARGET_LAYOUT_INVALID", "R15": "CLIP_SAMPLER_INVALID", "R16": "CLIP_OUTPUT_INVALID",
    "R17": "CLIP_RANGE_INVALID", "R18": "CLIP_DUPLICATE", "R19": "WEIGHTS_CHANNEL_UNLISTED",
    "R20": "DEFAULT_WEIGHTS_INVALID", "R21": "STREAM_INVALID", "R22": "MIN_MAX_MISMATCH",
    "R23": "FALLBACK_MISMATCH", "R24": "CONNECTIVITY_LAYOUT_INVALID", "R25": "CONNECTIVITY_MISMATCH",
    "R26": "DECODED_ACCESSOR_SPARSE", "R27": "STREAM_FEATURES_MISMATCH", "R28": "FALLBACK_BUFFER_INVALID",
    "R29": "DERIVED_BOUNDS_INVALID", "R30": "DECODED_ACCESSOR_SHARED", "R31": "EXT_UNUSED",
}
OWN_CODES = set(RULE_CODES.values()) | {"FILE_INVALID", "GLTF_DATA_INVALID"}


# ---- GLB / glTF files ----------------------------------------------------------------------

def read_glb(path):
    b = open(path, "rb").read()
    assert b[:4] == b"glTF", path
    jlen = struct.unpack_from("<I", b, 12)[0]
    j = json.loads(b[20:20 + jlen])
    rest = b[20 + jlen:]
    bin_ = b""
    if len(rest) >= 8:
        blen = struct.unpack_from("<I", rest, 0)[0]
        bin_ = rest[8:8 + blen]
    return j, bytearray(bin_)


def glb_bytes(j, bin_):
    js = json.dumps(j, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    bin_ = bytes(bin_) + b"\0" * (-len(bin_) % 4)
    out = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + (8 + len(bin_) if bin_ else 0))
    out += struct.pack("<II", len(js), 0x4E4F534A) + js
    if bin_:
        out += struct.pack("<II", len(bin_), 0x004E4942) + bin_
    return out


def gltf_bytes(j, bin_):
    """A .gltf with its buffer embedded as a data URI (one file per case)."""
    j = copy.deepcopy(j)
    j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(bytes(bin_)).decode()
    return (json.dumps(j, separators=(",", ":")) + "\n").encode()


# ---- Edits ---------------------------------------------------------------------------------

def ext(j, mesh=0):
    return j["meshes"][mesh]["extensions"][EXT]


def view_data(j, bin_, v):
    bv = j["bufferViews"][v]
    o = bv.get("byteOffset", 0)
    return bytes(bin_[o:o + bv["byteLength"]])


def set_view_data(j, bin_, v, data):
    """Points buffer view v at a copy of `data` appended to the buffer."""
    while len(bin_) % 4:
        bin_.append(0)
    j["bufferViews"][v]["byteOffset"] = len(bin_)
    j["bufferViews"][v]["byteLength"] = len(data)
    bin_ += data
    j["buffers"][0]["byteLength"] = len(bin_)


def recrc(section):
    """A section's bytes with its CRC-32 (A.2.2) recomputed over everything before it."""
    body = bytes(section[:-4])
    return body + struct.pack("<I", zlib.crc32(body) & 0xFFFFFFFF)


def section_view(j, name, mesh=0):
    s = ext(j, mesh)["sections"]
    return s["levels"][-int(name[5:])] if name.startswith("level") else s[name]


def edit_section(j, bin_, name, fn, fix_crc=True):
    v = section_view(j, name)
    data = bytearray(view_data(j, bin_, v))
    data = bytearray(fn(data))
    set_view_data(j, bin_, v, recrc(data) if fix_crc else bytes(data))


def accessor_floats(j, bin_, a):
    acc = j["accessors"][a]
    bv = j["bufferViews"][acc["bufferView"]]
    o = bv.get("byteOffset", 0) + acc.get("byteOffset", 0)
    n = acc["count"] * {"SCALAR": 1, "VEC3": 3}[acc["type"]]
    return o, list(struct.unpack_from("<%df" % n, bin_, o))


# ---- Small generated inputs ----------------------------------------------------------------

class Builder:
    """A minimal glTF writer for morph-target inputs."""

    def __init__(self):
        self.j = {"asset": {"version": "2.0", "generator": "make_corpus.py"}, "buffers": [],
                  "bufferViews": [], "accessors": [], "meshes": [], "nodes": [], "animations": [],
                  "scenes": [{"nodes": []}], "scene": 0}
        self.bin = bytearray()

    def accessor(self, values, ctype, type_, target=None, minmax=False):
        fmt = {5126: "f", 5123: "H"}[ctype]
        while len(self.bin) % 4:
            self.bin.append(0)
        off = len(self.bin)
        self.bin += struct.pack("<%d%s" % (len(values), fmt), *values)
        bv = {"buffer": 0, "byteOffset": off, "byteLength": len(self.bin) - off}
        if target:
            bv["target"] = target
        self.j["bufferViews"].append(bv)
        nc = {"SCALAR": 1, "VEC3": 3}[type_]
        acc = {"bufferView": len(self.j["bufferViews"]) - 1, "componentType": ctype,
               "count": len(values) // nc, "type": type_}
        if minmax:
            acc["min"] = [min(values[i::nc]) for i in range(nc)]
            acc["max"] = [max(values[i::nc]) for i in range(nc)]
        self.j["accessors"].append(acc)
        return len(self.j["accessors"]) - 1

    def f32(self, xs):
        return [struct.unpack("<f", struct.pack("<f", x))[0] for x in xs]

    def primitive(self, positions, targets, indices=None):
        p = {"attributes": {"POSITION": self.accessor(self.f32(positions), 5126, "VEC3", 34962, True)},
             "targets": [{"POSITION": self.accessor(self.f32(t), 5126, "VEC3", 34962, True)} for t in targets],
             "mode": 4}
        if indices is not None:
            p["indices"] = self.accessor(indices, 5123, "SCALAR", 34963)
        return p

    def mesh(self, name, primitives, ntargets):
        self.j["meshes"].append({"name": name, "primitives": primitives, "weights": [0.0] * ntargets})
        self.j["nodes"].append({"name": name, "mesh": len(self.j["meshes"]) - 1})
        self.j["scenes"][0]["nodes"].append(len(self.j["nodes"]) - 1)
        return len(self.j["nodes"]) - 1

    def animation(self, name, channels):
        """channels: list of (node, times, weights per key (list), interpolation)."""
        a = {"name": name, "samplers": [], "channels": []}
        for node, times, weights, interp in channels:
            flat = [w for key in weights for w in key]
            a["samplers"].append({"input": self.accessor(self.f32(times), 5126, "SCALAR", minmax=True),
                                  "output": self.accessor(self.f32(flat), 5126, "SCALAR"),
                                  "interpolation": interp})
            a["channels"].append({"sampler": len(a["samplers"]) - 1, "target": {"node": node, "path": "weights"}})
        self.j["animations"].append(a)

    def write(self, path):
        self.j["buffers"] = [{"byteLength": len(self.bin)}]
        open(path, "wb").write(glb_bytes(self.j, self.bin))


def split_cube():
    """A cube with split faces (24 vertices, 4 per face: seams), as two primitives of three
    faces each, and two morph targets that are functions of the position (so the split
    vertices have equal trajectories and the encoder welds them, across primitives too)."""
    faces = [((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0)),
             ((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1))]
    prims = []
    for half in (faces[:3], faces[3:]):
        pos, idx = [], []
        for n, u, v in half:
            base = len(pos) // 3
            for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                pos += [0.5 * (n[i] + su * u[i] + sv * v[i]) for i in range(3)]
            idx += [base, base + 1, base + 2, base, base + 2, base + 3]
        t0 = [0.4 * pos[i] if i % 3 == 0 else 0.0 for i in range(len(pos))]
        t1 = [0.3 * pos[i - 1] * pos[i + 1] if i % 3 == 1 else 0.0 for i in range(len(pos))]
        prims.append((pos, [t0, t1], idx))
    return prims


def grid_soup():
    """A 3 x 3 vertex grid as 8 triangles without indices (24 glTF vertices, 9 distinct)."""
    pts = [(x * 0.5, y * 0.5, 0.0) for y in range(3) for x in range(3)]
    tris = []
    for y in range(2):
        for x in range(2):
            a, b, c, d = y * 3 + x, y * 3 + x + 1, y * 3 + x + 4, y * 3 + x + 3
            tris += [a, b, c, a, c, d]
    pos = [c for t in tris for c in pts[t]]
    t0 = [0.2 * (pos[i - 2] ** 2) if i % 3 == 2 else 0.0 for i in range(len(pos))]
    t1 = [0.1 * pos[i - 1] if i % 3 == 2 else 0.0 for i in range(len(pos))]
    return pos, [t0, t1]


def patches_input(path):
    """One mesh of two primitives, two disjoint indexed 3 x 3 grids (no shared position, so
    no welding: the concatenation map of section 4 with o_1 = 9)."""
    b = Builder()
    prims = []
    for dx in (0.0, 2.0):
        pos = [c for y in range(3) for x in range(3) for c in (dx + x * 0.5, y * 0.5, 0.0)]
        idx = []
        for y in range(2):
            for x in range(2):
                a, bb, cc, d = y * 3 + x, y * 3 + x + 1, y * 3 + x + 4, y * 3 + x + 3
                idx += [a, bb, cc, a, cc, d]
        t0 = [0.3 * pos[i - 2] * pos[i - 1] if i % 3 == 2 else 0.0 for i in range(len(pos))]
        t1 = [0.2 * pos[i - 2] if i % 3 == 1 else 0.0 for i in range(len(pos))]
        prims.append(b.primitive(pos, [t0, t1], idx))
    node = b.mesh("patches", prims, 2)
    b.animation("wave", [(node, [0, 0.5, 1.0, 1.5], [[0, 0], [1, 0], [1, 1], [0, 0.5]], "LINEAR")])
    b.write(path)


def multi_input(path):
    b = Builder()
    prims = [b.primitive(pos, tg, idx) for pos, tg, idx in split_cube()]
    cube = b.mesh("cube", prims, 2)
    pos, tg = grid_soup()
    grid = b.mesh("grid", [b.primitive(pos, tg)], 2)
    b.animation("walk", [
        (cube, [0, 0.25, 0.5, 0.75, 1.0], [[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.2]], "LINEAR"),
        (grid, [0, 0.5, 1.0, 1.5], [[0, 0], [1, 0.5], [0.2, 1], [0, 0]], "LINEAR")])
    b.animation("jump", [(cube, [0, 0.5, 1.0], [[0, 0], [0.7, 0.7], [0.1, 0.3]], "STEP")])
    b.write(path)


def grid_frames(path, nx, ny, frames):
    """A folder of OFF frames: an nx x ny vertex grid (two triangles per cell) under a
    travelling wave. 255 x 257 = 65535 and 256 x 256 = 65536 vertices sit on both sides of
    the UNSIGNED_SHORT bound of R24 (core glTF forbids index 65535)."""
    os.makedirs(path, exist_ok=True)
    tris = []
    for y in range(ny - 1):
        for x in range(nx - 1):
            a = y * nx + x
            tris += [(a, a + 1, a + nx + 1), (a, a + nx + 1, a + nx)]
    for f in range(frames):
        t = f / (frames - 1)
        lines = ["OFF", "%d %d 0" % (nx * ny, len(tris))]
        for y in range(ny):
            for x in range(nx):
                u, v = x / (nx - 1), y / (ny - 1)
                lines.append("%.6f %.6f %.6f" % (u, v, 0.05 * math.sin(2 * math.pi * (u + t)) * math.cos(math.pi * v)))
        lines += ["3 %d %d %d" % tri for tri in tris]
        open(os.path.join(path, "f%02d.off" % f), "w").write("\n".join(lines) + "\n")
    return path


# ---- The corpus ----------------------------------------------------------------------------

class Corpus:
    def __init__(self, args, tmp):
        self.args = args
        self.tmp = tmp
        self.out = args.out
        self.cases = []
        self.bases = {}
        self.failures = []

    def run(self, *cmd):
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def validate(self, path, khronos=True):
        cmd = [self.args.validate, path, "--json"] + ([] if khronos else ["--no-khronos"])
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        return json.loads(p.stdout)

    def base(self, name, make):
        """A packed file in tmp, made once: returns (json, bin)."""
        if name not in self.bases:
            path = os.path.join(self.tmp, name + ".glb")
            make(path)
            self.bases[name] = read_glb(path)
        j, bin_ = self.bases[name]
        return copy.deepcopy(j), bytearray(bin_)

    def sample(self, shape, frames, res):
        path = os.path.join(self.tmp, "%s-%d-%d.glb" % (shape, frames, res))
        if not os.path.exists(path):
            self.run(self.args.morphpack, "sample", "--shape", shape, "--frames", str(frames),
                     "--resolution", str(res), "-o", path)
        return path

    def pack(self, src, *opts):
        return lambda out: self.run(self.args.morphpack, "pack", src, "--quiet", *opts, "-o", out)

    def add(self, area, name, data, rule, code=None, ext=".glb", note="", also=()):
        """Writes one case; code None: a valid case (passes every rule). `also`: other codes
        the edit necessarily breaks too (said in the note)."""
        rel = "%s/%s%s" % (area, name, ext)
        path = os.path.join(self.out, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        open(path, "wb").write(data)
        report = self.validate(path)
        report_path = os.path.join(self.out, area, name + ".report.json")
        open(report_path, "w").write(json.dumps(report, indent=2) + "\n")
        own_errors = sorted({m["code"] for m in report["issues"]["messages"]
                             if m["severity"] == 0 and m["code"] in OWN_CODES})
        if code is None and report["issues"]["numErrors"] != 0:
            self.failures.append("%s: a valid case has errors: %s" % (rel, own_errors))
        if code is not None and own_errors != sorted({code, *also}):
            self.failures.append("%s: expected only %s, got %s" % (rel, sorted({code, *also}), own_errors))
        self.cases.append({"file": rel, "report": "%s/%s.report.json" % (area, name),
                           "valid": code is None, "rule": rule, "code": code, "also": list(also), "note": note,
                           "bytes": len(data)})

    def search(self, area, name, j, bin_, section, start, want, rule, note):
        """Alters one byte of a section payload (CRC recomputed) at the first offset from
        `start` where the decoder reports `want` (an MPK_ERROR_* name) under STREAM_INVALID
        and nothing else; makes the case from it."""
        v = section_view(j, section)
        orig = view_data(j, bin_, v)
        for off in range(start, len(orig) - 4):
            for delta in (0x01, 0x02, 0x04, 0x08, 0x10, 0x20, 0x40, 0x80):
                jj, bb = copy.deepcopy(j), bytearray(bin_)
                data = bytearray(orig)
                data[off] ^= delta
                set_view_data(jj, bb, v, recrc(data))
                probe = os.path.join(self.tmp, "probe.glb")
                open(probe, "wb").write(glb_bytes(jj, bb))
                r = self.validate(probe, khronos=False)
                errs = [m for m in r["issues"]["messages"] if m["severity"] == 0]
                if len(errs) == 1 and errs[0]["code"] == "STREAM_INVALID" and want in errs[0]["message"]:
                    self.add(area, name, glb_bytes(jj, bb), rule, "STREAM_INVALID",
                             note="%s (byte %d of the section ^ 0x%02x, CRC recomputed)" % (note, off, delta))
                    return
        self.failures.append("%s/%s: no single-byte change of %s gives %s" % (area, name, section, want))


def build(c):
    m = c.args.morphpack
    blob = c.sample("blob", 6, 4)
    blob3 = c.sample("blob", 5, 3)
    multi = os.path.join(c.tmp, "multi-input.glb")
    multi_input(multi)

    # --- valid -------------------------------------------------------------------------------
    for levels in range(0, 5):
        j, b = c.base("blob-L%d" % levels, c.pack(blob, "--required", "--keep-vertex-order", "--levels", str(levels)))
        c.add("valid", "blob-required-levels-%d" % levels, glb_bytes(j, b), "all",
              note="morphpack sample --frames 6 --resolution 4; pack --required --keep-vertex-order --levels %d"
                   " (plain indices)" % levels)
    j, b = c.base("fallback", c.pack(blob3, "--fallback", "--levels", "1", "--basis", "2", "--step", "0"))
    c.add("valid", "blob-fallback-levels-1", glb_bytes(j, b), "all",
          note="fallback form: every decoded accessor has data (R2, R23)")
    for shape, levels in (("sheet", 2), ("components", 1), ("nonmanifold", 2)):
        src = c.sample(shape, 5, 4)
        j, b = c.base(shape, c.pack(src, "--required", "--keep-vertex-order", "--levels", str(levels)))
        c.add("valid", "%s-required-levels-%d" % (shape, levels), glb_bytes(j, b), "all",
              note="morphpack sample --shape %s" % shape)
    j, b = c.base("multi-required", c.pack(multi, "--required", "--keep-vertex-order"))
    c.add("valid", "multi-required", glb_bytes(j, b), "all",
          note="2 meshes, 3 primitives (one without indices), 3 clips (one STEP), welded seams (vertexMap)")
    c.add("valid", "multi-required-text", gltf_bytes(j, b), "all", ext=".gltf",
          note="the same as .gltf with an embedded data URI buffer")
    patches = os.path.join(c.tmp, "patches-input.glb")
    patches_input(patches)
    j, b = c.base("patches", c.pack(patches, "--required", "--keep-vertex-order"))
    c.add("valid", "two-primitives-concatenation-map", glb_bytes(j, b), "all",
          note="two primitives without vertexMap: codec vertices 0..8 and 9..17 (R12)")
    j, b = c.base("multi-fallback", c.pack(multi, "--fallback", "--basis", "1", "--step", "0"))
    c.add("valid", "multi-fallback", glb_bytes(j, b), "all", note="the multi input, fallback form, K = 1")
    j, b = c.base("blob-L2", None)
    for n in j["nodes"]:
        if "mesh" in n:
            n["weights"] = list(j["meshes"][n["mesh"]]["weights"])
    c.add("valid", "blob-node-weights", glb_bytes(j, b), "all", note="node.weights present, the rest weights (R20)")
    j, b = c.base("blob-L2", None)
    j["animations"][0]["samplers"][0]["interpolation"] = "STEP"
    c.add("valid", "blob-step-sampler", glb_bytes(j, b), "all", note="a STEP clip sampler (R15)")

    # With sections.connectivity: pack --required without --keep-vertex-order (spec section 4).
    for name, src, levels in (("blob", blob, 2), ("sheet", c.sample("sheet", 5, 4), 1),
                              ("components", c.sample("components", 5, 4), 0)):
        j, b = c.base("%s-C%d" % (name, levels), c.pack(src, "--required", "--levels", str(levels)))
        assert "connectivity" in ext(j)["sections"], name
        c.add("valid", "%s-required-connectivity-levels-%d" % (name, levels), glb_bytes(j, b), "all",
              note="pack --required --levels %d: the triangles in a CONNECTIVITY section (R24, R25)" % levels)
    j, b = c.base("blob-C2", None)
    c.add("valid", "blob-required-connectivity-text", gltf_bytes(j, b), "all", ext=".gltf",
          note="the same as .gltf with an embedded data URI buffer")
    # The R24 boundary: V = 65535 is the largest vertexCount whose CONNECTIVITY indices may be
    # UNSIGNED_SHORT (the largest index 65534), V = 65536 needs UNSIGNED_INT.
    for nx, ny in ((255, 257), (256, 256)):
        V = nx * ny
        src = grid_frames(os.path.join(c.tmp, "grid-%d" % V), nx, ny, 3)
        j, b = c.base("grid-%d" % V, c.pack(src, "--levels", "0"))
        want = 5123 if V <= 65535 else 5125
        got = j["accessors"][j["meshes"][0]["primitives"][0]["indices"]]["componentType"]
        assert got == want, (V, got)
        c.add("valid", "grid-%d-required-connectivity" % V, glb_bytes(j, b), "all",
              note="%d x %d OFF grid, 3 frames, pack --levels 0: V = %d with %s indices (R24 boundary)"
                   % (nx, ny, V, "UNSIGNED_SHORT" if want == 5123 else "UNSIGNED_INT"))
    # Bitstream 1.2: static-table coding (pack --fast-decode, spec A.16), with and without levels.
    for name, src, levels in (("blob", blob, 2), ("components", c.sample("components", 5, 4), 0)):
        j, b = c.base("%s-S%d" % (name, levels), c.pack(src, "--required", "--fast-decode", "--levels", str(levels)))
        c.add("valid", "%s-required-fast-decode-levels-%d" % (name, levels), glb_bytes(j, b), "all",
              note="pack --required --fast-decode --levels %d: bitstream 1.2, static-table coding (A.16)" % levels)

    # Files of the earlier form (extension version 1, spec section 14): still valid, with a warning.
    j, b = c.base("blob-legacy", c.pack(blob, "--required", "--keep-vertex-order", "--levels", "2", "--legacy-form"))
    c.add("valid", "blob-earlier-form-required", glb_bytes(j, b), "all",
          note="pack --legacy-form: no decodedForm or streamFeatures, integer targets (warning DECODED_FORM_LEGACY)")
    j, b = c.base("blob-legacy-fb", c.pack(blob3, "--fallback", "--levels", "1", "--basis", "2", "--step", "0", "--legacy-form"))
    c.add("valid", "blob-earlier-form-fallback", glb_bytes(j, b), "all",
          note="the earlier form with fallback data (integer targets, zero rest weights)")

    R = lambda: c.base("blob-L2", None)       # required, 2 levels
    F = lambda: c.base("fallback", None)      # fallback, 1 level
    M = lambda: c.base("multi-required", None)

    # --- extension (R1 .. R3) ----------------------------------------------------------------
    j, b = F(); j["extensionsUsed"].remove(EXT)
    if not j["extensionsUsed"]:
        del j["extensionsUsed"]
    c.add("extension", "not-in-extensions-used", glb_bytes(j, b), "R1", "EXT_NOT_DECLARED")
    j, b = R(); del j["extensionsRequired"]
    c.add("extension", "required-without-fallback", glb_bytes(j, b), "R2", "EXT_REQUIRED_WITHOUT_FALLBACK")
    j, b = R(); del ext(j)["vertexCount"]
    c.add("extension", "vertex-count-missing", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID")
    j, b = R(); ext(j)["levelCount"] = "2"
    c.add("extension", "level-count-string", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID")
    j, b = R(); ext(j)["quantizationStep"] = 0
    c.add("extension", "step-zero", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID")
    j, b = R(); ext(j)["clips"] = []
    c.add("extension", "clips-empty", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID")
    j, b = R(); ext(j)["kgError"] = -1
    c.add("extension", "kg-error-negative", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID")
    j, b = R(); del ext(j)["decodedForm"]
    c.add("extension", "stream-features-without-decoded-form", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID",
          note="decodedForm and streamFeatures go together")
    j, b = R(); ext(j)["decodedForm"]["basisExponent"][1] = -127
    c.add("extension", "basis-exponent-out-of-range", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID")
    j, b = R(); del ext(j)["streamFeatures"]
    c.add("extension", "decoded-form-without-stream-features", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID",
          note="decodedForm and streamFeatures go together (spec 3.1)")
    j, b = R(); ext(j)["decodedForm"]["baseOffset"][0] = 1e39
    c.add("extension", "base-offset-overflows-float32", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID",
          note="baseOffset 1e39 reads as a float32 infinity (spec 3.5)")
    j, b = R(); ext(j)["decodedForm"]["meanScale"][2] = 1e-50
    c.add("extension", "mean-scale-rounds-to-zero", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID",
          note="meanScale 1e-50 passes the schema (> 0) but reads as float32 0 (spec 3.5)")
    j, b = R(); del ext(j)["primitives"][0]["animatedMin"]
    c.add("extension", "animated-max-without-min", glb_bytes(j, b), "R3", "EXT_PROPERTY_INVALID",
          note="animatedMin and animatedMax go together (spec 3.3)")
    # R31: extensionsUsed names the extension, no mesh has its object (spec section 7).
    j, b = c.base("blob-unpacked", lambda out: c.run(m, "unpack", os.path.join(c.tmp, "blob-L2.glb"), "-o", out))
    j["extensionsUsed"] = j.get("extensionsUsed", []) + [EXT]
    c.add("extension", "extensions-used-without-object", glb_bytes(j, b), "R31", "EXT_UNUSED",
          note="morphpack unpack output (plain glTF) with the extension added to extensionsUsed")
    j, b = c.base("blob-unpacked", None)
    j["extensionsUsed"] = j.get("extensionsUsed", []) + [EXT]
    j["buffers"][0]["extensions"] = {EXT: {"fallbackByteOffset": 0}}
    c.add("extension", "extensions-used-with-only-a-fallback-marker", glb_bytes(j, b), "R31", "EXT_UNUSED",
          note="the same with a buffer's fallback marker: a marker alone does not count as use")
    j, b = R(); ext(j)["streamFeatures"] = ["staticTables"]
    c.add("extension", "stream-features-claims-static-tables", glb_bytes(j, b), "R27", "STREAM_FEATURES_MISMATCH",
          note="a bitstream 1.0 stream listed as needing static tables")
    j, b = c.base("blob-C2", None); ext(j)["streamFeatures"] = []
    c.add("extension", "stream-features-lacks-connectivity", glb_bytes(j, b), "R27", "STREAM_FEATURES_MISMATCH",
          note="a stream with a CONNECTIVITY section whose streamFeatures is empty")
    j, b = c.base("blob-S2", None); ext(j)["streamFeatures"] = ["staticTables", "levelsOfDetail"]
    c.add("extension", "stream-features-unknown", glb_bytes(j, b), "R27", "STREAM_FEATURES_MISMATCH",
          note="a feature name this version does not define (a later version's)")

    # --- sections (R4 .. R6) -----------------------------------------------------------------
    j, b = R(); ext(j)["sections"]["basis"] = len(j["bufferViews"]) + 3
    c.add("sections", "view-index-out-of-range", glb_bytes(j, b), "R4", "SECTION_VIEW_INVALID")
    j, b = R(); j["bufferViews"][ext(j)["sections"]["header"]]["target"] = 34962
    c.add("sections", "view-with-target", glb_bytes(j, b), "R4", "SECTION_VIEW_INVALID")
    j, b = R(); j["bufferViews"][ext(j)["sections"]["coarse"]]["byteLength"] += 4096
    c.add("sections", "view-past-buffer-end", glb_bytes(j, b), "R4", "SECTION_VIEW_INVALID",
          note="an out-of-range byte range")
    j, b = R()
    j["accessors"].append({"bufferView": ext(j)["sections"]["header"], "componentType": 5121,
                           "count": 4, "type": "SCALAR"})
    c.add("sections", "view-used-by-accessor", glb_bytes(j, b), "R5", "SECTION_VIEW_SHARED")
    j, b = R(); lv = ext(j)["sections"]["levels"]; lv[1] = lv[0]
    c.add("sections", "view-named-twice", glb_bytes(j, b), "R5", "SECTION_VIEW_SHARED")
    j, b = R(); ext(j)["sections"]["levels"].pop()
    c.add("sections", "levels-missing-one", glb_bytes(j, b), "R6", "SECTION_COUNT_MISMATCH")

    # --- header (R7, R8) ---------------------------------------------------------------------
    j, b = R(); ext(j)["vertexCount"] += 1
    c.add("header", "vertex-count-mismatch", glb_bytes(j, b), "R7", "HEADER_MISMATCH",
          note="a header / JSON count mismatch")
    j, b = R(); ext(j)["levelCount"] = 1; ext(j)["sections"]["levels"].pop()
    c.add("header", "level-count-mismatch", glb_bytes(j, b), "R7", "HEADER_MISMATCH",
          note="JSON says 1 level (with 1 view), the HEADER 2")
    j, b = R(); ext(j)["quantizationStep"] *= 1.01
    c.add("header", "step-mismatch", glb_bytes(j, b), "R8", "STEP_MISMATCH")

    # --- primitives (R9 .. R14) --------------------------------------------------------------
    j, b = R(); ext(j)["primitives"].append({})
    c.add("primitives", "entry-count-mismatch", glb_bytes(j, b), "R9", "PRIMITIVE_COUNT_MISMATCH")
    j, b = R(); j["meshes"][0]["primitives"][0]["mode"] = 5
    c.add("primitives", "mode-triangle-strip", glb_bytes(j, b), "R10", "PRIMITIVE_MODE_NOT_TRIANGLES")
    j, b = R(); j["accessors"][j["meshes"][0]["primitives"][0]["indices"]]["count"] -= 1
    c.add("primitives", "index-count-not-multiple-of-3", glb_bytes(j, b), "R10", "PRIMITIVE_MODE_NOT_TRIANGLES")
    j, b = M(); p = ext(j)["primitives"]; vm = next(x for x in p if "vertexMap" in x)
    vm["vertexMap"] = j["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
    c.add("primitives", "vertex-map-not-scalar", glb_bytes(j, b), "R11", "VERTEX_MAP_INVALID")
    j, b = M(); vm = next(x for x in ext(j)["primitives"] if "vertexMap" in x)
    vm["vertexMap"] = len(j["accessors"]) + 1
    c.add("primitives", "vertex-map-index-out-of-range", glb_bytes(j, b), "R11", "VERTEX_MAP_INVALID")
    j, b = M(); vm = next(x for x in ext(j)["primitives"] if "vertexMap" in x)["vertexMap"]
    acc = j["accessors"][vm]; bv = j["bufferViews"][acc["bufferView"]]
    o = bv.get("byteOffset", 0) + acc.get("byteOffset", 0)
    size = {5121: 1, 5123: 2, 5125: 4}[acc["componentType"]]
    b[o:o + size] = (ext(j)["vertexCount"]).to_bytes(size, "little")
    c.add("primitives", "vertex-map-value-out-of-range", glb_bytes(j, b), "R12", "VERTEX_MAP_OUT_OF_RANGE",
          note="vertex map element 0 = vertexCount")
    j, b = M(); vm = next(x for x in ext(j)["primitives"] if "vertexMap" in x)["vertexMap"]
    j["accessors"][vm].pop("bufferView"); j["accessors"][vm].pop("byteOffset", None)
    c.add("primitives", "vertex-map-without-buffer-view", glb_bytes(j, b), "R11", "VERTEX_MAP_INVALID",
          note="a vertexMap accessor without bufferView (core glTF reads it as zeros; spec 3.3)")
    j, b = c.base("patches", None); p1 = j["meshes"][0]["primitives"][1]
    for a in [p1["attributes"]["POSITION"]] + [t["POSITION"] for t in p1["targets"]]:
        j["accessors"][a]["count"] += 1
    c.add("primitives", "concatenation-map-past-vertex-count", glb_bytes(j, b), "R12", "VERTEX_MAP_OUT_OF_RANGE",
          note="primitive 1 has one POSITION (and target) element more: o_1 + N_1 = vertexCount + 1")
    j, b = R(); j["accessors"][j["meshes"][0]["primitives"][0]["indices"]]["count"] -= 3
    c.add("primitives", "triangle-count-mismatch", glb_bytes(j, b), "R13", "TRIANGLE_COUNT_MISMATCH")
    j, b = R(); j["meshes"][0]["primitives"][0]["targets"].pop()
    c.add("primitives", "target-missing", glb_bytes(j, b), "R14", "TARGET_LAYOUT_INVALID")
    j, b = R(); t = j["meshes"][0]["primitives"][0]["targets"]; t[1]["NORMAL"] = t[1]["POSITION"]
    c.add("primitives", "target-with-normal", glb_bytes(j, b), "R14", "TARGET_LAYOUT_INVALID")
    j, b = R()
    j["meshes"][0]["primitives"][0]["extensions"] = {
        "KHR_draco_mesh_compression": {"bufferView": 0, "attributes": {"POSITION": 0}}}
    j.setdefault("extensionsUsed", []).append("KHR_draco_mesh_compression")
    c.add("primitives", "draco-on-a-compressed-primitive", glb_bytes(j, b), "R14", "TARGET_LAYOUT_INVALID",
          note="spec section 12: Draco would supply POSITION in its own vertex order, without targets")

    # --- clips (R15 .. R20) ------------------------------------------------------------------
    j, b = R(); ext(j)["clips"][0]["sampler"] = 3
    c.add("clips", "sampler-missing", glb_bytes(j, b), "R15", "CLIP_SAMPLER_INVALID",
          also=["WEIGHTS_CHANNEL_UNLISTED"], note="the real sampler's channel is then unlisted (R19)")
    j, b = R(); j["accessors"][j["animations"][0]["samplers"][0]["input"]]["count"] -= 1
    c.add("clips", "input-count-wrong", glb_bytes(j, b), "R15", "CLIP_SAMPLER_INVALID")
    j, b = R(); j["animations"][0]["samplers"][0]["interpolation"] = "CUBICSPLINE"
    c.add("clips", "interpolation-cubicspline", glb_bytes(j, b), "R15", "CLIP_SAMPLER_INVALID")
    j, b = R(); j["animations"][0]["channels"][0]["target"]["path"] = "translation"
    c.add("clips", "channel-path-not-weights", glb_bytes(j, b), "R15", "CLIP_SAMPLER_INVALID")
    j, b = R(); s = j["animations"][0]["samplers"][0]; s["output"] = s["input"]
    c.add("clips", "output-count-wrong", glb_bytes(j, b), "R16", "CLIP_OUTPUT_INVALID")
    j, b = R(); ext(j)["clips"][0]["firstFrame"] = 1
    c.add("clips", "range-past-frame-count", glb_bytes(j, b), "R17", "CLIP_RANGE_INVALID")
    j, b = R(); ext(j)["clips"][0]["frameCount"] = 0
    c.add("clips", "frame-count-zero", glb_bytes(j, b), "R17", "CLIP_RANGE_INVALID",
          also=["CLIP_SAMPLER_INVALID", "CLIP_OUTPUT_INVALID"],
          note="the sampler's input and output counts then disagree with frameCount 0 (R15, R16)")
    j, b = R(); ext(j)["clips"].append(dict(ext(j)["clips"][0]))
    c.add("clips", "clip-listed-twice", glb_bytes(j, b), "R18", "CLIP_DUPLICATE")
    j, b = M()
    c1 = ext(j, 1)["clips"][0]
    ext(j, 0)["clips"].append(dict(c1))
    c.add("clips", "clip-listed-by-two-meshes", glb_bytes(j, b), "R18", "CLIP_DUPLICATE",
          also=["CLIP_SAMPLER_INVALID", "CLIP_OUTPUT_INVALID"],
          note="mesh 0 also lists mesh 1's clip, whose channel targets mesh 1 and whose output has mesh 1's 3K + 3 (R15, R16)")
    j, b = R(); a = j["animations"][0]; a["samplers"].append(dict(a["samplers"][0]))
    ext(j)["clips"].append(dict(ext(j)["clips"][0], sampler=len(a["samplers"]) - 1))
    c.add("clips", "output-shared-by-two-clips", glb_bytes(j, b), "R30", "DECODED_ACCESSOR_SHARED",
          note="a second clip whose sampler (another one, so not R18) has the first clip's output accessor")
    j, b = R(); a = copy.deepcopy(j["animations"][0]); a["name"] = "unlisted"
    j["animations"].append(a)
    # The copied sampler gets an output accessor of its own: sharing the clip's is R30.
    j["accessors"].append(dict(j["accessors"][a["samplers"][0]["output"]])); a["samplers"][0]["output"] = len(j["accessors"]) - 1
    c.add("clips", "weights-channel-unlisted", glb_bytes(j, b), "R19", "WEIGHTS_CHANNEL_UNLISTED")
    j, b = R(); a = j["animations"][0]
    a["samplers"].append(dict(a["samplers"][0]))
    j["accessors"].append(dict(j["accessors"][a["samplers"][-1]["output"]])); a["samplers"][-1]["output"] = len(j["accessors"]) - 1
    a["channels"].append({"sampler": len(a["samplers"]) - 1, "target": {
        "path": "pointer", "extensions": {"KHR_animation_pointer": {"pointer": "/meshes/0/weights"}}}})
    j.setdefault("extensionsUsed", []).append("KHR_animation_pointer")
    c.add("clips", "animation-pointer-at-mesh-weights", glb_bytes(j, b), "R19", "WEIGHTS_CHANNEL_UNLISTED",
          note="spec section 12: only the clips drive the weights of a compressed mesh")
    j, b = R(); j["meshes"][0]["weights"][0] = 1
    c.add("clips", "mesh-weights-not-zero", glb_bytes(j, b), "R20", "DEFAULT_WEIGHTS_INVALID")
    j, b = R(); j["nodes"][0]["weights"] = [0, 0, 0]
    c.add("clips", "node-weights-count", glb_bytes(j, b), "R20", "DEFAULT_WEIGHTS_INVALID")

    # --- data (R22, R23) ---------------------------------------------------------------------
    j, b = R(); j["accessors"][j["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]["max"][0] += 0.25
    c.add("data", "base-max-wrong", glb_bytes(j, b), "R22", "MIN_MAX_MISMATCH")
    j, b = R(); j["accessors"][j["meshes"][0]["primitives"][0]["targets"][0]["POSITION"]]["min"][0] -= 1
    c.add("data", "target-min-wrong", glb_bytes(j, b), "R22", "MIN_MAX_MISMATCH")
    j, b = R(); del j["accessors"][j["meshes"][0]["primitives"][0]["targets"][3]["POSITION"]]["min"]
    c.add("data", "target-min-missing", glb_bytes(j, b), "R22", "MIN_MAX_MISMATCH")
    # Fallback data: change a value that is not an extreme, so that min/max stay right.
    j, b = F()
    for tgt in j["meshes"][0]["primitives"][0]["targets"]:
        o, vals = accessor_floats(j, b, tgt["POSITION"])
        axis = next((a for a in range(3) if max(vals[a::3]) > min(vals[a::3])), None)
        if axis is None:
            continue
        xs = vals[axis::3]
        i = next((k for k in range(len(xs)) if min(xs) < xs[k] < max(xs)), None)
        if i is not None:
            break
    struct.pack_into("<f", b, o + 12 * i + 4 * axis, (xs[i] + min(xs)) / 2 if xs[i] - min(xs) != 0.5 else xs[i] + 0.25)
    c.add("data", "fallback-target-value", glb_bytes(j, b), "R23", "FALLBACK_MISMATCH",
          note="one target value changed within the accessor's bounds (targets must be exact)")
    j, b = F(); pa = j["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
    o, vals = accessor_floats(j, b, pa)
    xs = vals[0::3]; i = next(k for k in range(len(xs)) if min(xs) < xs[k] < max(xs))
    struct.pack_into("<f", b, o + 12 * i, xs[i] + 1e-3)
    c.add("data", "fallback-base-position", glb_bytes(j, b), "R23", "FALLBACK_MISMATCH",
          note="one base coordinate off by 1e-3, above the tolerance of section 10")
    j, b = F(); out = j["animations"][0]["samplers"][0]["output"]
    o, vals = accessor_floats(j, b, out)
    struct.pack_into("<f", b, o + 4 * (len(vals) - 2), vals[-2] + 0.01)
    c.add("data", "fallback-weight", glb_bytes(j, b), "R23", "FALLBACK_MISMATCH")

    # R26: the decoded form is never sparse (a one-element substitution of the same value).
    j, b = F(); ta = j["meshes"][0]["primitives"][0]["targets"][0]["POSITION"]
    o, vals = accessor_floats(j, b, ta)
    while len(b) % 4:
        b.append(0)
    j["bufferViews"].append({"buffer": 0, "byteOffset": len(b), "byteLength": 2}); b += struct.pack("<H", 0) + b"\0\0"
    j["bufferViews"].append({"buffer": 0, "byteOffset": len(b), "byteLength": 12}); b += struct.pack("<3f", *vals[:3])
    j["buffers"][0]["byteLength"] = len(b)
    del j["buffers"][0]["extensions"]  # the sparse views sit after the fallback marker's offset (R28)
    n = len(j["bufferViews"])
    j["accessors"][ta]["sparse"] = {"count": 1, "indices": {"bufferView": n - 2, "componentType": 5123},
                                    "values": {"bufferView": n - 1}}
    c.add("data", "target-sparse", glb_bytes(j, b), "R26", "DECODED_ACCESSOR_SPARSE",
          note="target 0 of the fallback form with a sparse substitution of its own element 0 (marker removed)")
    # R30: an accessor of the decoded form used by another mesh too.
    j, b = F(); prim = j["meshes"][0]["primitives"][0]
    j["meshes"].append({"name": "sharing", "primitives": [{"attributes": {"POSITION": prim["attributes"]["POSITION"]},
                                                          "indices": prim["indices"]}]})
    j["nodes"].append({"mesh": len(j["meshes"]) - 1}); j["scenes"][0]["nodes"].append(len(j["nodes"]) - 1)
    c.add("data", "position-shared-with-another-mesh", glb_bytes(j, b), "R30", "DECODED_ACCESSOR_SHARED",
          note="fallback form; a second, uncompressed mesh uses the compressed primitive's base POSITION")
    # R28: the fallback marker.
    j, b = F(); j["buffers"][0]["extensions"][EXT]["fallbackByteOffset"] = 0
    c.add("data", "fallback-marker-before-sections", glb_bytes(j, b), "R28", "FALLBACK_BUFFER_INVALID",
          note="fallbackByteOffset 0: the sections would be skipped")
    j, b = F(); j["buffers"][0]["extensions"][EXT]["fallbackByteOffset"] = j["buffers"][0]["byteLength"] + 4
    c.add("data", "fallback-marker-past-buffer", glb_bytes(j, b), "R28", "FALLBACK_BUFFER_INVALID")
    # R29: mean and basis targets 1024 times smaller (min/max, weights and rest weights made
    # consistent), so that the derived box no longer contains the animation.
    j, b = R(); e = ext(j); K = e["basisCount"]; f32 = lambda x: struct.unpack("<f", struct.pack("<f", x))[0]
    prim = j["meshes"][0]["primitives"][0]
    for a in range(3):
        d = f32(e["decodedForm"]["meanScale"][a]) / 1024
        e["decodedForm"]["meanScale"][a] = d
        e["decodedForm"]["basisExponent"][a] -= 10
        j["meshes"][0]["weights"][3 * K + a] = f32(-f32(e["decodedForm"]["baseOffset"][a]) / d)
        acc = j["accessors"][prim["targets"][3 * K + a]["POSITION"]]
        acc["min"][a] = acc["max"][a] = d
        for k in range(K):
            acc = j["accessors"][prim["targets"][3 * k + a]["POSITION"]]
            acc["min"][a] /= 1024
            acc["max"][a] /= 1024
    c.add("data", "derived-bounds-too-small", glb_bytes(j, b), "R29", "DERIVED_BOUNDS_INVALID",
          note="meanScale / 1024 and basisExponent - 10, the accessors' min/max and mesh.weights to match")
    j, b = R(); ext(j)["primitives"][0]["animatedMax"][1] -= 0.01
    c.add("data", "animated-box-too-small", glb_bytes(j, b), "R29", "DERIVED_BOUNDS_INVALID",
          note="primitives[0].animatedMax[1] 0.01 below the decoded positions' bound")

    # --- stream (R21: Appendix A) ------------------------------------------------------------
    j, b = R(); edit_section(j, b, "coarse", lambda d: d[:-14] + d[-4:], fix_crc=False)
    c.add("stream", "coarse-truncated", glb_bytes(j, b), "R21", "STREAM_INVALID",
          note="the COARSE view 10 bytes short: A.2-6 (checksum)")
    j, b = R(); edit_section(j, b, "coarse", lambda d: d[:-14] + d[-4:])
    c.add("stream", "coarse-truncated-crc-fixed", glb_bytes(j, b), "R21", "STREAM_INVALID",
          note="the COARSE payload 10 bytes short, CRC recomputed: A.4-3 (read past the end)")
    j, b = R(); edit_section(j, b, "header", lambda d: d[:6] + bytes([2]) + d[7:])
    c.add("stream", "future-version", glb_bytes(j, b), "R21", "STREAM_INVALID",
          note="versionMajor 2, CRC recomputed: A.3-4")
    j, b = R(); edit_section(j, b, "header", lambda d: d[:2] + b"MPX" + d[5:])
    c.add("stream", "header-magic", glb_bytes(j, b), "R21", "STREAM_INVALID", note="A.3-2")
    j, b = R(); edit_section(j, b, "level1", lambda d: d[:-4] + b"\0\0\0" + d[-4:])
    c.add("stream", "level-trailing-bytes", glb_bytes(j, b), "R21", "STREAM_INVALID",
          note="3 bytes after LEVEL 1's last symbol, CRC recomputed: A.4-4")
    j, b = R(); edit_section(j, b, "basis", lambda d: d[:8] + bytes([d[8] ^ 0x20]) + d[9:], fix_crc=False)
    c.add("stream", "checksum-mismatch", glb_bytes(j, b), "R21", "STREAM_INVALID", note="A.2-6")
    j, b = R(); s = ext(j)["sections"]; s["basis"], s["grouping"] = s["grouping"], s["basis"]
    c.add("stream", "sections-swapped", glb_bytes(j, b), "R21", "STREAM_INVALID",
          note="GROUPING where BASIS is expected: A.2-1")
    j, b = R(); lv = ext(j)["sections"]["levels"]
    cv = j["bufferViews"][ext(j)["sections"]["coarse"]]
    j["bufferViews"][lv[0]]["byteOffset"] = cv.get("byteOffset", 0) + cv["byteLength"] - 8
    c.add("stream", "level-overlaps-coarse", glb_bytes(j, b), "R21", "STREAM_INVALID",
          note="LEVEL 2's byte range starts 8 bytes inside COARSE's: overlapping ranges")
    j, b = R(); edit_section(j, b, "header", lambda d: d[:30] + struct.pack("<I", struct.unpack_from("<I", d, 30)[0] + 1) + d[34:])
    c.add("stream", "header-level-count-changed", glb_bytes(j, b), "R21", "STREAM_INVALID",
          note="c_1 + 1 in the HEADER, CRC recomputed: GROUPING's level 1 removes fewer (A.6-1)")
    j, b = R()
    c.search("stream", "grouping-impossible", j, b, "grouping", 2, "MPK_ERROR_TOPOLOGY", "R21",
             "a GROUPING that no decimation produces (A.6-1)")
    j, b = R()
    c.search("stream", "coarse-residual-corrupted", j, b, "coarse", 12, "MPK_ERROR_", "R21",
             "a corrupted COARSE residual")

    # --- connectivity (R24, R25) -------------------------------------------------------------
    C = lambda: c.base("blob-C2", None)       # required, 2 levels, sections.connectivity
    def indices(j):
        return j["accessors"][j["meshes"][0]["primitives"][0]["indices"]]
    j, b = C(); acc = indices(j)
    size = {5123: 2, 5125: 4}[acc["componentType"]]
    while len(b) % 4:
        b.append(0)
    j["bufferViews"].append({"buffer": 0, "byteOffset": len(b), "byteLength": size * acc["count"], "target": 34963})
    b += struct.pack("<%d%s" % (acc["count"], "H" if size == 2 else "I"), *([0, 1, 2] * (acc["count"] // 3)))
    j["buffers"][0]["byteLength"] = len(b)
    acc["bufferView"] = len(j["bufferViews"]) - 1
    c.add("connectivity", "indices-with-buffer-view", glb_bytes(j, b), "R24", "CONNECTIVITY_LAYOUT_INVALID",
          note="the indices accessor given a bufferView of its own")
    j, b = C(); mesh = j["meshes"][0]
    mesh["primitives"].append(copy.deepcopy(mesh["primitives"][0])); ext(j)["primitives"].append({})
    c.add("connectivity", "two-primitives", glb_bytes(j, b), "R24", "CONNECTIVITY_LAYOUT_INVALID",
          note="the mesh's primitive duplicated (and an extension primitive entry added, R9)")
    j, b = C(); ext(j)["primitives"][0]["vertexMap"] = j["meshes"][0]["primitives"][0]["indices"]
    c.add("connectivity", "with-vertex-map", glb_bytes(j, b), "R24", "CONNECTIVITY_LAYOUT_INVALID",
          note="a vertexMap beside sections.connectivity")
    j, b = C(); indices(j)["count"] -= 3
    c.add("connectivity", "indices-count-wrong", glb_bytes(j, b), "R24", "CONNECTIVITY_LAYOUT_INVALID",
          note="the indices count 3T - 3")
    j, b = C(); indices(j)["componentType"] = 5121
    c.add("connectivity", "indices-unsigned-byte", glb_bytes(j, b), "R24", "CONNECTIVITY_LAYOUT_INVALID")
    j, b = c.base("grid-65536", None); indices(j)["componentType"] = 5123
    c.add("connectivity", "indices-unsigned-short-65536-vertices", glb_bytes(j, b), "R24", "CONNECTIVITY_LAYOUT_INVALID",
          note="V = 65536 with UNSIGNED_SHORT indices: the index 65535 is forbidden by core glTF (R24 stops at 65535)")
    j, b = C(); edit_section(j, b, "header", lambda d: d[:8] + bytes([d[8] & 0xFE]) + d[9:])
    c.add("connectivity", "header-flag-cleared", glb_bytes(j, b), "R25", "CONNECTIVITY_MISMATCH",
          note="HEADER flags bit 0 cleared, CRC recomputed; sections.connectivity still present")
    j, b = C(); del ext(j)["sections"]["connectivity"]
    c.add("connectivity", "sections-connectivity-removed", glb_bytes(j, b), "R25", "CONNECTIVITY_MISMATCH",
          note="the HEADER flags a CONNECTIVITY section, sections.connectivity is absent")
    j, b = C(); edit_section(j, b, "connectivity", lambda d: d[:-5] + bytes([d[-5] ^ 0x10]) + d[-4:], fix_crc=False)
    c.add("stream", "connectivity-checksum", glb_bytes(j, b), "R21", "STREAM_INVALID",
          note="a CONNECTIVITY byte changed, CRC not recomputed: A.2-6")
    j, b = C(); s = ext(j)["sections"]; s["connectivity"], s["basis"] = s["basis"], s["connectivity"]
    c.add("stream", "connectivity-after-basis", glb_bytes(j, b), "R21", "STREAM_INVALID",
          note="BASIS where CONNECTIVITY is expected: A.2-1")

    # --- file: unreadable files --------------------------------------------------------------
    j, b = R(); whole = glb_bytes(j, b)
    c.add("file", "glb-cut-in-bin", whole[:len(whole) - 100], "-", "FILE_INVALID")
    c.add("file", "glb-cut-in-json", whole[:200], "-", "FILE_INVALID")
    c.add("file", "not-json", b"this is not glTF\n", "-", "FILE_INVALID", ext=".gltf")
    c.add("file", "deep-nesting", b"[" * 5000, "-", "FILE_INVALID", ext=".gltf")
    j, b = M(); t = json.loads(gltf_bytes(j, b)); t["buffers"][0]["uri"] = "missing.bin"
    c.add("file", "buffer-uri-missing", (json.dumps(t, separators=(",", ":")) + "\n").encode(), "-", "GLTF_DATA_INVALID",
          ext=".gltf", also=["SECTION_VIEW_INVALID"], note="the section views' buffer cannot be loaded (R4 too)")
    c.add("file", "root-is-array", b"[]\n", "-", "FILE_INVALID", ext=".gltf")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--morphpack", required=True)
    ap.add_argument("--validate", required=True)
    ap.add_argument("--out", default=HERE)
    args = ap.parse_args()
    for area in AREAS:
        shutil.rmtree(os.path.join(args.out, area), ignore_errors=True)
    with tempfile.TemporaryDirectory() as tmp:
        c = Corpus(args, tmp)
        build(c)
    manifest = {"generator": "conformance/make_corpus.py",
                "khronos": any("glTF-Validator" in json.load(open(os.path.join(args.out, x["report"])))["validatorVersion"]
                               for x in c.cases),
                "cases": c.cases}
    open(os.path.join(args.out, "corpus.json"), "w").write(json.dumps(manifest, indent=1) + "\n")
    print("%d cases (%d valid) in %s" % (len(c.cases), sum(x["valid"] for x in c.cases), args.out))
    for f in c.failures:
        print("make_corpus: " + f, file=sys.stderr)
    return 1 if c.failures else 0


if __name__ == "__main__":
    sys.exit(main())
