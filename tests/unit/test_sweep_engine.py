"""The offline sweeps' engine (bag_experiment.sweep): chunking, per-chunk results and
resumption, a LocalCluster's results equal to the serial engine's. (Calibration's batched
optimizer: test_calibration_study.py.)"""

import pytest

from bag_experiment.sweep import ChunkStore, DaskEngine, SerialEngine, chunk_size, chunks, digest, run_sweep


def test_chunk_size_depends_on_the_sweep_size_only():
    assert [chunk_size(n) for n in (1, 12, 64, 65, 232, 580, 10000)] == [1, 1, 1, 2, 4, 8, 8]
    assert chunks(list(range(5)), 2) == [[0, 1], [2, 3], [4]]


def test_chunk_files_are_whole_and_named_by_identity(tmp_path):
    store = ChunkStore(tmp_path)
    assert store.load(0, {"a": 1}) is None
    assert store.save(0, {"a": 1}, {"r": (1, 2)}) == {"r": [1, 2]}  # what a later load returns
    assert store.load(0, {"a": 1}) == {"r": [1, 2]}
    assert store.load(0, {"a": 2}) is None and store.load(1, {"a": 1}) is None
    assert [p.suffix for p in tmp_path.iterdir()] == [".json"]


def test_an_interrupted_sweep_resumes_where_it_stopped(tmp_path):
    units = [{"k": k} for k in range(7)]
    reference = run_sweep(SerialEngine(), digest, units, tmp_path / "ref", "ref", log=lambda *_: None)

    def dies_at_5(unit):
        if unit["k"] == 5:
            raise KeyboardInterrupt
        return digest(unit)

    with pytest.raises(KeyboardInterrupt):
        run_sweep(SerialEngine(), dies_at_5, units, tmp_path / "run", "run", log=lambda *_: None)
    ran, seen = [], []

    def counted(unit):
        ran.append(unit["k"])
        return digest(unit)

    lines = []
    resumed = run_sweep(SerialEngine(), counted, units, tmp_path / "run", "run", on_result=seen.append, log=lines.append)
    assert ran == [5, 6] and seen == [digest({"k": 5}), digest({"k": 6})]
    assert resumed == reference
    assert lines[0].startswith("run: 5 of 7 chunks already in")
    assert sum("chunk" in line and "done" in line for line in lines) == 2  # a line per finished chunk


def test_a_local_cluster_returns_the_serial_results_in_unit_order(tmp_path):
    units = [{"k": k, "payload": list(range(k))} for k in range(9)]
    serial = run_sweep(SerialEngine(), digest, units, tmp_path / "serial", "serial", log=lambda *_: None)
    lines = []
    engine = DaskEngine(workers=2, log=lines.append)
    try:
        assert engine.workers == 2 and lines[0].startswith("sweep engine: dask tcp://127.0.0.1:")
        distributed = run_sweep(engine, digest, units, tmp_path / "dask", "dask", log=lines.append)
        peaks = engine.peak_rss_mib()
        assert not engine.client.futures  # every future released once its result was read
    finally:
        engine.close()
    assert distributed == serial == [digest(u) for u in units]
    assert len(peaks) == 2 and all(0 < mib < 4096 for mib in peaks.values())
