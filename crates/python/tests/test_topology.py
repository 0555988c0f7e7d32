"""analysis.json's `topology` against networkx on a real pile: at every threshold of the Betti
curve, the grains, contacts, triangles and clusters of the contact graph above it, and
beta1 = E - V + beta0 - T."""

import math

import networkx as nx

import forcechain


def test_betti_curve_against_networkx(pile):
    _, run = pile
    a = forcechain.analyze(run)
    c = run.contacts
    rows = list(zip(c["i"].tolist(), c["j"].tolist(), c["fn"].tolist(), c["ft"].tolist()))
    # f = |F| / <|F|> over grain-grain contacts, summed in file order as the analysis does
    mags = [math.hypot(fn, ft) for (_, _, fn, ft) in rows]
    gg = [m for (i, j, _, _), m in zip(rows, mags) if j >= 0]
    mean = sum(gg) / len(gg)
    edges = {}
    for (i, j, _, _), m in zip(rows, mags):
        if j < 0 or i == j:
            continue
        key = (min(i, j), max(i, j))
        edges[key] = max(edges.get(key, 0.0), m / mean)
    curve = a["topology"]["betti_curve"]
    assert len(curve["f"]) > 3
    for k, thr in enumerate(curve["f"].tolist()):
        g = nx.Graph()
        g.add_edges_from(e for e, f in edges.items() if f >= thr)
        v, e = g.number_of_nodes(), g.number_of_edges()
        t = sum(nx.triangles(g).values()) // 3
        b0 = nx.number_connected_components(g)
        got = [int(curve[x][k]) for x in ("vertices", "edges", "triangles", "beta0", "beta1")]
        assert got == [v, e, t, b0, e - v + b0 - t], f"threshold {thr}"
    # at f = 0 every contact is in: one cluster for a settled pile, loops among its contacts
    assert curve["f"][-1] == 0.0 and curve["beta0"][-1] >= 1 and curve["beta1"][-1] > 0
    assert a["topology"]["tetrahedra"] == 0
