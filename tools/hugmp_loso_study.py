#!/usr/bin/python3
"""Independent cross-check of mopred's hugmp-reach leave-one-subject-out figures, and a study of
descriptor codings (docs/accuracy.md, "Representation study").

Pure numpy; reads the TRC files and trials.csv directly, drops exact copies (marker data
bit-identical to an earlier trial), time-normalises by linear interpolation to 101 samples and
measures the mean 3D distance over the 3 markers and the samples against the observed motion.

Prediction: the plain (or weighted) mean of the descriptors of the OTHER subjects' trials of the
same from->to task (or the k nearest in start + target), decoded with the held-out trial's own
start, target, shoulder and segment lengths (nothing else of it is used).

Usage: /usr/bin/python3 tools/hugmp_loso_study.py [DATA_DIR] [--variants V,V,...] [--set m=10]
  V is a name of VARIANTS below or an inline spec such as "wrist=vector;elbow=transport;avg=median"
  (options: wrist polar|vector; elbow world|transport|arm (with ref=x/y/z)|task|elbowpos|
  transport-angle|arm-angle; select task|taskw|rank|dist with k and weights=triangular; avg
  mean|median). Prints one Markdown row per variant: LOSO median, ratio to the natural variation,
  medians of the elbow's and the wrist's errors, and the round-trip error of 200 trials.
"""
import csv
import itertools
import os
import sys

import numpy as np

SAMPLES = 101


# ---------------------------------------------------------------- data
def read_trc(path):
    with open(path) as f:
        lines = f.read().splitlines()
    rows = [ln.split("\t") for ln in lines[6:] if ln.strip()]
    a = np.array([[float(x) for x in r[2:11]] for r in rows])
    return a.reshape(len(rows), 3, 3)  # frames x marker (shoulder, elbow, wrist) x xyz


def load(data):
    trials = []
    with open(os.path.join(data, "trials.csv")) as f:
        for row in csv.DictReader(f):
            trials.append(row)
    seen = {}
    out = []
    copies = 0
    for t in trials:
        x = read_trc(os.path.join(data, t["file"]))
        key = x.tobytes()
        if key in seen:
            copies += 1
            continue
        seen[key] = True
        out.append(dict(file=t["file"], subject=t["subject"], task=t["from"] + "->" + t["to"], x=x,
                        rate=float(t["rate_hz"])))
    return out, copies


def normalise(x, n=SAMPLES):
    f = x.shape[0]
    out = np.empty((n,) + x.shape[1:])
    for i in range(n):
        # grid position with integer arithmetic as mopred: i (f-1) / (n-1)
        num = i * (f - 1)
        j, rem = divmod(num, n - 1)
        if rem == 0:
            out[i] = x[j]
        else:
            w = rem / (n - 1)
            out[i] = (1 - w) * x[j] + w * x[j + 1]
    return out


def error(a, b):
    """mean over markers and samples of the 3D distance (a, b: samples x 3 x 3)"""
    return np.linalg.norm(a - b, axis=2).mean()


# ---------------------------------------------------------------- B-splines
def bspline_design(m, t):
    k = 3
    inner = np.linspace(0, 1, m - 2)
    knots = np.concatenate([[0, 0, 0], inner, [1, 1, 1]])
    t = np.clip(np.asarray(t, float), 0, 1)
    B = np.zeros((len(t), m))
    for i, ti in enumerate(t):
        # degree 0
        n = len(knots) - 1
        N = np.zeros(n)
        span = np.searchsorted(knots, ti, side="right") - 1
        span = min(span, m - 1)
        N[span] = 1.0
        for d in range(1, k + 1):
            Nn = np.zeros(n)
            for j in range(n - d):
                v = 0.0
                den1 = knots[j + d] - knots[j]
                if den1 > 0:
                    v += (ti - knots[j]) / den1 * N[j]
                den2 = knots[j + d + 1] - knots[j + 1]
                if den2 > 0:
                    v += (knots[j + d + 1] - ti) / den2 * N[j + 1]
                Nn[j] = v
            N = Nn
        B[i] = N[:m]
    return B


class Fits:
    def __init__(self, m):
        self.m = m
        self.cache = {}
        self.grid = bspline_design(m, np.linspace(0, 1, SAMPLES))

    def get(self, frames):
        if frames not in self.cache:
            B = bspline_design(self.m, np.arange(frames) / (frames - 1))
            pinv = np.linalg.pinv(B)
            pinv_in = np.linalg.pinv(B[:, 1:-1])
            self.cache[frames] = (B, pinv, pinv_in)
        return self.cache[frames]

    def fit(self, y, frames):
        return self.get(frames)[1] @ y

    def fit_ends(self, y, a, b, frames):
        B, _, pinv_in = self.get(frames)
        r = y - np.outer(B[:, 0], a) - np.outer(B[:, -1], b)
        c = pinv_in @ r
        return np.vstack([a, c, b])


# ---------------------------------------------------------------- geometry
def axis_frame(s, e, cone_deg=10.0):
    a = e - s
    L = np.linalg.norm(a)
    u = a / L
    zp = np.array([0, 0, 1.0]) - u[2] * u
    xp = np.array([1.0, 0, 0]) - u[0] * u
    sn = np.linalg.norm(zp)
    s0 = np.sin(np.radians(cone_deg))
    w = 0.0 if sn >= s0 else (1 - sn / s0) ** 2
    ref = zp + w * xp
    ref -= ref.dot(u) * u
    e1 = ref / np.linalg.norm(ref)
    e2 = np.cross(u, e1)
    e2 /= np.linalg.norm(e2)
    return u, e1, e2, L


def unit(v, axis=-1):
    n = np.linalg.norm(v, axis=axis, keepdims=True)
    return v / np.where(n > 1e-12, n, 1.0)


def transport_frame(P, D, a0):
    """minimal rotation taking the unit a0 to each u, applied to a fixed frame (b1, b2) of a0"""
    u = unit(D - P)
    a0 = unit(np.asarray(a0, float))
    g = np.array([0, 0, -1.0]) if abs(a0[2]) < 0.9 else np.array([1.0, 0, 0])
    b1 = unit(g - g.dot(a0) * a0)
    b2 = np.cross(a0, b1)
    k = np.cross(a0[None], u)
    c = u @ a0
    def rot(b):
        kb = np.cross(k, b[None])
        kkb = np.cross(k, kb)
        return b[None] + kb + kkb / (1 + c)[:, None]
    return u, unit(rot(b1)), unit(rot(b2))


def arm_frame(P, D, opt):
    """frame (u, e1, e2) on the shoulder->wrist axis u of every sample: elbow=transport carries a
    fixed frame of the rest axis a0 = -Z (a hanging arm) onto u by the smallest rotation; otherwise
    e1 is the projection of opt['ref'] (default -Z) onto the plane orthogonal to u"""
    if opt.get("elbow") in ("transport", "transport-angle"):
        return transport_frame(P, D, (0, 0, -1.0))
    ref = opt.get("ref", (0, 0, -1.0))
    u = unit(D - P)
    g = np.array(ref, float)
    e1 = g - (u @ g)[:, None] * u
    bad = np.linalg.norm(e1, axis=1) < 1e-6
    if bad.any():
        alt = np.array([1.0, 0, 0])
        e1[bad] = alt - (u[bad] @ alt)[:, None] * u[bad]
    e1 = unit(e1)
    e2 = np.cross(u, e1)
    return u, e1, e2


# ---------------------------------------------------------------- encode
def encode(tr, fits, opt):
    x = tr["x"]
    F = x.shape[0]
    P, M, D = x[:, 0], x[:, 1], x[:, 2]
    s, e = D[0], D[-1]
    u, e1, e2, L = axis_frame(s, e)
    d = D - s
    along = d @ u
    w = d - np.outer(along, u)
    p = along / L
    r = np.linalg.norm(w, axis=1)
    wc, ws = w @ e1, w @ e2
    c = {}
    c["p"] = fits.fit_ends(p[:, None], np.array([0.0]), np.array([1.0]), F)[:, 0]
    if opt.get("wrist") == "vector":
        # radial deviation as a 2-D vector in the axis frame, fitted with ends 0
        c["wxy"] = fits.fit_ends(np.stack([wc, ws], 1), np.zeros(2), np.zeros(2), F)
    else:
        c["r"] = fits.fit_ends(r[:, None], np.array([0.0]), np.array([0.0]), F)[:, 0]
        cs = np.stack([wc, ws], 1) / np.maximum(r, 1e-300)[:, None]
        # carry phi where r == 0 (ends): first/last defined
        ok = r > 1e-12
        idx = np.where(ok)[0]
        cs[: idx[0]] = cs[idx[0]]
        for i in range(idx[0] + 1, F):
            if not ok[i]:
                cs[i] = cs[i - 1]
        c["cs"] = fits.fit(cs, F)
    # elbow
    n = np.cross(D - P, M - P)
    n = unit(n)
    el = opt.get("elbow", "world")
    if el == "world":
        c["n"] = fits.fit(n, F)
    elif el == "task":
        c["n"] = fits.fit(np.stack([n @ u, n @ e1, n @ e2], 1), F)
    elif el in ("arm", "arm-angle", "transport", "transport-angle"):
        uu, a1, a2 = arm_frame(P, D, opt)
        # in-plane direction towards the elbow: n x u
        v = np.cross(n, uu)
        cs = np.stack([np.sum(v * a1, 1), np.sum(v * a2, 1)], 1)
        if not el.endswith("-angle"):
            c["ecs"] = fits.fit(cs, F)
        else:
            ang = np.unwrap(np.arctan2(cs[:, 1], cs[:, 0]))
            c["eang"] = fits.fit(ang[:, None], F)[:, 0]
    elif el == "elbowpos":
        # elbow offset from the shoulder in world coordinates (a Cartesian elbow, decoded onto the
        # circle of feasible positions by projection)
        c["epos"] = fits.fit(M - P, F)
    c["dur"] = (F - 1) / tr["rate"]
    return c


def lengths(tr):
    x = tr["x"]
    l1 = np.median(np.linalg.norm(x[:, 1] - x[:, 0], axis=1))
    l2 = np.median(np.linalg.norm(x[:, 2] - x[:, 1], axis=1))
    return l1, l2


def decode(c, fits, opt, s, e, P0, l1, l2):
    G = fits.grid
    u, e1, e2, L = axis_frame(s, e)
    cp = c["p"].copy()
    cp[0], cp[-1] = 0.0, 1.0
    p = G @ cp
    if opt.get("wrist") == "vector":
        cw = c["wxy"].copy()
        cw[0] = 0
        cw[-1] = 0
        wxy = G @ cw
        D = s[None] * (1 - p)[:, None] + e[None] * p[:, None] + np.outer(wxy[:, 0], e1) + np.outer(wxy[:, 1], e2)
    else:
        cr = c["r"].copy()
        cr[0], cr[-1] = 0.0, 0.0
        r = G @ cr
        cs = unit(G @ c["cs"])
        D = s[None] * (1 - p)[:, None] + e[None] * p[:, None] + r[:, None] * (np.outer(cs[:, 0], e1) + np.outer(cs[:, 1], e2))
    D[0], D[-1] = s, e
    P = np.repeat(P0[None], SAMPLES, 0)
    diff = D - P
    dist = np.linalg.norm(diff, axis=1)
    ua = diff / dist[:, None]
    # reach clamp
    dist = np.clip(dist, abs(l1 - l2), l1 + l2)
    a = (dist ** 2 + l1 ** 2 - l2 ** 2) / (2 * dist)
    h = np.sqrt(np.maximum(l1 ** 2 - a ** 2, 0))
    el = opt.get("elbow", "world")
    if el == "world":
        n = G @ c["n"]
        n = n - np.sum(n * ua, 1)[:, None] * ua
        n = unit(n)
        v = np.cross(n, ua)
    elif el == "task":
        nt = G @ c["n"]
        n = np.outer(nt[:, 0], u) + np.outer(nt[:, 1], e1) + np.outer(nt[:, 2], e2)
        n = n - np.sum(n * ua, 1)[:, None] * ua
        n = unit(n)
        v = np.cross(n, ua)
    elif el in ("arm", "arm-angle", "transport", "transport-angle"):
        uu, a1, a2 = arm_frame(P, D, opt)
        if not el.endswith("-angle"):
            cs = unit(G @ c["ecs"])
        else:
            ang = G @ c["eang"]
            cs = np.stack([np.cos(ang), np.sin(ang)], 1)
        v = cs[:, :1] * a1 + cs[:, 1:] * a2
    elif el == "elbowpos":
        q = G @ c["epos"]
        q = q - np.sum(q * ua, 1)[:, None] * ua
        v = unit(q)
    M = P + a[:, None] * ua + h[:, None] * v
    return np.stack([P, M, D], 1)


def average(cs, weights=None):
    keys = cs[0].keys()
    w = np.ones(len(cs)) if weights is None else np.asarray(weights, float)
    w = w / w.sum()
    out = {}
    for k in keys:
        arr = np.array([c[k] for c in cs])
        out[k] = np.tensordot(w, arr, axes=1)
    return out


def median_coeffs(cs):
    return {k: np.median(np.array([c[k] for c in cs]), axis=0) for k in cs[0]}


# ---------------------------------------------------------------- study
def natural_variation(trials, grids):
    by = {}
    for i, t in enumerate(trials):
        by.setdefault((t["subject"], t["task"]), []).append(i)
    d = []
    for idx in by.values():
        for i, j in itertools.combinations(idx, 2):
            d.append(error(grids[i], grids[j]))
    return np.median(d), len(d), by


def loso(trials, grids, opt, fits, per_marker=False):
    codes = [encode(t, fits, opt) for t in trials]
    lens = [lengths(t) for t in trials]
    starts = np.array([t["x"][0, 2] for t in trials])
    targets = np.array([t["x"][-1, 2] for t in trials])
    subj = np.array([t["subject"] for t in trials])
    task = np.array([t["task"] for t in trials])
    errs, el_errs, wr_errs = [], [], []
    mode = opt.get("select", "task")
    k = opt.get("k", 60)
    for q, t in enumerate(trials):
        train = subj != t["subject"]
        if mode == "task":
            idx = np.where(train & (task == t["task"]))[0]
            w = None
        elif mode == "taskw":
            idx = np.where(train & (task == t["task"]))[0]
            ds = np.linalg.norm(starts[idx] - starts[q], axis=1) + np.linalg.norm(targets[idx] - targets[q], axis=1)
            o = np.argsort(ds, kind="stable")
            idx = idx[o]
            kk = min(k, len(idx))
            idx = idx[:kk]
            w = np.arange(kk, 0, -1) ** opt.get("pow", 1.0)
        else:
            cand = np.where(train)[0]
            ds = np.linalg.norm(starts[cand] - starts[q], axis=1)
            dt = np.linalg.norm(targets[cand] - targets[q], axis=1)
            if mode == "dist":
                score = ds + dt
            elif mode == "rank":
                from_rank = lambda v: np.argsort(np.argsort(v, kind="stable"), kind="stable")
                score = from_rank(dt) + from_rank(ds)
            else:
                score = ds + dt
            order = np.argsort(score, kind="stable")[:k]
            idx = cand[order]
            w = np.arange(k, 0, -1) if opt.get("weights") == "triangular" else None
        if opt.get("avg") == "median":
            c = median_coeffs([codes[i] for i in idx])
        else:
            c = average([codes[i] for i in idx], w)
        l1, l2 = lens[q]
        pred = decode(c, fits, opt, t["x"][0, 2], t["x"][-1, 2], t["x"][0, 0], l1, l2)
        errs.append(error(pred, grids[q]))
        if per_marker:
            el_errs.append(np.linalg.norm(pred[:, 1] - grids[q][:, 1], axis=1).mean())
            wr_errs.append(np.linalg.norm(pred[:, 2] - grids[q][:, 2], axis=1).mean())
    return np.array(errs), np.array(el_errs), np.array(wr_errs)


def roundtrip(trials, opt, fits):
    e = []
    for t in trials:
        c = encode(t, fits, opt)
        l1, l2 = lengths(t)
        pred = decode(c, fits, opt, t["x"][0, 2], t["x"][-1, 2], t["x"][0, 0], l1, l2)
        e.append(error(pred, normalise(t["x"])))
    return np.median(e)


VARIANTS = {
    # name: options (elbow: world | transport | arm (ref) | task | elbowpos | *-angle;
    # wrist: polar | vector; select: task | taskw | rank | dist; avg: mean | median)
    "paper": dict(),
    "wrist-vector": dict(wrist="vector"),
    "elbow-transport": dict(elbow="transport"),
    "vector+transport": dict(wrist="vector", elbow="transport"),
    "vector+transport/median": dict(wrist="vector", elbow="transport", avg="median"),
    "elbow-swivel-vertical": dict(elbow="arm", ref=(0, 0, -1.0)),
    "elbow-swivel-lateral": dict(elbow="arm", ref=(0, -1.0, 0)),
    "elbow-swivel-angle": dict(elbow="transport-angle"),
    "elbow-in-task-frame": dict(elbow="task"),
    "elbow-cartesian": dict(elbow="elbowpos"),
    "paper/knn60-rank-triangular": dict(select="rank", k=60, weights="triangular"),
    "vector+transport/knn60-rank-triangular": dict(wrist="vector", elbow="transport", select="rank", k=60,
                                                   weights="triangular"),
    "paper/task-nearest40-triangular": dict(select="taskw", k=40),
    "vector+transport/task-nearest40-triangular": dict(wrist="vector", elbow="transport", select="taskw", k=40),
}


def parse_spec(spec):
    """'wrist=vector;elbow=arm;ref=0/-1/0;k=20' -> options"""
    opt = {}
    for kv in spec.split(";"):
        k, v = kv.split("=")
        if "/" in v:
            v = tuple(float(x) for x in v.split("/"))
        else:
            try:
                v = int(v)
            except ValueError:
                try:
                    v = float(v)
                except ValueError:
                    pass
        opt[k] = v
    return opt


def main():
    args = sys.argv[1:]
    data = "/work/shared/data/hugmp-reach"
    names = list(VARIANTS)
    extra = {}
    i = 0
    while i < len(args):
        if args[i] == "--variants":
            names = args[i + 1].split(",")
            i += 2
        elif args[i] == "--set":
            k, v = args[i + 1].split("=")
            extra[k] = int(v) if v.isdigit() else v
            i += 2
        else:
            data = args[i]
            i += 1
    trials, copies = load(data)
    grids = [normalise(t["x"]) for t in trials]
    nv, npairs, _ = natural_variation(trials, grids)
    print(f"{len(trials)} trials ({copies} exact copies dropped), natural variation {nv*100:.4f} cm over {npairs} pairs")
    m = int(extra.pop("m", 8))
    fits = Fits(m)
    print(f"| variant | settings | LOSO median cm | ratio | elbow | wrist | round trip mm |")
    print(f"|---|---|---|---|---|---|---|")
    for name in names:
        opt = dict(VARIANTS[name]) if name in VARIANTS else parse_spec(name)
        opt.update(extra)
        e, ee, we = loso(trials, grids, opt, fits, per_marker=True)
        rt = roundtrip(trials[:200], opt, fits)
        print(f"| {name} | {extra} m={m} | {np.median(e)*100:.3f} | {np.median(e)/nv:.3f} | {np.median(ee)*100:.2f} | {np.median(we)*100:.2f} | {rt*1000:.2f} |", flush=True)


if __name__ == "__main__":
    main()
