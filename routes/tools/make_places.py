#!/usr/bin/env python3
"""Writes routes/networks/denver-places.json: the named places the page's map
offers as origin and destination (the network names no streets). Each place
is a street corner of OpenStreetMap's data, found by the street names of the
edges meeting at a vertex in the RouteE Compass wheel's downtown Denver
dataset (edges-complete.csv.gz, column `name`); a place between two corners
is their midpoint. Standard library only beyond the wheel:

    pip install nrel-routee-compass==0.18.0
    python3 routes/tools/make_places.py
"""
import csv, gzip, json, os, collections

import nrel.routee.compass as compass

D = os.path.join(os.path.dirname(compass.__file__), "resources", "downtown_denver_example")
OUT = os.path.join(os.path.dirname(__file__), "..", "networks", "denver-places.json")

# (name, corner or corners, note): the landmark and the streets at its door.
PLACES = [
    ("Union Station", [("17th Street", "Wazee Street")], "a block east of the station's Wynkoop Street front, which the drive network leaves out"),
    ("Coors Field", [("20th Street", "Blake Street")], None),
    ("Larimer Square", [("Larimer Street", "15th Street")], None),
    ("16th Street Mall at Tremont Place", [("Tremont Place", "15th Street"), ("Tremont Place", "17th Street")], "midway between the two corners: the mall itself is pedestrian"),
    ("Brown Palace Hotel", [("17th Street", "Tremont Place")], None),
    ("Colorado State Capitol", [("East Colfax Avenue", "Lincoln Street")], "the Capitol grounds' northwest corner"),
    ("Cathedral Basilica", [("East Colfax Avenue", "Logan Street")], "the Cathedral Basilica of the Immaculate Conception"),
    ("Denver Performing Arts Complex", [("14th Street", "Curtis Street")], None),
    ("Colorado Convention Center", [("14th Street", "California Street")], None),
    ("Sakura Square", [("19th Street", "Larimer Street")], None),
    ("Five Points", [("27th Street", "Welton Street")], None),
]


def main():
    xy = {}
    with gzip.open(os.path.join(D, "vertices-compass.csv.gz"), "rt") as f:
        for r in csv.DictReader(f):
            xy[int(r["vertex_id"])] = (float(r["x"]), float(r["y"]))
    names = collections.defaultdict(set)
    with gzip.open(os.path.join(D, "edges-complete.csv.gz"), "rt") as f:
        for r in csv.DictReader(f):
            for n in r["name"].strip("[]").replace("'", "").split(","):
                if n.strip():
                    for v in (r["src_vertex_id"], r["dst_vertex_id"]):
                        names[int(v)].add(n.strip())
    out = []
    for name, corners, note in PLACES:
        pts = []
        for a, b in corners:
            vs = sorted(v for v, ns in names.items() if a in ns and b in ns)
            if not vs:
                raise SystemExit(f"{name}: no vertex where {a} meets {b}")
            # A divided corner has several vertices: their centre.
            pts.append((sum(xy[v][0] for v in vs) / len(vs), sum(xy[v][1] for v in vs) / len(vs)))
        lon, lat = sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts)
        at = " and ".join(f"{a} at {b}" for a, b in corners)
        place = {"name": name, "lon": round(lon, 6), "lat": round(lat, 6), "at": at}
        if note:
            place["note"] = note
        out.append(place)
    doc = {"format": "ecoroute-places/1", "network": "downtown-denver",
           "attribution": "© OpenStreetMap contributors (ODbL): street names and corners from OpenStreetMap, via NREL RouteE Compass' downtown Denver dataset",
           "places": out}
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=1, ensure_ascii=False)
        f.write("\n")


if __name__ == "__main__":
    main()
