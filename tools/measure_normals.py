#!/usr/bin/env python3
# spec/README.md section 12.4: python3 tools/measure_normals.py MODEL.gltf (needs numpy).
# Visual cost of the normals rule: angle between the source's per-frame normals (base NORMAL
# plus weighted NORMAL targets, normalized) and (a) the static base NORMAL, (b) normals
# recomputed from the frame's positions (area-weighted, over position-welded triangles).
import json, sys, os, numpy as np
path = sys.argv[1]
j = json.load(open(path)); d = os.path.dirname(path)
bufs = [open(os.path.join(d, b['uri']), 'rb').read() for b in j['buffers']]
def acc(i):
    a = j['accessors'][i]; bv = j['bufferViews'][a['bufferView']]
    n = {'SCALAR':1,'VEC3':3,'VEC4':4,'VEC2':2}[a['type']]
    dt = {5126: np.float32, 5123: np.uint16, 5125: np.uint32}[a['componentType']]
    off = bv.get('byteOffset',0) + a.get('byteOffset',0)
    return np.frombuffer(bufs[bv['buffer']], dtype=dt, count=a['count']*n, offset=off).reshape(a['count'], n).astype(np.float64)
mesh = j['meshes'][0]
an = j['animations'][0]; s = an['samplers'][an['channels'][0]['sampler']]
W = acc(s['output']).reshape(-1, len(mesh['primitives'][0]['targets']))
res_static, res_re = [], []
for p in mesh['primitives']:
    P = acc(p['attributes']['POSITION']); N = acc(p['attributes']['NORMAL'])
    tP = [acc(t['POSITION']) for t in p['targets']]; tN = [acc(t['NORMAL']) if 'NORMAL' in t else 0*N for t in p['targets']]
    I = acc(p['indices']).astype(int).reshape(-1, 3)
    # weld by position for recomputation
    keys = {}; wid = np.array([keys.setdefault(tuple(v), len(keys)) for v in np.round(P, 7)])
    for w in W[::max(1, len(W)//60)]:
        pos = P + sum(wi*t for wi, t in zip(w, tP)); nt = N + sum(wi*t for wi, t in zip(w, tN))
        nt /= np.linalg.norm(nt, axis=1, keepdims=True) + 1e-30
        fn = np.cross(pos[I[:,1]]-pos[I[:,0]], pos[I[:,2]]-pos[I[:,0]])
        acc_w = np.zeros((len(keys), 3))
        for c in range(3): np.add.at(acc_w, wid[I[:,c]], fn)
        nr = acc_w[wid]; nr /= np.linalg.norm(nr, axis=1, keepdims=True) + 1e-30
        ns = N / (np.linalg.norm(N, axis=1, keepdims=True) + 1e-30)
        ang = lambda a, b: np.degrees(np.arccos(np.clip((a*b).sum(1), -1, 1)))
        res_static.append(ang(ns, nt)); res_re.append(ang(nr, nt))
s_ = np.concatenate(res_static); r_ = np.concatenate(res_re)
print(f"{os.path.basename(path)}: static base NORMAL vs source normals: mean {s_.mean():.2f} deg, 95% {np.percentile(s_,95):.2f}, max {s_.max():.1f}; recomputed from positions: mean {r_.mean():.2f} deg, 95% {np.percentile(r_,95):.2f}, max {r_.max():.1f}")
