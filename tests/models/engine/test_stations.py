"""Stations: flow stations kept as rows and made on demand read as the dict of FlowStation they stand for."""

from __future__ import annotations

import copy
import pickle

import pytest

from tvsim.models.engine.flowstation import FlowStation, Stations

NAMES = ("2", "21", "7")
ROWS = [[80.0, 288.15, 101325.0, 0.0, 1.1], [79.0, 300.0, 150000.0, 0.0, 2.2], [81.0, 900.0, 300000.0, 0.02, 3.3]]


def test_stations_read_as_the_dict_of_flowstations():
    st, plain = Stations(NAMES, ROWS), {n: FlowStation(*r) for n, r in zip(NAMES, ROWS)}
    assert st == plain and dict(st) == plain and list(st) == list(NAMES) and len(st) == 3
    assert st["7"] is st["7"] and st["7"].tt == 900.0 and "21" in st and "4" not in st and st.get("4") is None
    with pytest.raises(KeyError):
        st["4"]
    assert st.columns(NAMES) == tuple(zip(*ROWS)) and st.columns(("7", "2")) == tuple(zip(ROWS[2], ROWS[0]))
    assert pickle.loads(pickle.dumps(st)) == plain and copy.deepcopy(st) == plain
