#!/usr/bin/env python3
"""Regenerate the bundled route data of ecoroute (Python 3 standard library only).

    python3 routes/tools/make_routes.py [--cycles-src DIR] [--max-step-s S]

Writes, relative to the repository root (the parent of routes/):
  routes/cycles/*.csv              EPA schedules, copied digit for digit from --cycles-src
                                   (skipped, existing copies kept, if that directory is absent)
  routes/thesis/*.csv              example routes of thesis Section 5.3 (Town/Bypass, 2 iterations)
  routes/thesis/alt/town2-g1.csv   Town 2 variant that reproduces Table G-1 (a hypothesis)
  routes/thesis/sensitivity/*.csv  routes A..AJ of thesis Section 5.2 / Table F-1
  routes/README.md                 provenance, formats, and the kinematic check tables

Every route is first described as exact "breakpoints" (the nodes where the described profile
changes acceleration or grade, or stops); the acceleration between consecutive breakpoints is
constant by construction. Each phase is then subdivided into equal-time steps of at most
--max-step-s seconds (default 1 s; 0 writes the breakpoints only). Sub-nodes lie on the exact
constant-acceleration profile, so every sub-segment keeps the phase's acceleration exactly.

The thesis is "Vehicle Powertrain Model to Predict Energy Consumption for Ecorouting Purposes"
(Tamaro, Virginia Tech); line numbers below refer to the plain-text copy the project keeps at
/work/shared/seed/000_09605dd37e97d481.txt.
"""
import argparse
import math
import os
import sys

MI_M = 1609.344      # exact international mile
MPH_MPS = 0.44704    # exact
SRC_TXT = "thesis (Tamaro, VT) plain text /work/shared/seed/000_09605dd37e97d481.txt"
HEADER = "distance_m,speed_mps,grade_pct,idle_s"

HERE = os.path.dirname(os.path.abspath(__file__))
ROUTES = os.path.dirname(HERE)


def mph(v):
    return v * MPH_MPS


def mi(d):
    return d * MI_M


def fnum(v, nd=6):
    """Fixed-point with nd decimals, trailing zeros stripped, never '-0'."""
    s = f"{v:.{nd}f}"
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    if s in ("-0", ""):
        s = "0"
    return s


# --------------------------------------------------------------------------------------------
# Route construction
# --------------------------------------------------------------------------------------------
class Route:
    """Breakpoint builder. Node = [x_m, v_mps, grade_pct_of_segment_to_come, idle_s]."""

    def __init__(self, rid, name, path):
        self.rid, self.name, self.path = rid, name, path
        self.bp = [[0.0, 0.0, 0.0, 0.0]]
        self.source = []       # provenance lines
        self.assume = []       # assumptions where the thesis is not explicit
        self.window = None     # (x_from, x_to) of the part the thesis reports, if not all
        self.window_note = ""
        self.thesis = []       # (label, table, line, stated_string, key, scope)
        self.notes = []        # differences / remarks for the README

    @property
    def x(self):
        return self.bp[-1][0]

    @property
    def v(self):
        return self.bp[-1][1]

    def _add(self, x, v):
        if x < self.x - 1e-9:
            raise ValueError(f"{self.rid}: node at {x} m before previous node {self.x} m")
        if abs(x - self.x) < 1e-9:
            if abs(v - self.v) > 1e-9:
                raise ValueError(f"{self.rid}: speed jump at {x} m")
            return
        self.bp.append([x, v, self.bp[-1][2], 0.0])  # grade carries on until changed

    def speed_to(self, v, a):
        """Constant acceleration (a > 0 magnitude) from the current speed to v."""
        self._add(self.x + abs(v * v - self.v * self.v) / (2.0 * a), v)
        return self

    def cruise_to(self, x):
        self._add(x, self.v)
        return self

    def cruise_for(self, t):
        self._add(self.x + self.v * t, self.v)
        return self

    def stop_at(self, x, a, idle=0.0):
        """Cruise, then decelerate at a (magnitude) so as to stand still exactly at x."""
        self.cruise_to(x - self.v * self.v / (2.0 * a))
        self._add(x, 0.0)
        self.bp[-1][3] = float(idle)
        return self

    def grade(self, g):
        """Grade (%) of the segment that starts at the current last node."""
        self.bp[-1][2] = float(g)
        return self

    def finish(self):
        self.bp[-1][2] = 0.0  # the last node starts no segment
        return self


def refine(bp, max_step):
    out = []
    for i in range(len(bp) - 1):
        xa, va, g, idle = bp[i]
        xb, vb = bp[i + 1][0], bp[i + 1][1]
        T = 2.0 * (xb - xa) / (va + vb)
        a = (vb - va) / T
        n = 1 if max_step <= 0 else max(1, math.ceil(T / max_step - 1e-9))
        out.append((xa, va, g, idle))
        for k in range(1, n):
            t = T * k / n
            out.append((xa + va * t + 0.5 * a * t * t, va + a * t, g, 0.0))
    out.append(tuple(bp[-1]))
    return out


# --------------------------------------------------------------------------------------------
# Kinematics (the check): dt = 2 dx / (va + vb), a = (vb^2 - va^2) / (2 dx), plus idle
# --------------------------------------------------------------------------------------------
def read_nodes(path):
    rows, seen_header = [], False
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s:
                continue
            if not seen_header:
                if s.startswith("#"):
                    continue
                if s != HEADER:
                    raise ValueError(f"{path}: bad header {s!r}")
                seen_header = True
                continue
            rows.append(tuple(float(c) for c in s.split(",")))
    return rows


def stats(nodes, x0=None, x1=None):
    if x0 is not None:
        nodes = [n for n in nodes if x0 - 1e-6 <= n[0] <= x1 + 1e-6]
    t = idle = elev = emax = 0.0
    amax, amin = 0.0, 0.0
    for i in range(len(nodes) - 1):
        xa, va, g, il = nodes[i]
        xb, vb = nodes[i + 1][0], nodes[i + 1][1]
        dx = xb - xa
        if dx <= 0 or va + vb <= 0:
            raise ValueError(f"bad segment {i}: dx={dx} va={va} vb={vb}")
        t += 2 * dx / (va + vb) + il
        idle += il
        a = (vb * vb - va * va) / (2 * dx)
        amax, amin = max(amax, a), min(amin, a)
        elev += g / 100.0 * dx
        emax = max(emax, elev)
    d = nodes[-1][0] - nodes[0][0]
    return {
        "dist_m": d, "dist_mi": d / MI_M, "time_s": t, "idle_s": idle,
        "avg_mph": d / t / MPH_MPS, "vmax_mph": max(n[1] for n in nodes) / MPH_MPS,
        "vstart_mph": nodes[0][1] / MPH_MPS,
        "amax": amax, "amin": amin, "elev_max_m": emax, "elev_end_m": elev,
        "gmax": max(abs(n[2]) for n in nodes), "n": len(nodes),
    }


def decimals(s):
    s = s.replace("%", "")
    return len(s.split(".")[1]) if "." in s else 0


def compare(stated, ours):
    """True if ours, rounded like the thesis prints it, equals the stated value."""
    v = float(stated.replace("%", ""))
    nd = decimals(stated)
    return abs(round(ours, nd) - v) <= 0.5 * 10 ** (-nd) + 1e-9


# --------------------------------------------------------------------------------------------
# Writers
# --------------------------------------------------------------------------------------------
def describe_bp(bp):
    lines = []
    for x, v, g, il in bp:
        s = (f"#   x={fnum(x, 3)} m ({fnum(x / MI_M, 4)} mi)  v={fnum(v, 4)} m/s "
             f"({fnum(v / MPH_MPS, 3)} mph)  grade_next={fnum(g, 3)} %")
        if il:
            s += f"  idle={fnum(il, 3)} s"
        lines.append(s)
    return lines


def write_route(r, max_step, root):
    nodes = refine(r.bp, max_step)
    path = os.path.join(root, r.path)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    st = stats(nodes)
    head = [f"# name: {r.name}"]
    head += [f"# source: {s}" for s in r.source]
    head.append("# format: speed_mps = speed at the node; grade_pct = average grade of the segment from"
                " this node to the next (thesis 3.1.3, 'segment to come'; last node: 0, unused);"
                " idle_s = idling at the node before departing (speed 0 there). See routes/README.md.")
    if max_step > 0:
        head.append(f"# nodes: the breakpoints below, each phase subdivided into equal-time steps of at"
                    f" most {fnum(max_step)} s on the exact constant-acceleration profile"
                    f" (regenerate: python3 routes/tools/make_routes.py)")
    head.append("# breakpoints (constant acceleration between consecutive ones):")
    head += describe_bp(r.bp)
    for a in r.assume:
        head.append(f"# assumption: {a}")
    if r.window:
        w = stats(nodes, *r.window)
        head.append(f"# thesis_window_m: {fnum(r.window[0], 6)},{fnum(r.window[1], 6)}  -- {r.window_note}")
        head.append(f"# kinematics (window): {fnum(w['dist_m'], 3)} m = {fnum(w['dist_mi'], 4)} mi,"
                    f" {fnum(w['time_s'], 3)} s, avg {fnum(w['avg_mph'], 3)} mph")
    head.append(f"# kinematics (whole file): {fnum(st['dist_m'], 3)} m = {fnum(st['dist_mi'], 4)} mi,"
                f" {fnum(st['time_s'], 3)} s incl. {fnum(st['idle_s'], 3)} s idle,"
                f" avg {fnum(st['avg_mph'], 3)} mph, {st['n']} nodes")
    with open(path, "w") as f:
        f.write("\n".join(head) + "\n" + HEADER + "\n")
        for x, v, g, il in nodes:
            f.write(f"{fnum(x)},{fnum(v)},{fnum(g, 3)},{fnum(il, 3)}\n")
    return path


CYCLES = [  # (dest, source file, name)
    ("udds.csv", "udds.csv", "EPA UDDS (Urban Dynamometer Driving Schedule)"),
    ("hwfet.csv", "hwfet.csv", "EPA HWFET (Highway Fuel Economy Test)"),
    ("us06.csv", "us06.csv", "EPA US06 (full, 600 s)"),
    ("us06-city.csv", "us06_city_1.csv", "EPA US06 city part 1 (us06 t=0..129 s)"),
    ("us06-city-2.csv", "us06_city_2.csv", "EPA US06 city part 2 (us06 t=495..600 s)"),
    ("us06-hwy.csv", "us06_highway.csv", "EPA US06 highway part (us06 t=130..494 s)"),
]


def copy_cycles(src, root):
    dst_dir = os.path.join(root, "cycles")
    if not os.path.isdir(src):
        print(f"note: {src} not found; keeping existing routes/cycles/*.csv", file=sys.stderr)
        return
    os.makedirs(dst_dir, exist_ok=True)
    for dest, sfile, name in CYCLES:
        with open(os.path.join(src, sfile)) as f:
            body = f.read()
        if not body.startswith("time_s,speed_mps\n"):
            raise ValueError(f"{sfile}: unexpected header")
        with open(os.path.join(dst_dir, dest), "w") as f:
            f.write(f"# name: {name}\n")
            f.write(f"# source: /work/shared/reference/cycles/{sfile}, copied digit for digit"
                    f" (US EPA schedule, public domain; provenance in that directory's SOURCE.md"
                    f" and routes/README.md)\n")
            f.write(body)


def cycle_stats(path):
    t, v = [], []
    with open(path) as f:
        for line in f:
            s = line.strip()
            if not s or s.startswith("#") or s.startswith("time_s"):
                continue
            a, b = s.split(",")
            t.append(float(a))
            v.append(float(b))
    d = sum((t[i + 1] - t[i]) * (v[i] + v[i + 1]) / 2 for i in range(len(t) - 1))
    idle = sum(t[i + 1] - t[i] for i in range(len(t) - 1) if v[i] == 0 and v[i + 1] == 0)
    return {"rows": len(t), "dur": t[-1] - t[0], "dist_m": d, "idle": idle,
            "vmax_mph": max(v) / MPH_MPS}


# --------------------------------------------------------------------------------------------
# Thesis routes, Section 5.3 / Appendix G
# --------------------------------------------------------------------------------------------
G1_COLS = ["dist_mi", "time_s", "idle_s", "avg_mph", "vmax_mph", "gmax", "elev_max_m", "amax"]
G1_LABELS = ["distance mi", "time s", "idle s", "avg mph", "max mph", "max grade %",
             "max elevation m", "max accel m/s2"]


def add_g1(r, line, values, table_line_5x):
    for col, lab, val in zip(G1_COLS, G1_LABELS, values.split()):
        r.thesis.append((lab, "G-1", line, val, col, "all"))
    r.source.append(f"thesis Table G-1 (BEV row), line {line}; the Conv. and Hybrid rows repeat the"
                    f" route columns; Table 5-1{3 if line < 2827 else 4}, line {table_line_5x}")


def example_routes():
    rs = []
    # ---- Town 1 ---------------------------------------------------------------------------
    r = Route("town1", "Town 1 (thesis Section 5.3.1, first iteration, town route)", "thesis/town1.csv")
    r.source.append("thesis Section 5.3 / Table G-1, line 1917 (Section 5.3.1 text: Town 1)")
    (r.speed_to(mph(30), 1.0)
      .stop_at(mi(1.5), 1.0, idle=5)
      .speed_to(mph(45), 1.0)
      .cruise_to(mi(3.0)).grade(2)
      .cruise_to(mi(3.75)).grade(-2)
      .cruise_to(mi(4.5)).grade(0)
      .stop_at(mi(6.0), 1.0).finish())
    add_g1(r, 2825, "6 579 5 37.3 45.0 2 24 1.2", 1937)
    r.assume += [
        "every acceleration and deceleration is exactly the stated 1.0 m/s2 and constant; each"
        " starts or ends exactly at the stated position (the stop sign is a full stop at 1.5 mi,"
        " the final stop at 6 mi)",
        "the hill is +2 % from 3.0 to 3.75 mi and -2 % from 3.75 to 4.5 mi ('ascends a 0.75 mile"
        " hill of 2% grade and then descends at the same grade for the same distance'); 0 % elsewhere",
        "no idle at the origin or at the end (Table G-1 idle time 5 s = the stop sign only)",
    ]
    r.notes.append("Table G-1 prints max accel 1.2 m/s2, the text says every acceleration is 1.0"
                   " m/s2; the rebuild follows the text (the 1.2 is likely a node-placement"
                   " artefact of the thesis' own route file, which is not published).")
    rs.append(r)

    # ---- Bypass 1 -------------------------------------------------------------------------
    r = Route("bypass1", "Bypass 1 (thesis Section 5.3.1, first iteration, bypass route)", "thesis/bypass1.csv")
    r.source.append("thesis Section 5.3 / Table G-1, line 1929 (Section 5.3.1 text: first bypass route)")
    (r.speed_to(mph(55), 2.5)
      .cruise_to(mi(3.5)).speed_to(mph(70), 1.5)
      .stop_at(mi(10.0), 1.5).finish())
    add_g1(r, 2826, "10 579 0 62.2 70.0 0 0 2.5", 1938)
    r.assume += [
        "the 55->70 mph acceleration (1.5 m/s2) STARTS at 3.5 mi, where the speed limit changes"
        " (ending it at 3.5 mi would give 578.1 s, which rounds to 578, not Table G-1's 579)",
        "grade 0 % throughout (no hill is described; Table G-1 max grade 0, max elevation 0)",
        "no idle anywhere (Table G-1 idle time 0)",
    ]
    rs.append(r)

    # ---- Town 2 (as described in the text) ------------------------------------------------
    r = Route("town2", "Town 2 (thesis Section 5.3.2, second iteration, town route, as described in the text)",
              "thesis/town2.csv")
    r.source.append("thesis Section 5.3 / Table G-1, line 1948 (Section 5.3.2 text: Town 2)")
    (r.speed_to(mph(30), 1.0)
      .stop_at(mi(2.0), 1.0, idle=5)
      .speed_to(mph(45), 1.0)
      .stop_at(mi(4.0), 1.0, idle=2)
      .speed_to(mph(45), 1.0)
      .cruise_to(mi(4.5)).grade(4)
      .cruise_to(mi(5.75)).grade(-4)
      .cruise_to(mi(6.5)).grade(0)
      .stop_at(mi(7.0), 1.0).finish())
    add_g1(r, 2827, "7 669 7 37.7 45.0 4 64 1.0", 1968)
    r.assume += [
        "idle 2 s at the second stop sign (4 mi): the text gives no idle there, Table G-1 gives 7 s"
        " of idle in total and the text 5 s at the first stop sign",
        "hill +4 % from 4.5 to 5.75 mi (crest), -4 % from 5.75 to 6.5 mi, as the text says; this"
        " peaks at 80.5 m, while Table G-1 prints max elevation 64 m (= a 1.0 mi climb at 4 %)",
        "all accelerations/decelerations exactly 1.0 m/s2, starting/ending at the stated positions",
        "THE TEXT DOES NOT REPRODUCE TABLE G-1: this route takes 700.6 s, Table G-1 / Table 5-14"
        " give 669 s (avg 37.7 mph) and Section 5.3 says Town and Bypass take the same time"
        " (Bypass 2: 668 s). See routes/thesis/alt/town2-g1.csv for a variant that matches",
    ]
    r.notes.append("Text and Table G-1 disagree. As described, Town 2 takes 700.6 s (avg 36.0 mph);"
                   " Table G-1 and Table 5-14 print 669 s (avg 37.7 mph), and Section 5.3 (line 1913)"
                   " says both routes of an iteration take the same time (Bypass 2 rebuilds to 668.2 s)."
                   " Table G-1's max elevation 64 m also contradicts the described 1.25 mi climb at 4 %"
                   " (80.5 m); 64.4 m is a 1.0 mi climb. A single change reproduces the time: a 35 mph"
                   " (not 30 mph) first leg gives 668.6 s -> 669 s and 37.7 mph. That variant (with the"
                   " climb shortened to 4.75-5.75 mi for the 64 m) is routes/thesis/alt/town2-g1.csv,"
                   " marked as a hypothesis. town2.csv keeps the text.")
    rs.append(r)

    # ---- Town 2, Table G-1 variant --------------------------------------------------------
    r = Route("town2-g1", "Town 2, variant reconciled with Table G-1 (HYPOTHESIS, not stated in the thesis)",
              "thesis/alt/town2-g1.csv")
    r.source.append("thesis Section 5.3 / Table G-1, line 1948 (Section 5.3.2 text: Town 2), changed to"
                    " match Table G-1 line 2827")
    (r.speed_to(mph(35), 1.0)
      .stop_at(mi(2.0), 1.0, idle=5)
      .speed_to(mph(45), 1.0)
      .stop_at(mi(4.0), 1.0, idle=2)
      .speed_to(mph(45), 1.0)
      .cruise_to(mi(4.75)).grade(4)
      .cruise_to(mi(5.75)).grade(-4)
      .cruise_to(mi(6.5)).grade(0)
      .stop_at(mi(7.0), 1.0).finish())
    add_g1(r, 2827, "7 669 7 37.7 45.0 4 64 1.0", 1968)
    r.assume += [
        "HYPOTHESIS: first leg cruises at 35 mph instead of the text's 30 mph, chosen only because"
        " it is the one-number change that reproduces Table G-1's 669 s and 37.7 mph",
        "HYPOTHESIS: climb +4 % from 4.75 mi (text: 4.5 mi) to the stated crest at 5.75 mi, then"
        " -4 % to 6.5 mi, so that the peak is 64.4 m as in Table G-1 (the climb's start or end is"
        " uncertain; Table G-1 fixes only its length, 1.0 mi)",
        "idle 5 s at the 2 mi stop and 2 s at the 4 mi stop (Table G-1: 7 s total)",
        "everything else as in town2.csv (stops at 2 and 4 mi, 45 mph, 1.0 m/s2 everywhere, end at 7 mi)",
    ]
    r.notes.append("Hypothesis file: matches every Table G-1 route column. Use town2.csv for the"
                   " route as the thesis describes it.")
    rs.append(r)

    # ---- Bypass 2 -------------------------------------------------------------------------
    r = Route("bypass2", "Bypass 2 (thesis Section 5.3.2, second iteration, bypass route)", "thesis/bypass2.csv")
    r.source.append("thesis Section 5.3 / Table G-1, line 1960 (Section 5.3.2 text: second bypass route)")
    (r.speed_to(mph(50), 2.5)
      .cruise_to(mi(6.0)).speed_to(mph(65), 1.5)
      .stop_at(mi(10.0), 1.5).finish())
    add_g1(r, 2828, "10 668 0 53.9 65.0 0 0 2.5", 1969)
    r.assume += [
        "the 50->65 mph acceleration (1.5 m/s2) STARTS at 6 mi, where the speed limit changes"
        " (ending it at 6 mi would give 667.0 s, not Table G-1's 668)",
        "grade 0 % throughout and no idle (Table G-1 max grade 0, idle 0)",
    ]
    rs.append(r)
    return rs


# --------------------------------------------------------------------------------------------
# Sensitivity routes, Section 5.2 / Appendix F
# --------------------------------------------------------------------------------------------
# Table F-1 (line 2434): name, distance mi, avg mph, max mph, time s, accel m/s2, grade %, grade length mi
F1 = """A 0.8 30 30 100 1.5 0 0
B 1.4 50 50 100 1.5 0 0
C 1.9 70 70 100 1.5 0 0
D 0.5 26.2 30 70 1.5 0 0
E 0.5 35.6 50 52 1.5 0 0
F 0.5 46.8 70 47 1.5 0 0
G 1.5 28.6 30 189 1.5 0 0
H 1.5 43.9 50 123 1.5 0 0
I 1.5 46.8 70 98 1.5 0 0
J 3 39 30 369 1.5 0 0
K 3 55.1 50 231 1.5 0 0
L 3 61.7 70 175 1.5 0 0
M 1.5 28.6 30 189 1.5 2% 0.7
N 1.5 43.9 50 123 1.5 2% 0.7
O 1.5 46.8 70 98 1.5 2% 0.7
P 1.5 28.6 30 189 1.5 4% 0.7
Q 1.5 43.9 50 123 1.5 4% 0.7
R 1.5 46.8 70 98 1.5 4% 0.7
S 0.03 11.18 22.37 10 1.0 0 0
T 0.05 16.78 33.55 10 1.5 0 0
U 0.08 27.96 55.92 10 2.5 0 0
V 0.06 15.66 31.32 14 1.0 0 0
W 0.09 23.49 46.98 14 1.5 0 0
X 0.15 39.15 78.29 14 2.5 0 0
Y 1.5 41.5 50.21 130 1.0 0 0
Z 1.5 41.5 46.49 130 1.5 0 0
AA 1.5 41.5 44.23 130 2.5 0 0
AB 1.5 51.4 76.06 105 1.0 0 0
AC 1.5 51.4 62.52 105 1.5 0 0
AD 1.5 51.4 56.95 105 2.5 0 0
AE 0.03 11.04 22.37 10 -1.0 0 0
AF 0.05 16.57 33.55 10 -1.5 0 0
AG 0.08 27.61 55.92 10 -2.5 0 0
AH 0.06 15.46 31.32 14 -1.0 0 0
AI 0.09 23.19 46.98 14 -1.5 0 0
AJ 0.15 38.66 78.29 14 -2.5 0 0"""
F1_FIRST_LINE = 2438  # row A; rows follow one per line

# BEV rows of the detail tables: table, line, name, distance mi, time s, avg mph, max mph,
# max grade %, max elevation m, max accel (decel for F-8) m/s2
FX = """F-2 2487 A 0.8 99 30.0 30.0 0 0 1.5
F-2 2488 B 1.4 100 50.0 50.0 0 0 1.5
F-2 2489 C 1.9 100 70.0 70.0 0 0 1.5
F-4 2522 D 0.5 70 26.2 30 0 0 1.5
F-4 2523 G 1.5 189 28.6 30 0 0 1.5
F-4 2524 J 3.0 369 29.3 30 0 0 1.5
F-4 2525 E 0.5 52 35.6 50 0 0 1.5
F-4 2526 H 1.5 123 43.9 50 0 0 1.5
F-4 2527 K 3.0 231 46.8 50 0 0 1.5
F-4 2528 F 0.5 47 39.0 70 0 0 1.5
F-4 2529 I 1.5 98 55.1 70 0 0 1.5
F-4 2530 L 3.0 175 61.7 70 0 0 1.5
F-6 2593 S 0.0 10 11.2 22.4 0 0 1.0
F-6 2594 T 0.0 10 16.8 33.6 0 0 1.5
F-6 2595 U 0.1 10 28.0 55.9 0 0 2.5
F-6 2596 V 0.1 14 15.7 31.3 0 0 1.0
F-6 2597 W 0.1 14 23.5 47.0 0 0 1.5
F-6 2598 X 0.2 14 39.1 78.3 0 0 2.5
F-8 2646 AE 0.03 10 11.0 22.4 0 0 -1.0
F-8 2647 AF 0.05 10 16.6 33.6 0 0 -1.5
F-8 2648 AG 0.08 10 27.6 55.9 0 0 -2.5
F-8 2649 AH 0.06 14 15.5 31.3 0 0 -1.0
F-8 2650 AI 0.09 14 23.2 47.0 0 0 -1.5
F-8 2651 AJ 0.15 14 38.7 78.3 0 0 -2.5
F-10 2702 M 1.5 189 28.6 30 2 11.3 1.5
F-10 2703 P 1.5 189 28.6 30 4 22.5 1.5
F-10 2705 N 1.5 123 43.9 50 2 11.3 1.5
F-10 2706 Q 1.5 123 43.9 50 4 22.5 1.5
F-10 2708 O 1.5 98 55.1 70 2 11.3 1.5
F-10 2709 R 1.5 98 55.1 70 4 22.5 1.5
F-12 2772 Y 1.5 130 41.54 50.21 0 0 1.0
F-12 2773 Z 1.5 130 41.54 46.49 0 0 1.5
F-12 2774 AA 1.5 130 41.54 44.23 0 0 2.5
F-12 2775 AB 1.5 105 51.43 76.06 0 0 1.0
F-12 2776 AC 1.5 105 51.43 62.52 0 0 1.5
F-12 2777 AD 1.5 105 51.43 56.95 0 0 2.5"""

STUDY = {  # name -> (section, text line, detail table)
    "velocity": ("5.2.1 Cruise Velocity", 1741, "F-2"),
    "distance": ("5.2.2 Distance Between Stops", 1769, "F-4"),
    "accel": ("5.2.3 Acceleration Rate", 1797, "F-6"),
    "decel": ("5.2.4 Deceleration Rate", 1823, "F-8"),
    "grade": ("5.2.5 Grade", 1851, "F-10"),
    "aggr": ("5.2.6 Driver Aggressiveness", 1881, "F-12"),
}


def sensitivity_routes():
    f1 = {}
    for i, line in enumerate(F1.splitlines()):
        p = line.split()
        f1[p[0]] = (F1_FIRST_LINE + i, p[1:])
    fx = {}
    for line in FX.splitlines():
        p = line.split()
        fx.setdefault(p[2], []).append((p[0], int(p[1]), p[3:]))

    rs = []

    def new(rid, study, title):
        sec, tline, _ = STUDY[study]
        r = Route(rid, f"{rid} ({title}; thesis Section {sec})", f"thesis/sensitivity/{rid}.csv")
        r.study = study
        fl, vals = f1[rid]
        r.source.append(f"thesis Section {sec}, line {tline}; Table F-1 row {rid}, line {fl}")
        for lab, key, val in zip(
                ["distance mi", "avg mph", "max mph", "time s", "accel m/s2", "grade %", "grade length mi"],
                ["dist_mi", "avg_mph", "vmax_mph", "time_s", "rate", "gmax", "glen_mi"], vals):
            r.thesis.append((lab, "F-1", fl, val, key, "win"))
        for tab, line, v in fx.get(rid, []):
            r.source.append(f"Table {tab} row {rid} (BEV; the Conv./PHEV rows repeat the route columns), line {line}")
            for lab, key, val in zip(
                    ["distance mi", "time s", "avg mph", "max mph", "max grade %", "max elevation m",
                     "max decel m/s2" if tab == "F-8" else "max accel m/s2"],
                    ["dist_mi", "time_s", "avg_mph", "vmax_mph", "gmax", "elev_max_m",
                     "amin" if tab == "F-8" else "amax"], v):
                r.thesis.append((lab, tab, line, val, key, "win"))
        rs.append(r)
        return r

    # 5.2.1 velocity: accelerate at 1.5 m/s2 from rest, then 100 s at constant speed
    for rid, v in (("A", 30), ("B", 50), ("C", 70)):
        r = new(rid, "velocity", f"{v} mph cruise for 100 s")
        r.speed_to(mph(v), 1.5)
        x0 = r.x
        r.cruise_for(100.0).finish()
        r.window, r.window_note = (x0, r.x), "the thesis reports only the 100 s cruise (line 1741)"
        r.assume += [
            "launch from rest at the Table F-1 rate of 1.5 m/s2 to the cruise speed; the thesis"
            " reports only the cruise, so the launch is outside thesis_window_m",
            "the route ends at the end of the 100 s cruise, still at cruise speed (no stop is described)",
            "no cruise before the launch, no idle, 0 % grade",
        ]
    # 5.2.2 distance: 1.5 m/s2 up to the cruise speed, 1.5 m/s2 down to a stop at the distance
    for rid, (d, v) in zip("DEFGHIJKL", [(0.5, 30), (0.5, 50), (0.5, 70), (1.5, 30), (1.5, 50),
                                          (1.5, 70), (3, 30), (3, 50), (3, 70)]):
        r = new(rid, "distance", f"{d} mi between stops at {v} mph")
        r.speed_to(mph(v), 1.5).stop_at(mi(d), 1.5).finish()
        r.assume += [
            "accelerate from rest at 1.5 m/s2, cruise, decelerate at 1.5 m/s2 to a stop exactly at"
            " the stated distance (line 1769); no idle at either end, 0 % grade",
        ]
        if rid in "GHI":
            r.assume.append("this route is also the 0 % case of the grade study (Table F-10)")
    # 5.2.5 grade: routes G/H/I with a 0.35 mi climb and 0.35 mi descent while cruising
    for rid, (v, g) in zip("MNOPQR", [(30, 2), (50, 2), (70, 2), (30, 4), (50, 4), (70, 4)]):
        r = new(rid, "grade", f"1.5 mi at {v} mph over a {g} % hill")
        (r.speed_to(mph(v), 1.5)
          .cruise_to(mi(0.4)).grade(g)
          .cruise_to(mi(0.75)).grade(-g)
          .cruise_to(mi(1.1)).grade(0)
          .stop_at(mi(1.5), 1.5).finish())
        r.assume += [
            "the route is the distance-study route of the same speed (1.5 mi, 1.5 m/s2 up and down;"
            " Table F-1 gives the same distance and time as G/H/I)",
            f"HILL POSITION NOT STATED: placed centred on the route, +{g} % from 0.40 to 0.75 mi and"
            f" -{g} % from 0.75 to 1.10 mi (0.35 mi each way, line 1851), entirely within the cruise"
            f" at every speed",
        ]
    # 5.2.3 acceleration: constant acceleration from rest for 10 s or 14 s
    for rid, (T, a) in zip("STUVWX", [(10, 1.0), (10, 1.5), (10, 2.5), (14, 1.0), (14, 1.5), (14, 2.5)]):
        r = new(rid, "accel", f"{a} m/s2 from rest for {T} s")
        r.speed_to(a * T, a).finish()
        r.assume += [
            f"one constant acceleration of {a} m/s2 from rest for {T} s; the route ends at"
            f" {fnum(a * T, 3)} m/s, still moving (line 1797); 0 % grade, no idle",
        ]
    # 5.2.4 deceleration: launch at 1.5 m/s2 to v0 = |a| T, then constant deceleration to rest in T s
    for rid, (T, a) in zip(["AE", "AF", "AG", "AH", "AI", "AJ"],
                           [(10, 1.0), (10, 1.5), (10, 2.5), (14, 1.0), (14, 1.5), (14, 2.5)]):
        r = new(rid, "decel", f"-{a} m/s2 to rest over {T} s")
        r.speed_to(a * T, 1.5)
        x0 = r.x
        r.speed_to(0.0, a).finish()
        r.window, r.window_note = (x0, r.x), "the thesis reports only the deceleration (line 1823)"
        r.assume += [
            f"launch from rest at 1.5 m/s2 to v0 = {a} m/s2 x {T} s = {fnum(a * T, 3)} m/s (line 1823);"
            " the launch is outside thesis_window_m",
            "NO CRUISE between launch and deceleration: the thesis says 'to a cruise velocity from"
            " which the vehicle will decelerate' but gives no cruise length; the reported window"
            " does not depend on it kinematically",
            "the deceleration ends at rest at the last node; 0 % grade, no idle",
        ]
    # 5.2.6 driver aggressiveness: 1.5 mi in T s with acceleration a, cruise v, deceleration a
    for rid, (T, a) in zip(["Y", "Z", "AA", "AB", "AC", "AD"],
                           [(130, 1.0), (130, 1.5), (130, 2.5), (105, 1.0), (105, 1.5), (105, 2.5)]):
        r = new(rid, "aggr", f"1.5 mi in {T} s with {a} m/s2")
        D = mi(1.5)
        # T = D/v + v/a  (accelerate and decelerate at a)  ->  v^2/a - T v + D = 0, smaller root
        v = a * (T - math.sqrt(T * T - 4.0 * D / a)) / 2.0
        r.speed_to(v, a).stop_at(D, a).finish()
        r.assume += [
            f"the cruise speed is solved from the stated distance and time: T = D/v + v/a with the"
            f" deceleration equal to the acceleration, v = {fnum(v, 4)} m/s = {fnum(v / MPH_MPS, 3)} mph"
            f" (Table F-12 prints the max speed to 0.01 mph; the equal-rate deceleration is not stated,"
            f" but with it all six printed max speeds are reproduced)",
            "start and end at rest, 0 % grade, no idle",
        ]
    order = ["A", "B", "C", "D", "E", "F", "G", "H", "I", "J", "K", "L", "M", "N", "O", "P", "Q",
             "R", "S", "T", "U", "V", "W", "X", "Y", "Z", "AA", "AB", "AC", "AD", "AE", "AF", "AG",
             "AH", "AI", "AJ"]
    rs.sort(key=lambda r: order.index(r.rid))
    return rs


def our_value(r, key, st, sw):
    s = sw if sw is not None else st
    if key == "rate":
        return sw["amin"] if r.study == "decel" else st["amax"]
    if key == "glen_mi":
        return 0.7 if st["gmax"] else 0.0
    if key in ("amax",):
        return st["amax"]
    if key in ("gmax", "elev_max_m"):
        return st[key]
    return s[key]


# --------------------------------------------------------------------------------------------
# README
# --------------------------------------------------------------------------------------------
README_HEAD = """# Bundled route data

Generated by `python3 routes/tools/make_routes.py` (Python 3 standard library only). Edit the
script, not the CSV files or this README, and re-run it; it rewrites every file listed here and
recomputes the check tables below from the files it wrote.

```
routes/cycles/        EPA drive schedules, time form (copies)
routes/thesis/        the example routes of thesis Section 5.3 (Town 1, Bypass 1, Town 2, Bypass 2)
routes/thesis/alt/    town2-g1.csv: a Town 2 variant reconciled with Table G-1 (hypothesis)
routes/thesis/sensitivity/  the 36 routes A..AJ of thesis Section 5.2 / Table F-1
routes/demo/          the page's default demo: three invented ways across one town (its README.md; make_demo.py)
routes/tools/         make_routes.py, make_demo.py
```

"The thesis" is Tamaro, *Vehicle Powertrain Model to Predict Energy Consumption for Ecorouting
Purposes* (Virginia Tech). Line numbers refer to the plain-text copy the project keeps
(`/work/shared/seed/000_09605dd37e97d481.txt`).

## Provenance

* **EPA schedules** (`routes/cycles/`): US EPA chassis-dynamometer driving schedules (40 CFR
  Part 86 / Part 600 Appendix I), US federal government works in the public domain. Copied
  digit for digit from `/work/shared/reference/cycles/` (see its `SOURCE.md`: taken from NREL
  FASTSim's resources; speeds in m/s as FASTSim stores them, UDDS and HWFET with FASTSim's
  0.447047253 mph->m/s factor, the US06 parts with the exact 0.44704). The only change is two
  leading `# name:` / `# source:` comment lines.
* **Thesis routes** (`routes/thesis/`): the thesis publishes no route files, only descriptions
  (Section 5.2 text, Section 5.3 text) and summary tables (Table F-1, Tables F-2/F-4/F-6/F-8/
  F-10/F-12, Table G-1, Tables 5-13/5-14). Every file here is **rebuilt** from those, with the
  thesis line numbers in its `# source:` lines and every choice the thesis leaves open in its
  `# assumption:` lines. mph and miles are converted exactly (1 mph = 0.44704 m/s,
  1 mi = 1609.344 m).

## File formats

Both forms: UTF-8 CSV, `,` separated, `.` decimal point, SI units. Lines starting with `#`
before the header are comments (name, source, assumptions). No comments after the header.

**Time form** (`routes/cycles/`): header `time_s,speed_mps`, one row per second as published.
Thesis Section 3.1.5 (line 384) converts such a schedule to nodes by assuming constant
acceleration between samples: `x_(k+1) = x_k + (v_k + v_(k+1))/2 * dt`, and a run of samples at
speed 0 becomes one node with `idle_s` = the run's duration.

**Node form** (`routes/thesis/`): header `distance_m,speed_mps,grade_pct,idle_s`, one row per
node, distance strictly increasing from 0, first node at speed 0.

| column | meaning |
|---|---|
| `distance_m` | distance from the origin, like a mile marker (thesis 3.1.1) |
| `speed_mps` | the speed the vehicle has **at this node**. Consecutive nodes a, b are joined by constant acceleration `a = (vb^2 - va^2) / (2 (xb - xa))` (Eq 3-1), taking `dt = 2 (xb - xa) / (va + vb)` (Eq 3-3/3-5). The thesis' "target velocity" of a node is the speed to reach by the *next* node (3.1.2, line 352), i.e. this column shifted by one row. |
| `grade_pct` | average grade, percent (rise/run x 100, positive uphill), of the segment **from this node to the next one**. Decision from thesis 3.1.3 (line 358): "Average grade is the average slope during the entire segment to come." The last node starts no segment; its grade is written 0 and is unused. |
| `idle_s` | seconds the vehicle stands at this node before moving on (thesis 3.1.4); only at nodes with speed 0. Counted in the route's time. |

Elevation, where quoted, is `sum(grade_pct / 100 * dx)` over the segments (small-angle form;
`dx * sin(atan(grade_pct / 100))` differs by less than 0.1 % at 4 %).

Routes of the sensitivity study whose reported results cover only part of the route carry a
comment `# thesis_window_m: x_from,x_to`: the distances (equal to node distances in the file)
bounding the part the thesis reports (velocity study: the 100 s cruise; deceleration study: the
deceleration). Some sensitivity routes end while still moving (velocity and acceleration
studies), exactly as described in the thesis.

### Node density

Each file lists its **breakpoints** in the header (the nodes where the described profile
changes acceleration or grade, or stops; constant acceleration between consecutive ones). The
data rows subdivide every phase into equal-time steps of at most 1 s, with the sub-nodes on the
exact constant-acceleration profile, so every sub-segment keeps the phase's acceleration and
the totals do not change. Reason: the thesis' model is not invariant to node spacing, and the
thesis appears to have run at about one node per second (its route files are not published):
the transmission upshifts at most one gear per node
and averages the throttle of the two previous nodes (3.3.6.2), the PHEV mode logic counts an
8 s delay (Section 5.2.3, line 1819, reports "8 seconds in CD mode and 6 seconds in Engine Efficiency
Mode" within a single 14 s constant acceleration), Eq 3-19's RMS speed `sqrt((va^2+vb^2)/2)` is
only close for short segments (one 0-30 mph segment would overstate aero drag by 50 %), and
Table F-6 reports the conventional Camaro reaching 3rd-5th gear within one 10-14 s constant
acceleration. `python3 routes/tools/make_routes.py --max-step-s 0` writes the breakpoints only.

### Check method

The tables below are computed by the script from the files as written (re-read from disk):
distance `x_last - x_first`; time `sum(2 dx / (va + vb)) + sum(idle_s)`; average speed
`distance / time` (idle included, as the thesis' averages are); max acceleration over segments;
max elevation. A thesis value is marked **ok** when the rebuilt value, rounded to the digits the
thesis prints, equals it, else **DIFF**.
"""


def table_md(headers, rows):
    out = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def fmt_key(key, v):
    if key in ("dist_mi",):
        return fnum(v, 4)
    if key in ("time_s", "idle_s"):
        return fnum(v, 2)
    if key in ("avg_mph", "vmax_mph"):
        return fnum(v, 3)
    if key in ("elev_max_m",):
        return fnum(v, 2)
    return fnum(v, 3)


def route_report(r, nodes):
    st = stats(nodes)
    sw = stats(nodes, *r.window) if r.window else None
    checks = []
    for lab, tab, line, val, key, scope in r.thesis:
        ours = our_value(r, key, st, sw)
        checks.append((lab, tab, line, val, ours, compare(val, ours), key))
    return st, sw, checks


def write_readme(root, examples, sens, max_step):
    parts = [README_HEAD]

    # cycles
    parts.append("## Drive cycles (`routes/cycles/`)\n")
    rows = []
    for dest, sfile, name in CYCLES:
        p = os.path.join(root, "cycles", dest)
        if not os.path.exists(p):
            rows.append((dest, sfile, "missing", "", "", "", ""))
            continue
        c = cycle_stats(p)
        rows.append((f"`{dest}`", f"`{sfile}`", name, c["rows"], fnum(c["dur"], 1),
                     f"{fnum(c['dist_m'], 1)} m = {fnum(c['dist_m'] / MI_M, 3)} mi", fnum(c["idle"], 1)))
    parts.append(table_md(["file", "copied from", "schedule", "rows", "duration s",
                           "distance (trapezoid)", "idle s (steps with v = 0 at both ends)"], rows))
    parts.append("""
**US06 has a city part in two pieces**: `us06_city_1` (t = 0..129 s, 1.279 mi) before the
highway part and `us06_city_2` (t = 495..600 s, 0.493 mi) after it. `us06-city.csv` is
`us06_city_1` only, as the project asked; `us06-city-2.csv` is the second piece, added so the
thesis' "US06 City" can be assembled. The thesis never says which it means, but its numbers do:
Appendix E runs "US06 City (x2)" and "US06 Hwy (x2)", and dividing energy by energy per mile
gives the distance driven, e.g. Table E-1 (line 2318) BEV 7886 kJ / 619 Wh/mi = 3.54 mi, Table
E-2 (line 2345) conventional 28486 kJ / 2235 Wh/mi = 3.54 mi, i.e. **1.77 mi per pass =
city_1 + city_2 (1.279 + 0.493 = 1.772 mi)**, not city_1 alone (1.279 mi); the same check gives
20310 kJ / 452 Wh/mi (line 2321) = 12.48 mi = 2 x 6.24 mi for the highway part (`us06_highway`, 6.236 mi).
So to reproduce the thesis' US06 City runs, drive `us06-city.csv` then `us06-city-2.csv` (each
pass), not `us06-city.csv` alone.
""")

    # example routes
    parts.append("## Example routes, thesis Section 5.3 (`routes/thesis/`)\n")
    parts.append("Text: Section 5.3.1 lines 1917 (Town 1) and 1929 (Bypass 1), Section 5.3.2 lines"
                 " 1948 (Town 2) and 1960 (Bypass 2); numbers: Table G-1 lines 2825-2828, Tables"
                 " 5-13 (line 1937) and 5-14 (line 1968). Per-route assumptions are in each file's"
                 " header.\n")
    summary = []
    detail = []
    for r in examples:
        nodes = read_nodes(os.path.join(root, r.path))
        st, sw, checks = route_report(r, nodes)
        summary.append((f"`{r.path}`", st["n"], fnum(st["dist_m"], 3), fnum(st["dist_mi"], 4),
                        fnum(st["time_s"], 2), fnum(st["idle_s"], 1), fnum(st["avg_mph"], 2),
                        fnum(st["vmax_mph"], 1), fnum(st["amax"], 3), fnum(st["elev_max_m"], 2),
                        "; ".join(f"{c[0]} {c[3]}" for c in checks[:4])))
        detail.append((r, checks))
    parts.append(table_md(["file", "nodes", "distance m", "mi", "time s (kinematic, incl. idle)",
                           "idle s", "avg mph", "max mph", "max accel m/s2", "max elev m",
                           "thesis (Table G-1)"], summary))
    parts.append("\nColumn by column against Table G-1 (BEV row; the Conv. and Hybrid rows print"
                 " the same route columns):\n")
    rows = []
    for r, checks in detail:
        for lab, tab, line, val, ours, ok, key in checks:
            rows.append((r.rid, lab, f"{tab} l.{line}", val, fmt_key(key, ours), "ok" if ok else "**DIFF**"))
    parts.append(table_md(["route", "quantity", "thesis", "stated", "rebuilt", ""], rows))
    parts.append("\nDifferences and decisions:\n")
    for r in examples:
        for n in r.notes:
            parts.append(f"* **{r.rid}**: {n}")
        for a in r.assume:
            parts.append(f"* {r.rid}: {a}")
    parts.append("")

    # sensitivity
    parts.append("## Sensitivity routes, thesis Section 5.2 (`routes/thesis/sensitivity/`)\n")
    parts.append("""Rebuilt from Section 5.2 (lines 1741-1881) and Table F-1 (line 2434), checked
against the BEV rows of the detail tables (the Conv./PHEV rows print the same route columns).
Where the thesis reports only part of a route ("window", see `thesis_window_m`), the window is
compared; the whole-file values are listed too. Table F-1's "Total Distance" for the
deceleration routes and its "Avg Velocity" are compared like the rest.
""")
    for study in ["velocity", "distance", "accel", "decel", "grade", "aggr"]:
        sec, tline, tab = STUDY[study]
        group = [r for r in sens if r.study == study]
        parts.append(f"### {sec} (text line {tline}; Table {tab})\n")
        rows = []
        diffs = []
        for r in group:
            nodes = read_nodes(os.path.join(root, r.path))
            st, sw, checks = route_report(r, nodes)
            w = sw or st
            f1 = {c[6]: c[3] for c in checks if c[1] == "F-1"}
            fx_ = {c[6]: c[3] for c in checks if c[1] != "F-1"}
            rows.append((r.rid, st["n"], fnum(st["dist_m"], 2), fnum(st["time_s"], 2),
                         fnum(w["dist_m"], 2) if sw else "=", fnum(w["dist_mi"], 4),
                         fnum(w["time_s"], 2), fnum(w["avg_mph"], 2), fnum(w["vmax_mph"], 2),
                         fnum(st["amax"], 2) if r.study != "decel" else fnum(w["amin"], 2),
                         fnum(st["elev_max_m"], 2),
                         f"{f1.get('dist_mi')} / {f1.get('time_s')} / {f1.get('avg_mph')} / {f1.get('vmax_mph')}",
                         f"{fx_.get('dist_mi', '')} / {fx_.get('time_s', '')} / {fx_.get('avg_mph', '')}"
                         f" / {fx_.get('vmax_mph', '')} / {fx_.get('elev_max_m', '')}"))
            for lab, tabx, line, val, ours, ok, key in checks:
                if not ok:
                    diffs.append(f"* {r.rid}: {lab} Table {tabx} line {line} states {val},"
                                 f" rebuilt {fmt_key(key, ours)}")
        parts.append(table_md(
            ["route", "nodes", "file m", "file s", "window m", "window mi", "window s",
             "avg mph", "max mph", "accel m/s2" if study != "decel" else "decel m/s2", "max elev m",
             "F-1: mi / s / avg / max", f"{tab}: mi / s / avg / max / elev m"], rows))
        parts.append("")
        if diffs:
            parts.append("Differences (rebuilt value, rounded as printed, differs from the thesis):\n")
            parts += diffs
        else:
            parts.append("No differences: every printed value is reproduced.")
        parts.append("")
        parts.append(SENS_NOTES[study])
        parts.append("")
    parts.append("""## Regenerating

```
python3 routes/tools/make_routes.py                 # default: 1 s max step, copies cycles if
                                                    # /work/shared/reference/cycles exists
python3 routes/tools/make_routes.py --max-step-s 0  # breakpoints only
python3 routes/tools/make_routes.py --cycles-src DIR
```
""")
    with open(os.path.join(root, "README.md"), "w") as f:
        f.write("\n".join(parts))


SENS_NOTES = {
    "velocity": """Decisions: launch from rest at 1.5 m/s2 (Table F-1's rate) to the cruise speed, then 100 s of
cruise; the route ends at cruise speed. The thesis reports only the cruise (window). Table F-2
prints 99 s for route A (100 s for B and C, and Table F-1 says 100 s for all three); the rebuild
uses 100 s for all, as the text says ("evaluated for 100 seconds").""",
    "distance": """Decisions: 1.5 m/s2 from rest to the cruise speed, cruise, 1.5 m/s2 to a stop exactly at the
distance; no idle. Table F-1's "Avg Velocity" column for F, I, J, K (46.8, 46.8, 39, 55.1) is
inconsistent with Table F-4 (39.0, 55.1, 29.3, 46.8) and with its own distance/time; Table F-4
agrees with the kinematics. The 0.5 mi routes at 30 and 50 mph (D, E) rebuild about 1 s
shorter than Table F-1/F-4 print (68.9 s vs 70, 50.9 s vs 52) and 0.1-0.4 mph slower than F-4's
average speeds; no reading of the text reproduces those, while the 1.5 and 3 mi routes match.
The thesis' own columns disagree there too: 0.5 mi / 70 s = 25.7 mph, not 26.2; 0.5 mi / 52 s
= 34.6 mph, not 35.6 (its averages imply 68.7 s and 50.6 s).""",
    "accel": """Decisions: one constant acceleration from rest for 10 s or 14 s, ending while moving. Table F-6
prints distances to 0.1 mi only (0.0/0.1/0.2), Table F-1 to 0.01 mi.""",
    "decel": """Decisions: launch at 1.5 m/s2 to v0 = |a| x T, then decelerate at |a| for T s to rest; no cruise
between (unstated). Window = the deceleration. Tables F-1/F-8 print average speeds about
1.3 % below the kinematic value v0/2 for all six routes (e.g. AE 11.04 mph vs 11.18 mph; ratio
0.987-0.988 in every row, independent of T and |a|); distances, times and max speeds match. The
rebuild keeps the stated rates and durations, which fix v0/2 exactly; the thesis' average is
unexplained.""",
    "grade": """Decisions: the distance-study route of the same speed (1.5 mi, 1.5 m/s2 up and down) with a
hill of +g % for 0.35 mi then -g % for 0.35 mi. The hill's POSITION is not stated: it is centred
on the route (0.40-0.75-1.10 mi), which lies inside the cruise at 30, 50 and 70 mph. Max
elevation 0.35 mi x g % = 11.27 m (2 %) and 22.53 m (4 %), as Table F-10 prints. Table F-1's
average speed for O and R (46.8 mph) repeats its error for I; Table F-10 prints 55.1 mph.""",
    "aggr": """Decisions: accelerate at a, cruise at v, decelerate at a, 1.5 mi in T s; v solved from
T = D/v + v/a. The equal deceleration is not stated but reproduces all six of Table F-12's
max speeds to 0.01 mph. Table F-1 prints the averages to 0.1 mph (41.5, 51.4), Table F-12 to
0.01 mph (41.54, 51.43).""",
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cycles-src", default="/work/shared/reference/cycles")
    ap.add_argument("--max-step-s", type=float, default=1.0)
    args = ap.parse_args()
    root = ROUTES
    copy_cycles(args.cycles_src, root)
    ex = example_routes()
    se = sensitivity_routes()
    for r in ex + se:
        write_route(r, args.max_step_s, root)
    write_readme(root, ex, se, args.max_step_s)
    print(f"wrote {len(ex)} example routes, {len(se)} sensitivity routes, README.md under {root}")


if __name__ == "__main__":
    main()
