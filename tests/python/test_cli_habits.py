"""The CLI as users type it: --version, flags before or after the file, every setting as a flag,
results by extension (binary formats read back by NumPy and pyarrow), and clear refusals."""
import subprocess

import numpy as np
import pytest

from conftest import ROOT

E1 = str(ROOT / "diagrams" / "paper" / "e1_pid.json")


def run(cli, *args):
    return subprocess.run([cli, *args], capture_output=True, text=True)


def test_version(cli):
    r = run(cli, "--version")
    assert r.returncode == 0 and r.stdout.strip().startswith("blocksim 0.")


def test_flags_before_the_file_and_plugin_anywhere(cli, tmp_path):
    out = tmp_path / "a.csv"
    assert run(cli, "run", "--set", "Kp=20", E1, "-q", "--out", str(out)).returncode == 0
    r = run(cli, "run", "--plugin", "no_such_lib.so", E1)
    assert r.returncode == 2 and 'plugin "no_such_lib.so"' in r.stderr


def test_every_setting_is_a_flag(cli, tmp_path):
    out = tmp_path / "r.csv"
    r = run(cli, "run", E1, "-q", "--t-end", "0.2", "--dt", "0.01", "--rtol", "1e-9",
            "--solver", "adams", "--out", str(out))
    assert r.returncode == 0, r.stderr
    t = np.genfromtxt(out, delimiter=",", names=True)["t"]
    assert len(t) == 21 and t[-1] == pytest.approx(0.2)
    bad = run(cli, "run", E1, "--rtol", "abc")
    assert bad.returncode == 2 and bad.stderr.count("rtol") == 1
    bad = run(cli, "run", E1, "--solver", "euler")
    assert bad.returncode == 2 and "bdf, adams" in bad.stderr


def test_results_by_extension(cli, tmp_path):
    import pyarrow.parquet as pq
    paths = {ext: tmp_path / f"r{ext}" for ext in (".csv", ".npz", ".parquet")}
    for p in paths.values():
        assert run(cli, "run", E1, "-q", "--t-end", "0.3", "--out", str(p)).returncode == 0
    csv = np.genfromtxt(paths[".csv"], delimiter=",", names=True)
    npz = np.load(paths[".npz"])
    assert set(npz.files) == {"t", "ref.y", "pid.u", "motor.y", "motor.dy"}
    assert np.array_equal(npz["t"], csv["t"]) and np.array_equal(npz["motor.y"], csv["motory"])
    import zipfile
    with zipfile.ZipFile(paths[".npz"]) as z:  # every entry's CRC-32 checked against its bytes
        assert z.testzip() is None
        assert all(i.compress_type == zipfile.ZIP_STORED for i in z.infolist())
    table = pq.read_table(paths[".parquet"])
    assert table.column_names[0] == "t"
    assert np.array_equal(table.column("motor.y").to_numpy(), csv["motory"])


def test_hdf5_results_match_the_csv(cli, tmp_path):
    h5py = pytest.importorskip("h5py")
    csv_path, h5_path = tmp_path / "r.csv", tmp_path / "r.h5"
    for p in (csv_path, h5_path):
        assert run(cli, "run", E1, "-q", "--t-end", "0.3", "--out", str(p)).returncode == 0
    csv = np.genfromtxt(csv_path, delimiter=",", names=True)
    with h5py.File(h5_path, "r") as f:
        assert set(f) == {"t", "ref.y", "pid.u", "motor.y", "motor.dy"}
        assert f.attrs["created_by"].startswith("blocksim 0.") and f.attrs["ok"] == 1
        assert f["t"].dtype == np.float64 and f["motor.y"].shape == (len(csv),)
        for name, column in (("t", "t"), ("ref.y", "refy"), ("pid.u", "pidu"),
                             ("motor.y", "motory"), ("motor.dy", "motordy")):
            np.testing.assert_allclose(f[name][()], csv[column], rtol=1e-15, atol=0)


def test_gzip_compresses_an_hdf5_result_and_is_refused_for_other_files(cli, tmp_path):
    h5py = pytest.importorskip("h5py")
    plain, packed = tmp_path / "plain.h5", tmp_path / "packed.h5"
    assert run(cli, "run", E1, "-q", "--out", str(plain)).returncode == 0
    assert run(cli, "run", E1, "-q", "--out", str(packed), "--gzip", "6").returncode == 0
    assert packed.stat().st_size < 0.8 * plain.stat().st_size  # 91 kB against 137 kB for E1
    with h5py.File(plain, "r") as a, h5py.File(packed, "r") as b:
        assert b["motor.y"].compression == "gzip" and b["motor.y"].compression_opts == 6
        for name in a:
            assert np.array_equal(a[name][()], b[name][()]), name
    bad = run(cli, "run", E1, "-q", "--out", str(tmp_path / "r.csv"), "--gzip", "6")
    assert bad.returncode == 2 and "--gzip 6 compresses .h5/.hdf5 results" in bad.stderr
    assert not (tmp_path / "r.csv").exists()  # refused before the run
    assert run(cli, "run", E1, "-q", "--out", str(packed), "--gzip", "12").returncode != 0


def test_results_to_a_fifo_are_refused_before_the_run(cli, tmp_path):
    import os
    for ext in (".npz", ".csv", ".h5"):
        fifo = tmp_path / f"pipe{ext}"
        os.mkfifo(fifo)
        r = run(cli, "run", E1, "-q", "--out", str(fifo))  # once blocked on the FIFO
        assert r.returncode == 2 and "is a FIFO, not a regular file" in r.stderr, r.stderr
        assert "HDF5" not in r.stderr


def test_python_result_writes_hdf5_by_extension(tmp_path):
    h5py = pytest.importorskip("h5py")
    import blocksim
    d = blocksim.Diagram()
    d.add("Clock", "clk")
    d.add("Mux", "m", widths=[1, 1])
    d.add("Memory", "mem", width=2, initial=-1.0)
    d.connect("clk.y", "m.u1")
    d.connect("clk.y", "m.u2")
    d.connect("m.y", "mem.u")
    r = d.simulate(t_end=1.0, output_step=0.25)
    r.write(str(tmp_path / "r.hdf5"))
    with h5py.File(tmp_path / "r.hdf5", "r") as f:
        assert f["mem.y"].shape == (5, 2)
        assert np.array_equal(f["mem.y"][()], r["mem.y"]) and np.array_equal(f["t"][()], r.t)
    r.write_hdf5(str(tmp_path / "z.h5"), gzip_level=4)
    with h5py.File(tmp_path / "z.h5", "r") as f:
        assert f["mem.y"].compression == "gzip" and f["mem.y"].compression_opts == 4
        assert np.array_equal(f["mem.y"][()], r["mem.y"])


def test_python_writes_the_engines_hdf5_layout(cli, tmp_path):
    # Wheels are built without libhdf5: Python then writes .h5 through h5py, which must give the
    # file the engine (the CLI, built with HDF5) writes.
    h5py = pytest.importorskip("h5py")
    import blocksim
    engine, py = tmp_path / "engine.h5", tmp_path / "py.h5"
    assert run(cli, "run", E1, "-q", "--t-end", "0.3", "--out", str(engine)).returncode == 0
    blocksim.load(E1).simulate(0.3).write(py)
    with h5py.File(engine, "r") as a, h5py.File(py, "r") as b:
        assert set(a) == set(b) == {"t", "ref.y", "pid.u", "motor.y", "motor.dy"}
        assert dict(a.attrs) == dict(b.attrs)
        for k in a:
            assert a[k].dtype == b[k].dtype and np.array_equal(a[k][()], b[k][()]), k
    r = blocksim.load(E1).simulate(0.01)
    r.write(tmp_path / "upper.H5")  # the extension in any case, as the engine takes it
    with h5py.File(tmp_path / "upper.H5", "r") as f:
        assert np.array_equal(f["motor.y"][()], r["motor.y"])
    with pytest.raises(blocksim.Error, match="no-such-folder\" does not exist"):
        r.write(tmp_path / "no-such-folder" / "r.h5")


def test_bad_outputs_are_refused_before_the_run(cli, tmp_path):
    r = run(cli, "run", E1, "--out", str(tmp_path / "r.xyz"))
    assert r.returncode == 2 and 'unknown results format ".xyz"' in r.stderr
    assert not (tmp_path / "r.xyz").exists()
    r = run(cli, "run", E1, "--out", str(tmp_path))
    assert r.returncode == 2 and "is a folder, not a file" in r.stderr


def test_a_bad_set_value_is_one_problem(cli):
    r = run(cli, "run", E1, "--set", "Kp=abc")
    assert r.returncode == 2
    assert r.stderr.count('unknown parameter "abc"') == 1, r.stderr
