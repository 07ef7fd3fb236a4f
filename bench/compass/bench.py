#!/usr/bin/env python3
"""ecoroute and RouteE Compass 0.18.0 on the same 200 seeded Denver pairs
(bench/compass/run.sh installs Compass and builds ecoroute's side).

For each engine and each car, the fastest and the eco (least-energy) route
of every pair, and:
- the share of pairs whose eco route differs from the fastest;
- the energy saving and the time penalty of the eco route (over the pairs
  where it differs; and the saving summed over all pairs);
- how often the eco route uses more net energy than the fastest (each
  engine's own energy: ecoroute's whole-route simulation, Compass' trip
  energy);
- optimality against an independent reference: ecoroute's search against a
  plain Bellman-Ford over every arc of the same graph (bench_pairs.rs);
  Compass' A* against a Dijkstra over Compass' own per-edge objective costs
  (read from its route output; an edge no route used is costed by routing
  from its start vertex to its end vertex, and kept when that route is the
  edge alone);
- the latency per query (median): ecoroute's whole `plan` (fastest, least,
  weighted, each simulated whole), Compass' `CompassApp.run` of one query.

Pairs are vertex ids (seed 28); Compass gets the vertices' coordinates and
matches them itself (the matched vertices are reported). Writes
bench/compass/results.json.
"""
import contextlib, csv, gzip, heapq, json, os, random, statistics, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SEED, N = 28, 200
CARS = [  # (label, Compass model, its energy field, ecoroute preset)
    ("BEV", "2017_CHEVROLET_Bolt", "trip_energy_electric", "leaf-2013"),
    ("conventional", "2016_TOYOTA_Camry_4cyl_2WD", "trip_energy_liquid", "camry-2018"),
]


@contextlib.contextmanager
def quiet():
    """Compass' progress bars go to the process' stderr: silence fd 2."""
    sys.stderr.flush()
    saved, null = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 2)
    try:
        yield
    finally:
        os.dup2(saved, 2)
        os.close(null)
        os.close(saved)


def pairs(n_vertices):
    rng, out = random.Random(SEED), []
    while len(out) < N:
        a, b = rng.randrange(n_vertices), rng.randrange(n_vertices)
        if a != b:
            out.append((a, b))
    return out


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))] if xs else float("nan")


def compass_side(app, vertices, car, field, prs):
    def run(a, b, eco):
        w = {"trip_distance": 0, "trip_time": 0 if eco else 1, field: 1 if eco else 0}
        q = {"origin_x": a[0], "origin_y": a[1], "destination_x": b[0], "destination_y": b[1], "model_name": car, "starting_soc_percent": 100, "weights": w}
        t = time.perf_counter()
        with quiet():
            r = app.run(q)
        ms = 1e3 * (time.perf_counter() - t)
        if "error" in r:
            return {"error": r["error"]}
        feats = r["route"]["path"]["features"]
        fs = r["route"]["final_state"]
        return {
            "ms": ms,
            "edges": [f["properties"]["edge_id"] for f in feats],
            "edge_costs": [f["properties"]["cost"]["objective_cost"] for f in feats],
            "time_min": fs["trip_time"],
            "energy": fs[field],
            "from_vertex": r["request"].get("origin_vertex"),
            "to_vertex": r["request"].get("destination_vertex"),
        }

    out = []
    for a, b in prs:
        out.append({"from": a, "to": b, "fastest": run(vertices[a], vertices[b], False), "eco": run(vertices[a], vertices[b], True)})
    return out, run


def dijkstra(adj, cost, s, t):
    d, h = {s: 0.0}, [(0.0, s)]
    while h:
        x, u = heapq.heappop(h)
        if u == t:
            return x
        if x > d.get(u, float("inf")):
            continue
        for e, v in adj.get(u, []):
            if e in cost:
                y = x + cost[e]
                if y < d.get(v, float("inf")):
                    d[v] = y
                    heapq.heappush(h, (y, v))
    return float("inf")


def ours(preset, pair_file):
    exe = os.path.join(ROOT, "target", "release", "examples", "bench_pairs")
    out = subprocess.run([exe, preset, pair_file], check=True, capture_output=True, text=True).stdout
    return [json.loads(l) for l in out.splitlines() if l.strip()]


def summarise(rows, get):
    """rows: per pair (fastest energy, fastest time, eco energy, eco time, differ)."""
    diff = [r for r in rows if r[4]]
    saving = [100 * (r[0] - r[2]) / abs(r[0]) for r in diff if r[0] != 0]
    penalty = [100 * (r[3] - r[1]) / r[1] for r in diff]
    worse = [100 * (r[2] - r[0]) / abs(r[0]) for r in rows if r[2] > r[0] * (1 + 1e-9) + 1e-12]
    total_f, total_e = sum(r[0] for r in rows), sum(r[2] for r in rows)
    return {
        "pairs": len(rows),
        "eco_differs_pct": 100 * len(diff) / len(rows),
        "saving_pct": {"median": pct(saving, 0.5), "p90": pct(saving, 0.9), "max": max(saving, default=0.0)},
        "saving_summed_pct": 100 * (total_f - total_e) / abs(total_f),
        "time_penalty_pct": {"median": pct(penalty, 0.5), "p90": pct(penalty, 0.9), "max": max(penalty, default=0.0)},
        "eco_uses_more": {"pairs": len(worse), "worst_pct": max(worse, default=0.0)},
    }


def main():
    import nrel.routee.compass as c
    from nrel.routee.compass import CompassApp

    d = os.path.join(os.path.dirname(c.__file__), "resources", "downtown_denver_example")
    net = json.load(open(os.path.join(ROOT, "routes", "networks", "denver.json")))
    vertices = [v[:2] for v in net["vertices"]]
    prs = pairs(len(vertices))
    pair_file = os.path.join(ROOT, "target", "compass-pairs.csv")
    with open(pair_file, "w") as f:
        f.writelines(f"{a},{b}\n" for a, b in prs)
    with gzip.open(os.path.join(d, "edges-compass.csv.gz"), "rt") as f:
        edges = {int(r["edge_id"]): (int(r["src_vertex_id"]), int(r["dst_vertex_id"])) for r in csv.DictReader(f)}
    adj = {}
    for e, (u, v) in edges.items():
        adj.setdefault(u, []).append((e, v))
    with quiet():
        app = CompassApp.from_config_file(os.path.join(d, "osm_default_energy.toml"))
    results = {"seed": SEED, "pairs": N, "cars": {}}
    for label, car, field, preset in CARS:
        # Compass
        rows, run = compass_side(app, vertices, car, field, prs)
        ok = [r for r in rows if "error" not in r["fastest"] and "error" not in r["eco"]]
        cost = {}
        for r in ok:
            cost.update(zip(r["eco"]["edges"], r["eco"]["edge_costs"]))
        for e, (u, v) in edges.items():
            if e not in cost:
                x = run(vertices[u], vertices[v], True)
                if "error" not in x and x["edges"] == [e]:
                    cost[e] = x["edge_costs"][0]
        misses = []
        for r in ok:
            got = sum(r["eco"]["edge_costs"])
            ref = dijkstra(adj, cost, r["eco"]["from_vertex"], r["eco"]["to_vertex"])
            if ref < got * (1 - 1e-9):
                misses.append(100 * (got - ref) / ref)
        c_rows = [(r["fastest"]["energy"], r["fastest"]["time_min"], r["eco"]["energy"], r["eco"]["time_min"], r["fastest"]["edges"] != r["eco"]["edges"]) for r in ok]
        cs = summarise(c_rows, None)
        cs.update({
            "errors": len(rows) - len(ok),
            "matched_other_vertices": sum(1 for r in ok if (r["eco"]["from_vertex"], r["eco"]["to_vertex"]) != (r["from"], r["to"])),
            "optimality": {"reference": "Dijkstra on Compass' per-edge objective costs", "edges_costed": len(cost), "edges": len(edges), "misses": len(misses), "worst_pct": max(misses, default=0.0)},
            "latency_ms_median": statistics.median([r[k]["ms"] for r in ok for k in ("fastest", "eco")]),
        })
        # ecoroute
        mine = [r for r in ours(preset, pair_file) if "error" not in r]
        o_rows = [(r["fastest"]["energy_kj"], r["fastest"]["time_s"], r["least"]["energy_kj"], r["least"]["time_s"], r["fastest"]["edges"] != r["least"]["edges"]) for r in mine]
        os_ = summarise(o_rows, None)
        bf = [r for r in mine if abs(r["search_kj"] - r["bellman_ford_kj"]) > 1e-9 * (1 + abs(r["bellman_ford_kj"]))]
        os_.update({
            "errors": N - len(mine),
            "optimality": {"reference": "plain Bellman-Ford on the same graph", "misses": len(bf)},
            "latency_ms_median": statistics.median([r["query_ms"] for r in mine]),
        })
        results["cars"][label] = {"compass": {"model": car, **cs}, "ecoroute": {"preset": preset, **os_}}
    with open(os.path.join(ROOT, "bench", "compass", "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    print("| car | engine | eco ≠ fastest | saving where it differs (median, p90, max) | saving summed | time penalty (median, max) | eco uses more than fastest | misses against the reference | latency per query (median) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, r in results["cars"].items():
        for name, x in (("RouteE Compass " + r["compass"]["model"], r["compass"]), ("ecoroute " + r["ecoroute"]["preset"], r["ecoroute"])):
            s, t, w, o = x["saving_pct"], x["time_penalty_pct"], x["eco_uses_more"], x["optimality"]
            print(f"| {label} | {name} | {x['eco_differs_pct']:.1f} % of {x['pairs']} | {s['median']:.1f}, {s['p90']:.1f}, {s['max']:.1f} % | {x['saving_summed_pct']:.1f} % | {t['median']:.1f}, {t['max']:.1f} % | {w['pairs']} (worst {w['worst_pct']:.1f} %) | {o['misses']} | {x['latency_ms_median']:.2f} ms |")
    for label, r in results["cars"].items():
        c_ = r["compass"]
        print(f"{label}: Compass errors {c_['errors']}, pairs matched to other vertices {c_['matched_other_vertices']}, edges costed for its reference {c_['optimality']['edges_costed']} of {c_['optimality']['edges']}, worst miss {c_['optimality']['worst_pct']:.2f} %; ecoroute errors {r['ecoroute']['errors']}")


if __name__ == "__main__":
    main()
