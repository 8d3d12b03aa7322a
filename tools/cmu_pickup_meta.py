#!/usr/bin/python3
"""Frame ranges of the pick-up of every CMU clip in ../shared/data/cmu (docs/accuracy.md, "Whole body:
CMU pick-up clips"), written as two metadata CSVs for `mopred import --meta`: reach.csv (the reach
down: quiet standing to the right hand's lowest point) and lift.csv (from that point to the hand's
first height maximum after it). Input: each clip imported whole to humosim23 and exported as CSV
(`mopred db export --out STEM.csv`, STEM the clip's name, e.g. 64_26.csv).

Rules on the right grip marker RFRONTHAND (the end marker of humosim23), frame 0 (the cgspeed
converter's reference pose) left out:
  * the dip: the first frame whose height is the minimum within +-0.5 s and 0.25 m below the height
    at frame 1 (the clip's lowest frame when there is none);
  * reach start: going back from the fastest frame before the dip, the first frame slower than 5 %
    of that speed (speed: central differences, moving average of 0.05 s, as mopred's phases.hpp);
  * lift end: the first frame after the dip whose height is the maximum within +-0.5 s and 0.25 m
    above the dip.
A clip whose hand starts within 0.25 m of its lowest point (74_07, 74_08: they start crouched) has
no reach down and appears in lift.csv only; a clip whose hand never comes below 0.5 m (80_08, lowest
0.55 m: it picks something up without bending) is not a pick-up from the floor and appears in
neither.
Usage: /usr/bin/python3 tools/cmu_pickup_meta.py --data ../shared/data/cmu --out docs/data/cmu-pickup EXPORT.csv...
"""
import argparse
import os

import numpy as np

# Stature estimates of docs/skeletal-formats.md ("stature~" = mean hip height / 0.516), mean over
# a subject's clips.
STATURE = {"02": 1.693, "115": 1.691, "26": 1.781, "64": 1.738, "74": 1.552, "77": 1.614, "80": 1.683}


def speed(p, rate, smooth=0.05):
    v = np.zeros(len(p))
    v[1:-1] = np.linalg.norm(p[2:] - p[:-2], axis=1) * rate / 2
    v[0], v[-1] = v[1], v[-2]
    w = max(1, int(round(smooth * rate)))
    return np.convolve(v, np.ones(w) / w, mode="same") if w > 1 else v


def ranges(path):
    header = open(path).readline().strip().split(",")
    d = np.loadtxt(path, delimiter=",", skiprows=1)
    rate = 1.0 / (d[2, 0] - d[1, 0])
    d = d[1:]  # frame 0: the reference pose
    c = header.index("RFRONTHAND_x")
    hand = d[:, c:c + 3]
    z = hand[:, 2]
    n, w = len(z), int(0.5 * rate)
    window = lambda f: z[max(0, f - w):min(n, f + w + 1)]
    dip = next((f for f in range(1, n - 1) if z[f] == window(f).min() and z[f] < z[0] - 0.25), None)
    reach = dip is not None
    if dip is None:
        dip = int(np.argmin(z))
    s = speed(hand, rate)
    peak = int(np.argmax(s[:dip + 1]))
    start = next((f for f in range(peak, -1, -1) if s[f] < 0.05 * s[peak]), 0)
    end = next((f for f in range(dip + 1, n) if z[f] == window(f).max() and z[f] > z[dip] + 0.25), n - 1)
    if z[dip] >= 0.5:
        return None, None
    return (start + 1, dip + 1) if reach else None, (dip + 1, end + 1)  # frames of the file


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", required=True, help="the cmu data folder (../shared/data/cmu)")
    ap.add_argument("--out", required=True, help="folder of reach.csv and lift.csv")
    ap.add_argument("exports", nargs="+")
    a = ap.parse_args()
    rows = {"reach": [], "lift": []}
    for e in sorted(a.exports):
        stem = os.path.splitext(os.path.basename(e))[0]
        subject = stem.split("_")[0]
        clip = os.path.relpath(os.path.join(a.data, subject, stem + ".bvh"), a.out)
        reach, lift = ranges(e)
        for task, r in (("reach", reach), ("lift", lift)):
            if r is not None:
                rows[task].append(f"{clip},{subject},{task},{stem},{r[0]},{r[1]},{STATURE[subject]}")
    for task, lines in rows.items():
        with open(os.path.join(a.out, task + ".csv"), "w") as f:
            f.write("file,subject,task,clip,first_frame,last_frame,stature_m\n")
            f.write("\n".join(lines) + "\n")
        print(f"{task}.csv: {len(lines)} clips")


if __name__ == "__main__":
    main()
