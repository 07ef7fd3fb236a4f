#!/usr/bin/env python3
"""Rebuilds routes/networks/denver.json from the downtown Denver example that
the RouteE Compass wheel ships (routes/networks/SOURCE.md).

    pip install nrel-routee-compass==0.18.0
    python3 routes/tools/make_network.py

The compact file ("ecoroute-network/1", read by crates/io/src/network.rs):

    vertices: [lon, lat, stop]   stop 1 where OSM tags the node
                                 traffic_signals or stop
    edges:    [from, to, length_m, speed_kph, grade, class, heading_start_deg,
               heading_end_deg, geometry]
      grade    rise over run (decimal), as Compass stores it
      class    index into `classes` (OSM highway tag; a list such as
               "['secondary', 'primary']" keeps its first entry)
      headings compass bearings of the geometry's first and last piece
      geometry interior points after Douglas–Peucker at 1.5 m, as integer
               micro-degree steps (dlon, dlat, ...) from the from-vertex

Standard library only (gzip, csv, json).
"""
import csv, gzip, io, json, math, os, sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "routes", "networks", "denver.json")
TOLERANCE_M = 1.5


def dataset():
    try:
        import nrel.routee.compass as c
    except ImportError:
        sys.exit("make_network: pip install nrel-routee-compass==0.18.0 first")
    return os.path.join(os.path.dirname(c.__file__), "resources", "downtown_denver_example")


def rows(d, name):
    with gzip.open(os.path.join(d, name), "rt", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def lines(d, name):
    with gzip.open(os.path.join(d, name), "rt", encoding="utf-8") as f:
        return [l.rstrip("\n") for l in f]


def xy(lon, lat, lat0):
    """Local metres (equirectangular about lat0)."""
    r = 6371008.8
    return math.radians(lon) * r * math.cos(math.radians(lat0)), math.radians(lat) * r


def bearing(a, b):
    """Compass bearing from a to b (lon, lat), degrees 0..360."""
    lat0 = (a[1] + b[1]) / 2
    (x0, y0), (x1, y1) = xy(*a, lat0), xy(*b, lat0)
    return math.degrees(math.atan2(x1 - x0, y1 - y0)) % 360


def simplify(pts, tol):
    """Douglas–Peucker in local metres; keeps the ends."""
    if len(pts) < 3:
        return pts
    lat0 = pts[0][1]
    p = [xy(*q, lat0) for q in pts]
    keep = [False] * len(pts)
    keep[0] = keep[-1] = True
    stack = [(0, len(pts) - 1)]
    while stack:
        i, j = stack.pop()
        (ax, ay), (bx, by) = p[i], p[j]
        dx, dy = bx - ax, by - ay
        n = math.hypot(dx, dy)
        best, k = -1.0, -1
        for m in range(i + 1, j):
            px, py = p[m]
            d = abs(dx * (py - ay) - dy * (px - ax)) / n if n > 0 else math.hypot(px - ax, py - ay)
            if d > best:
                best, k = d, m
        if best > tol:
            keep[k] = True
            stack += [(i, k), (k, j)]
    return [q for q, f in zip(pts, keep) if f]


def linestring(wkt):
    inner = wkt.strip()
    assert inner.startswith("LINESTRING (") and inner.endswith(")"), wkt[:40]
    return [tuple(float(v) for v in pair.split()) for pair in inner[len("LINESTRING ("):-1].split(",")]


def main():
    d = dataset()
    verts = rows(d, "vertices-compass.csv.gz")
    tags = {int(r["vertex_id"]): r["highway"] for r in rows(d, "vertices-complete.csv.gz")}
    edges = rows(d, "edges-compass.csv.gz")
    grade = lines(d, "edges-grade-enumerated.txt.gz")
    speed = lines(d, "edges-posted-speed-enumerated.txt.gz")
    klass = lines(d, "edges-road-class-enumerated.txt.gz")
    geom = lines(d, "edges-geometries-enumerated.txt.gz")
    assert len(edges) == len(grade) == len(speed) == len(klass) == len(geom)
    vout = []
    for i, r in enumerate(verts):
        assert int(r["vertex_id"]) == i
        vout.append([round(float(r["x"]), 7), round(float(r["y"]), 7), 1 if tags.get(i) in ("traffic_signals", "stop") else 0])
    classes, eout = [], []
    for i, r in enumerate(edges):
        assert int(r["edge_id"]) == i
        c = klass[i].strip("\"[]").replace("'", "").split(",")[0].strip()
        if c not in classes:
            classes.append(c)
        pts = linestring(geom[i])
        h0, h1 = bearing(pts[0], pts[1]), bearing(pts[-2], pts[-1])
        s = simplify(pts, TOLERANCE_M)
        u = vout[int(r["src_vertex_id"])]
        steps, prev = [], (round(u[0] * 1e6), round(u[1] * 1e6))
        for q in s[1:-1]:
            cur = (round(q[0] * 1e6), round(q[1] * 1e6))
            steps += [cur[0] - prev[0], cur[1] - prev[1]]
            prev = cur
        eout.append([int(r["src_vertex_id"]), int(r["dst_vertex_id"]), round(float(r["distance"]), 2), float(speed[i]), float(grade[i]), classes.index(c), round(h0), round(h1), steps])
    doc = {
        "format": "ecoroute-network/1",
        "name": "downtown-denver",
        "attribution": "© OpenStreetMap contributors (ODbL); network prepared by NREL RouteE Compass (BSD-3-Clause)",
        "classes": classes,
        "vertex_columns": ["lon", "lat", "stop"],
        "edge_columns": ["from", "to", "length_m", "speed_kph", "grade", "class", "heading_start_deg", "heading_end_deg", "geometry"],
        "vertices": vout,
        "edges": eout,
    }
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    text = json.dumps(doc, separators=(",", ":"), ensure_ascii=False)
    # One vertex or edge a line: diffs stay readable.
    text = text.replace("],[", "],\n[")
    with open(OUT, "w", encoding="utf-8") as f:
        f.write(text + "\n")
    z = len(gzip.compress(text.encode()))
    print(f"{OUT}: {len(vout)} vertices, {len(eout)} edges, {len(text)} bytes, {z} gzipped")


if __name__ == "__main__":
    main()
