#!/usr/bin/env python3
"""Bounds an engine derives from a glTF's accessor min/max, against the animation it plays.

For every primitive with POSITION morph targets and data in its accessors (a fallback or an
unpacked file; the required form has none), prints per axis:
  - the box three.js's GLTFLoader computeBounds derives (base POSITION min/max grown per axis by
    the largest |min|, |max| over the targets: the max, not the sum, weights assumed in [0, 1]);
  - the box of the positions the file animates: base + sum_t w_t * target_t at every keyframe
    of every weights sampler driving the mesh and at the rest weights (LINEAR interpolation
    stays within the keyframes' box), evaluated in float32 target by target like a CPU morph;
  - ratio = derived size / animated size, and whether the derived box contains the animated one;
and the JSON bytes of the target accessors (each accessor object as compact JSON plus a comma).

  python3 tools/measure_bounds.py FILE.glb|FILE.gltf... [--json]
"""
import json
import os
import struct
import sys

import numpy as np

COMPONENT = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
COUNT = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def load(path):
    data = open(path, "rb").read()
    if data[:4] == b"glTF":
        jlen = struct.unpack_from("<I", data, 12)[0]
        doc = json.loads(data[20:20 + jlen])
        rest = data[20 + jlen:]
        bins = [rest[8:8 + struct.unpack_from("<I", rest, 0)[0]]] if len(rest) >= 8 else [b""]
        jbytes = jlen
    else:
        doc = json.loads(data)
        bins = []
        jbytes = len(data)
    buffers = []
    for i, b in enumerate(doc.get("buffers", [])):
        if "uri" in b:
            buffers.append(open(os.path.join(os.path.dirname(path), b["uri"]), "rb").read())
        else:
            buffers.append(bins[0] if bins else b"")
    return doc, buffers, jbytes


def accessor(doc, buffers, index):
    a = doc["accessors"][index]
    n = COUNT[a["type"]]
    if "bufferView" not in a:
        return None
    bv = doc["bufferViews"][a["bufferView"]]
    dt = np.dtype(COMPONENT[a["componentType"]])
    off = bv.get("byteOffset", 0) + a.get("byteOffset", 0)
    stride = bv.get("byteStride", dt.itemsize * n)
    raw = buffers[bv["buffer"]]
    out = np.empty((a["count"], n), dtype=dt)
    for c in range(n):
        out[:, c] = np.ndarray((a["count"],), dtype=dt, buffer=raw, offset=off + c * dt.itemsize, strides=(stride,))
    return out


def measure(path):
    doc, buffers, jbytes = load(path)
    rows = []
    target_json = []
    for mi, mesh in enumerate(doc.get("meshes", [])):
        nodes = [i for i, n in enumerate(doc.get("nodes", [])) if n.get("mesh") == mi]
        weight_sets = []
        nt = len(mesh["primitives"][0].get("targets", []))
        if nt == 0:
            continue
        rest = np.array(mesh.get("weights", [0.0] * nt), dtype=np.float32)
        weight_sets.append(rest[None, :])
        for an in doc.get("animations", []):
            for ch in an["channels"]:
                if ch["target"].get("path") == "weights" and ch["target"].get("node") in nodes:
                    s = an["samplers"][ch["sampler"]]
                    w = accessor(doc, buffers, s["output"])
                    if w is None:
                        continue
                    w = w.reshape(-1)
                    if s.get("interpolation") == "CUBICSPLINE":
                        w = w.reshape(-1, 3, nt)[:, 1, :].reshape(-1)
                    weight_sets.append(w.reshape(-1, nt).astype(np.float32))
        W = np.concatenate(weight_sets, axis=0)
        for pi, prim in enumerate(mesh["primitives"]):
            pa = doc["accessors"][prim["attributes"]["POSITION"]]
            base = accessor(doc, buffers, prim["attributes"]["POSITION"])
            targets = prim.get("targets", [])
            grow = np.zeros(3)
            tdata = []
            for t in targets:
                ta = doc["accessors"][t["POSITION"]]
                target_json.append(len(json.dumps(ta, separators=(",", ":"))) + 1)
                grow = np.maximum(grow, np.maximum(np.abs(ta["min"]), np.abs(ta["max"])))
                tdata.append(accessor(doc, buffers, t["POSITION"]))
            dlo = np.array(pa["min"], dtype=np.float64) - grow
            dhi = np.array(pa["max"], dtype=np.float64) + grow
            if base is None or any(t is None for t in tdata):
                rows.append({"mesh": mi, "primitive": pi, "derived": [dlo.tolist(), dhi.tolist()], "animated": None})
                continue
            # float32, target after target, as a CPU morph does
            T = np.stack(tdata).astype(np.float32)  # nt x n x 3
            lo = np.full(3, np.inf)
            hi = np.full(3, -np.inf)
            for start in range(0, W.shape[0], 64):
                Wb = W[start:start + 64]
                pos = np.broadcast_to(base.astype(np.float32), (Wb.shape[0],) + base.shape).copy()
                for t in range(nt):
                    pos += Wb[:, t, None, None] * T[t][None, :, :]
                lo = np.minimum(lo, pos.min(axis=(0, 1)))
                hi = np.maximum(hi, pos.max(axis=(0, 1)))
            size = hi - lo
            dsize = dhi - dlo
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio = np.where(size > 0, dsize / np.where(size > 0, size, 1), np.where(dsize > 0, np.inf, 1.0))
            rows.append({
                "mesh": mi, "primitive": pi, "frames": int(W.shape[0]),
                "derived": [dlo.tolist(), dhi.tolist()], "animated": [lo.tolist(), hi.tolist()],
                "ratio": ratio.tolist(),
                "contains": bool(np.all(dlo <= lo) and np.all(dhi >= hi)),
            })
    return {"file": path, "jsonBytes": jbytes, "targetAccessors": len(target_json),
            "targetAccessorJsonBytes": (sum(target_json) / len(target_json)) if target_json else 0,
            "primitives": rows}


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    results = [measure(p) for p in args]
    if "--json" in sys.argv:
        print(json.dumps(results, indent=1))
        return
    for r in results:
        for p in r["primitives"]:
            if p["animated"] is None:
                print(f"{os.path.basename(r['file'])} m{p['mesh']}p{p['primitive']}: no accessor data")
                continue
            ratio = " ".join(f"{x:.6g}" for x in p["ratio"])
            print(f"{os.path.basename(r['file'])} m{p['mesh']}p{p['primitive']}: ratio x y z {ratio}; "
                  f"contains {p['contains']}; JSON {r['jsonBytes']} B, {r['targetAccessors']} target accessors "
                  f"of {r['targetAccessorJsonBytes']:.1f} B")


if __name__ == "__main__":
    main()
