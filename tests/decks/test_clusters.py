"""compute cluster/bond: the connected components of the bond graph
(contacts with delta_b > 0) across MPI ranks, against networkx computing the
components from the dumped bond list (compute pair/gran/local history) --
an independent oracle.  The deck is the melting-freezing shear cell of the
restart test, after the melt froze into many bonds.  On 1 and 2 ranks:
every grain's cluster id equals the smallest atom ID of its component, and
the global outputs (number of clusters, largest size, grains in clusters,
octave histogram) equal those of the networkx components."""
import networkx as nx
import pytest

from lmprun import workdir
from meltable_post.readers.contacts import deck_keywords, read_last_contacts
from meltable_post.readers.dump import read_last
from meltable_post.readers.outputs import CLUSTER_BOND
from meltable_post.base.launch import REPO
from meltable_post.drivers.run import run_deck
from test_restart_continuity import prepared  # noqa: F401  (fixture)

HERE = REPO / "tests" / "decks"
CL = CLUSTER_BOND.of("cl")               # compute cluster/bond of in.clusters


@pytest.mark.parametrize("nranks", [1, 2])
def test_clusters_are_connected_components(prepared, nranks):
    wd = workdir(f"clusters.{nranks}")
    blocks, _, _ = run_deck(HERE / "in.clusters", nranks, wd, {"deckdir": HERE, "data": prepared, "n1": 6000})
    th = blocks[-1]
    bonds = read_last_contacts(wd / "bonds.local", deck_keywords(HERE / "in.clusters")).cols("id_i", "id_j", "delta_b")
    grains = read_last(wd / "grains.dump")
    gouge = {int(t) for t, typ in grains.cols("id", "type") if typ == 1}
    g = nx.Graph()
    g.add_nodes_from(gouge)
    g.add_edges_from((int(a), int(b)) for a, b, db in bonds
                     if db > 0 and int(a) in gouge and int(b) in gouge)
    comps = [c for c in nx.connected_components(g)]
    expected = {t: min(c) for c in comps for t in c}
    got = {int(t): int(c) for t, typ, c in grains.cols("id", "type", "c_cl") if typ == 1}
    assert got == expected
    sizes = [len(c) for c in comps if len(c) >= 2]
    assert len(sizes) > 3 and max(sizes) > 3                 # a deck with real clusters
    assert th[CL("clusters")][-1] == len(sizes)
    assert th[CL("largest")][-1] == max(sizes)
    assert th[CL("in_clusters")][-1] == sum(sizes)
    assert th[CL("hist0")][-1] == sum(1 for s in sizes if s < 4)        # sizes 2-3
    assert th[CL("hist1")][-1] == sum(1 for s in sizes if 4 <= s < 8)   # sizes 4-7
    assert th[CL("hist2")][-1] == sum(1 for s in sizes if 8 <= s < 16)  # sizes 8-15
