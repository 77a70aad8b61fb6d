"""Tests for ptetc_fdm.scenario.topology."""

import numpy as np
import pytest

from ptetc_fdm.scenario.topology import Topology, TopologyError, complete, line, paper_default, ring


def test_adjacency_and_edges_agree():
    a = Topology.from_data({"adjacency": [[0, 1, 0], [1, 0, 1], [0, 1, 0]], "leader": [1]})
    b = Topology.from_data({"edges": [[1, 2], [2, 3]], "leader": [1]}, n=3)
    np.testing.assert_array_equal(a.adjacency, b.adjacency)
    np.testing.assert_array_equal(a.leader, [1, 0, 0])
    assert a.n == 3 and a.adjacency.dtype == float


def test_degree_laplacian_neighbours():
    top = Topology.from_data({"edges": [[1, 2, 0.5], [2, 3]], "leader": {1: 2.0, 3: 1}})
    np.testing.assert_array_equal(top.degree, [0.5, 1.5, 1.0])
    np.testing.assert_array_equal(top.laplacian.sum(axis=1), 0.0)
    np.testing.assert_array_equal(np.diag(top.laplacian), top.degree)
    np.testing.assert_array_equal(top.neighbours(1), [0, 2])
    np.testing.assert_array_equal(top.leader, [2.0, 0.0, 1.0])


def test_leader_forms():
    base = {"edges": [[1, 2], [2, 3]]}
    for spec, want in [([1, 3], [1, 0, 1]), ([[2, 0.5]], [0, 0.5, 0]), ({2: 3}, [0, 3, 0])]:
        np.testing.assert_array_equal(Topology.from_data({**base, "leader": spec}).leader, want)


def test_arrays_are_read_only():
    top = line(3)
    with pytest.raises(ValueError):
        top.adjacency[0, 1] = 5.0


def test_directed():
    # 1 -> 2 -> 3, leader seen by 1: a_21 = a_32 = 1
    top = Topology.from_data({"edges": [[1, 2], [2, 3]], "directed": True, "leader": [1]})
    assert top.adjacency[1, 0] == 1 and top.adjacency[0, 1] == 0 and top.adjacency[2, 1] == 1
    with pytest.raises(TopologyError, match="UAV 1, 2 cannot receive the leader"):
        Topology.from_data({"edges": [[1, 2], [2, 3]], "directed": True, "leader": [3]})


@pytest.mark.parametrize("data,message,field", [
    ({"adjacency": [[0, 1], [1, 0, 1]], "leader": [1]}, "row 2 has 3 entries", "adjacency"),
    ({"adjacency": [[1, 1], [1, 0]], "leader": [1]}, "UAV 1 is linked to itself", "adjacency"),
    ({"adjacency": [[0, 1], [0, 0]], "leader": [1]}, "not symmetric: a[1][2] = 1 but a[2][1] = 0",
     "adjacency"),
    ({"adjacency": [[0, -1], [-1, 0]], "leader": [1]}, "negative weight", "adjacency"),
    ({"adjacency": [[0, "a"], [1, 0]], "leader": [1]}, "must be a number", "adjacency"),
    ({"adjacency": [[0, 1, 0], [1, 0, 0], [0, 0, 0]], "leader": [1]},
     "not connected: UAV 3 not linked", "adjacency"),
    ({"edges": [[1, 2], [2, 3]], "leader": []}, "no UAV sees the leader", "leader"),
    ({"edges": [[1, 2]], "leader": [3]}, "UAV 3 does not exist", "leader"),
    ({"edges": [[1, 2]], "leader": [1, 1]}, "UAV 1 given twice", "leader"),
    ({"edges": [[1, 2]], "leader": [[1, -1]]}, "must be > 0", "leader"),
    ({"edges": [[1, 2]], "leader": "1"}, "leader must be a list", "leader"),
    ({"edges": [[1, 1]], "leader": [1]}, "links UAV 1 to itself", "edges"),
    ({"edges": [[0, 1]], "leader": [1]}, "integers from 1", "edges"),
    ({"edges": [[1, 2], [2, 1]], "leader": [1]}, "given twice", "edges"),
    ({"edges": [[1, 2, 0]], "leader": [1]}, "weight must be > 0", "edges"),
    ({"edges": [[1, 2, 3, 4]], "leader": [1]}, "an edge is [i, j]", "edges"),
    ({"edges": [[1, 2]]}, "missing 'leader'", "leader"),
    ({"edges": [[1, 2]], "adjacency": [[0]], "leader": [1]}, "exactly one", ""),
    ({"leader": [1]}, "exactly one", ""),
    ({"edges": [[1, 2]], "leader": [1], "weights": 1}, "unknown key 'weights'", ""),
    ({"edges": [[1, 2]], "leader": [1], "directed": "yes"}, "true or false", "directed"),
])
def test_errors(data, message, field):
    with pytest.raises(TopologyError) as info:
        Topology.from_data(data)
    assert message in str(info.value)
    assert info.value.field == field
    assert isinstance(info.value, ValueError)


def test_n_mismatch():
    with pytest.raises(TopologyError, match="must be 3 x 3"):
        Topology.from_data({"adjacency": [[0, 1], [1, 0]], "leader": [1]}, n=3)
    with pytest.raises(TopologyError, match="UAV 4 does not exist"):
        Topology.from_data({"edges": [[1, 4]], "leader": [1]}, n=3)
    # an isolated last UAV is caught by the connectivity check
    with pytest.raises(TopologyError, match="not connected: UAV 4"):
        Topology.from_data({"edges": [[1, 2], [2, 3]], "leader": [1]}, n=4)


def test_direct_construction_checks():
    with pytest.raises(TopologyError, match="leader must have 2 weights"):
        Topology(np.zeros((2, 2)), np.ones(3))
    with pytest.raises(TopologyError, match="square"):
        Topology(np.zeros((2, 3)), np.ones(2))
    single = Topology(np.zeros((1, 1)), np.ones(1))
    assert single.n == 1 and single.degree[0] == 0


@pytest.mark.parametrize("n", [1, 2, 3, 10, 100])
def test_generators(n):
    for make in (line, ring, complete):
        top = make(n)
        assert top.n == n and top.leader[0] == 1 and top.leader[1:].sum() == 0
    r = ring(n)
    if n >= 3:
        np.testing.assert_array_equal(r.degree, 2.0)
    np.testing.assert_array_equal(complete(n).degree, n - 1)
    all_see = ring(n, leader=range(1, n + 1))
    np.testing.assert_array_equal(all_see.leader, 1.0)


def test_paper_default():
    top = paper_default()
    np.testing.assert_array_equal(top.adjacency, [[0, 1, 0], [1, 0, 1], [0, 1, 0]])
    np.testing.assert_array_equal(top.leader, [1, 1, 1])
    assert not top.directed
