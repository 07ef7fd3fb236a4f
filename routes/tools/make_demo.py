#!/usr/bin/env python3
"""Regenerate the page's default demo routes (Python 3 standard library only).

    python3 routes/tools/make_demo.py [--out DIR] [--max-step-s S]

Writes routes/demo/*.csv and routes/demo/README.md (relative to the repository root). The
routes are invented, not measured: two ways across the same made-up town of about 25,000
people, from a house on the west side to a supermarket on the east side, drawn as the speed
limits, traffic lights and hills a driver would meet there. Every number is a round,
plausible value (European urban limits of 50 and 30 km/h, a 100 km/h dual-carriageway
ring road, gentle starts of about 1 m/s2, waits at red lights of 10-30 s, a hill of 5 % as
old town centres on a hill have). They are meant to show, honestly, the trade-off every
driver meets: the short way through the centre is slow and stop-and-go, the ring road is
longer but fast and steady.

The routes use the node form of routes/README.md and its builder (make_routes.Route: exact
breakpoints with constant acceleration between them, each phase subdivided into equal-time
steps of at most 1 s).
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from make_routes import HEADER, Route, describe_bp, fnum, refine, stats  # noqa: E402

ROUTES = os.path.dirname(HERE)


def kmh(v):
    return v / 3.6


def km(d):
    return d * 1000.0


# Driving style, the same on every route: a calm driver.
ACC = 1.0    # m/s2, pulling away and speeding up (a calm start; the EPA UDDS peaks at 1.5)
DEC = 1.2    # m/s2, braking for a light or a junction
RAMP = 0.9   # m/s2, on a slip road (a full car, no hurry)
SOURCE = ("invented for the page's demo by routes/tools/make_demo.py; not a measured or published"
          " route (see routes/demo/README.md)")
STYLE = f"every start and speed-up at {ACC} m/s2 (slip roads {RAMP} m/s2), every stop at {DEC} m/s2; constant speed between"


def start(r):
    """The way out of the estate, the same on every route: a red light 0.7 km on (20 s)."""
    return r.speed_to(kmh(50), ACC).stop_at(km(0.7), DEC, idle=20).speed_to(kmh(50), ACC)


def through_centre():
    r = Route("centre", "Through the centre", "demo/centre.csv")
    start(r)
    (r.stop_at(km(1.5), DEC, idle=15)       # light
      .speed_to(kmh(50), ACC)
      .stop_at(km(2.2), DEC, idle=25)       # light at the foot of the old town hill
      .speed_to(kmh(30), ACC).grade(7)      # up the hill, 30 km/h zone
      .cruise_to(km(3.2)).grade(0)
      .stop_at(km(3.4), DEC, idle=10)       # light at the market square, on top
      .speed_to(kmh(30), ACC)
      .cruise_to(km(3.6)).grade(-7)         # down the other side
      .cruise_to(km(4.6)).grade(0)
      .stop_at(km(4.8), DEC, idle=20)       # light at the bottom of the hill
      .speed_to(kmh(50), ACC)
      .stop_at(km(5.6), DEC, idle=15)       # pedestrian crossing
      .speed_to(kmh(50), ACC)
      .stop_at(km(6.4), DEC, idle=30)       # light at the retail park junction
      .speed_to(kmh(50), ACC)
      .stop_at(km(7.2), DEC, idle=10)       # light at the supermarket entrance
      .speed_to(kmh(30), ACC)
      .stop_at(km(7.4), DEC).finish())      # car park
    r.source.append(SOURCE)
    r.assume += [
        "7.4 km, the shortest way: 50 km/h streets, then a 30 km/h zone over the old town on its"
        " hill (+7 % for 1.0 km up to the market square, 0.4 km level on top, -7 % for 1.0 km down"
        " the other side: 70 m up and down), then 50 km/h streets again; 8 red lights on the way"
        " (waits of 10-30 s, 145 s in all) and the car park at the end",
        STYLE,
    ]
    return r


def bypass(r, limit_kmh, length_km, way):
    """Out of the estate to the junction (1.3 km), the slip road up to `limit_kmh`, `length_km` of
    level road at that speed (including the slip roads), the exit slip road down to 50 km/h and
    1.5 km of streets with two red lights to the car park (the centre route's last light)."""
    start(r).cruise_to(km(1.3)).speed_to(kmh(limit_kmh), RAMP)
    a = r.x
    v = kmh(limit_kmh)
    r.cruise_to(a + km(length_km) - (v * v - kmh(50) ** 2) / (2 * DEC)).speed_to(kmh(50), DEC)
    b = r.x
    (r.stop_at(b + km(0.6), DEC, idle=20)   # light at the end of the slip road
      .speed_to(kmh(50), ACC)
      .stop_at(b + km(1.3), DEC, idle=10)   # light at the supermarket entrance (the same one)
      .speed_to(kmh(30), ACC)
      .stop_at(b + km(1.5), DEC).finish())  # car park
    r.source.append(SOURCE)
    r.assume += [
        f"{fnum(r.x / 1000, 1)} km: 1.3 km of 50 km/h streets with one red light (the centre route's"
        f" first), the slip road up to {limit_kmh} km/h, {way}, the exit slip road down to 50 km/h,"
        " then 1.5 km of 50 km/h streets with two red lights (waits of 20 and 10 s; the second is"
        " the centre route's last) and the car park",
        STYLE,
    ]
    return r


def ring_road():
    return bypass(Route("ring-road", "Ring road", "demo/ring-road.csv"), 70, 7.0,
                  "7 km of level ring road (with its slip roads) at a steady 70 km/h round the foot of the hill, along the river")


def motorway():
    return bypass(Route("motorway", "Motorway", "demo/motorway.csv"), 120, 9.0,
                  "9 km of level motorway (with its slip roads) at a steady 120 km/h, from the junction west"
                  " of the town to the one east of it")


ROUTE_LIST = (through_centre, ring_road, motorway)


def write(r, max_step, root):
    nodes = refine(r.bp, max_step)
    path = os.path.join(root, r.path)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    st = stats(nodes)
    head = [f"# name: {r.name}"]
    head += [f"# source: {s}" for s in r.source]
    head.append("# format: the node form of routes/README.md (speed at the node; grade of the segment to"
                " come; idle at the node before departing)")
    head.append(f"# nodes: the breakpoints below, each phase subdivided into equal-time steps of at most"
                f" {fnum(max_step)} s (regenerate: python3 routes/tools/make_demo.py)")
    head.append("# breakpoints (constant acceleration between consecutive ones):")
    head += describe_bp(r.bp)
    for a in r.assume:
        head.append(f"# assumption: {a}")
    head.append(f"# kinematics: {fnum(st['dist_m'], 3)} m, {fnum(st['time_s'], 3)} s incl."
                f" {fnum(st['idle_s'], 3)} s idle, avg {fnum(st['avg_mph'] * 1.609344, 3)} km/h,"
                f" climb {fnum(max(0.0, st['elev_max_m']), 1)} m, {st['n']} nodes")
    with open(path, "w") as f:
        f.write("\n".join(head) + "\n" + HEADER + "\n")
        for x, v, g, il in nodes:
            f.write(f"{fnum(x)},{fnum(v)},{fnum(g, 3)},{fnum(il, 3)}\n")
    return path, st


VEHICLES = ["camaro-bev", "leaf-2013", "i3-2014", "camaro-phev", "insight-2010", "volt-2012",
            "camaro-conv", "fusion-2012", "chrysler300-2012", "sonata-2013", "camry-2018"]


def winner_table(cli, paths):
    """The winner per preset at weights 0, 0.5 and 1 (energy objective, default form), from the
    command line's `rank`; and each route's energy."""
    import json
    import subprocess
    rows = []
    for v in VEHICLES:
        cells = []
        for w in ("0", "0.5", "1"):
            out = json.loads(subprocess.run([cli, "rank", "--vehicle", v, "--weight", w, "--json", *paths],
                                            capture_output=True, text=True, check=True).stdout)
            rk = out["ranking"]
            cells.append(f"{rk[0]['route']} (by {rk[1]['score'] - rk[0]['score']:.3f})")
        by_file = {x["file"]: x for x in out["ranking"]}
        rows.append([f"`{v}`"] + cells + [" / ".join(f"{by_file[p]['energy_kj'] / 1000:.2f}" for p in paths)])
    return rows


def readme(routes, stats_by_id, table):
    lines = [
        "# The page's demo routes",
        "",
        "Generated by `python3 routes/tools/make_demo.py --table target/release/ecoroute` (Python 3",
        "standard library; the table below comes from the command line's `rank`). Edit the script, not",
        "these files, and re-run it.",
        "",
        "**Invented, not measured.** Three ways across the same made-up town, from a house on the west",
        "side to a supermarket on the east side, drawn as the speed limits, red lights and hills a",
        "driver would meet there, with round, plausible numbers: 50 and 30 km/h town streets, an old",
        "town centre on a hill with 7 % streets, a 70 km/h ring road round the foot of the hill and a",
        "120 km/h motorway, a calm driver (1.0 m/s2 starts, 0.9 m/s2 on slip roads, 1.2 m/s2 stops),",
        "waits of 10-30 s at red lights. All three share the first and the last red light, start and",
        "end at the same height, and use the node form of `routes/README.md` (breakpoints with constant",
        "acceleration between them, subdivided into steps of at most 1 s by `make_routes.py`'s builder).",
        "",
        "They are the comparison the page opens with, chosen so that the answer depends on the car and",
        "on the time-versus-energy slider, for physical reasons the model has:",
        "",
        "* **Through the centre** is the shortest but slowest: stop and go and over the hill. An",
        "  electric car gets much of its braking and most of the descent back (regenerative braking)",
        "  and is efficient at low speed; a petrol car loses all of it in its brakes, idles at the red",
        "  lights and runs its engine at poor part load.",
        "* **Ring road** is longer but steady at 70 km/h: a petrol engine's best ground.",
        "* **Motorway** is the longest and the fastest; at 120 km/h the air drag costs every car dearly.",
        "",
        "| file | route | distance | time (incl. idle) | idle | average speed | climb | nodes |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in routes:
        st = stats_by_id[r.rid]
        lines.append(f"| `demo/{os.path.basename(r.path)}` | {r.name} | {st['dist_m'] / 1000:.2f} km |"
                     f" {st['time_s'] / 60:.1f} min | {st['idle_s']:.0f} s | {st['avg_mph'] * 1.609344:.1f} km/h |"
                     f" {max(0.0, st['elev_max_m']):.0f} m | {st['n']} |")
    lines += ["", "Each file's header lists its breakpoints and what each stretch stands for."]
    if table:
        lines += [
            "",
            "## Which route wins (model: default form, objective: energy)",
            "",
            "The best route per bundled vehicle with the slider at 0 (fastest), 0.5 (the page's default)",
            "and 1 (least energy); in brackets the runner-up's score minus the winner's (`rank`'s",
            "score: 0.1 = 10 % worse in the weighted mix). Energy in MJ: centre / ring road / motorway.",
            "",
            "| vehicle | weight 0 | weight 0.5 | weight 1 | energy MJ |",
            "|---|---|---|---|---|",
        ]
        lines += ["| " + " | ".join(row) + " |" for row in table]
        lines += ["", "A margin below 0.01 is a toss-up: there the two routes are within 1 % for that car."]
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=ROUTES, help="the routes/ directory to write into")
    ap.add_argument("--max-step-s", type=float, default=1.0)
    ap.add_argument("--table", metavar="CLI", help="the ecoroute command, to write the winner table")
    args = ap.parse_args()
    routes = [make() for make in ROUTE_LIST]
    stats_by_id, paths = {}, []
    for r in routes:
        path, st = write(r, args.max_step_s, args.out)
        stats_by_id[r.rid] = st
        paths.append(path)
        print(f"{path}: {st['dist_m']:.0f} m, {st['time_s']:.1f} s ({st['idle_s']:.0f} s idle),"
              f" avg {st['avg_mph'] * 1.609344:.1f} km/h, {st['n']} nodes")
    table = winner_table(args.table, paths) if args.table else None
    with open(os.path.join(args.out, "demo", "README.md"), "w") as f:
        f.write(readme(routes, stats_by_id, table))


if __name__ == "__main__":
    main()
