"""Files a diagram touches (issue 26), through the CLI and Python: ToFile writes only inside the
output folder the user chose and never over a file without consent; every path the CLI and
Python accept is refused cleanly for a FIFO, /dev/zero, /dev/full, a folder (and a read-only
folder when not root), under a timeout; write failures (a full disk, a file size limit) are
errors that leave no file; what a diagram reads is never quoted at length; no crash or hang
from threads, memory or large transfer functions; only blocksim exceptions escape Python.
Each case asserts the exit code, the message and the file system afterwards."""
import json
import os
import resource
import shutil
import signal
import stat
import subprocess

import numpy as np
import pytest

import blocksim
from conftest import BUILD

PLUGIN = BUILD / "tests" / "libtest_good_plugin.so"
SECRET = "token=SUPERSECRET-4242-abcdefghijklmnopqrstuvwxyz"


def run(cli, *args, timeout=30, cwd=None, preexec=None):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, cwd=cwd, preexec_fn=preexec)


def write(path, doc):
    path.write_text(json.dumps(doc))
    return path


def to_file_diagram(name, t_end=1.0, **extra):
    return {"version": 1,
            "blocks": [{"name": "s", "type": "Sine"}, {"name": "i", "type": "Integrator"},
                       {"name": "log", "type": "ToFile", "params": {"file": name}}],
            "connections": [["s.y", "i.u"], ["s.y", "log.u"]],
            "simulation": {"t_end": t_end, **extra}}


def lag_diagram(**sim):
    return {"version": 1,
            "blocks": [{"name": "u", "type": "Step"},
                       {"name": "g", "type": "TransferFunction",
                        "params": {"num": [1], "den": [1, 1]}}],
            "connections": [["u.y", "g.u"]], "simulation": {"t_end": 1.0, **sim}}


def tree(folder):
    """Every path under `folder` (relative), to compare before and after."""
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


@pytest.fixture
def specials(tmp_path):
    """A FIFO, /dev/zero, /dev/full and a folder: paths nothing may block on or write into."""
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    folder = tmp_path / "folder"
    folder.mkdir()
    return {"fifo": fifo, "/dev/zero": "/dev/zero", "/dev/full": "/dev/full", "folder": folder}


# --- 1. ToFile: the output folder, consent, one writer -----------------------------------

@pytest.mark.parametrize("name", ["/tmp/blocksim-owned.csv", "../escape.csv", "a/../../x.csv",
                                  "x\u0000.csv", ""])
def test_to_file_names_outside_the_output_folder_are_refused_at_load(cli, tmp_path, name):
    d = write(tmp_path / "d.json", to_file_diagram(name))
    before = tree(tmp_path)
    for cmd in (["validate", d], ["run", d, "-q"]):
        r = run(cli, *cmd, cwd=tmp_path)
        assert r.returncode == 2, r.stderr
        assert 'block "log"' in r.stderr + r.stdout
    assert tree(tmp_path) == before
    assert not os.path.exists("/tmp/blocksim-owned.csv")


def test_to_file_never_replaces_a_file_without_consent(cli, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.csv").write_text("the user's data\n")
    d = write(tmp_path / "d.json", to_file_diagram("mine.csv"))
    r = run(cli, "run", d, "--out-dir", out, "-q")
    assert r.returncode == 2 and "exists" in r.stderr and "--overwrite" in r.stderr
    assert (out / "mine.csv").read_text() == "the user's data\n"
    # validate says so without failing; with --overwrite the run replaces it.
    r = run(cli, "validate", d, "--out-dir", out)
    assert r.returncode == 0 and "writes mine.csv" in r.stdout and "exists" in r.stdout
    r = run(cli, "run", d, "--out-dir", out, "--overwrite", "-q")
    assert r.returncode == 0, r.stderr
    assert (out / "mine.csv").read_text().startswith("t,u\n")
    assert tree(out) == ["mine.csv"]


def test_to_file_cannot_overwrite_the_diagram_itself(cli, tmp_path):
    doc = to_file_diagram("d.json")
    d = write(tmp_path / "d.json", doc)
    r = run(cli, "run", d, "-q", cwd=tmp_path)
    assert r.returncode == 2 and "exists" in r.stderr
    assert json.loads(d.read_text()) == doc


def test_to_file_symlinks_out_of_the_folder_are_refused(cli, tmp_path):
    out, elsewhere = tmp_path / "out", tmp_path / "elsewhere"
    out.mkdir()
    elsewhere.mkdir()
    (out / "sub").symlink_to(elsewhere)
    (out / "x.csv").symlink_to(elsewhere / "victim.csv")
    for name in ("sub/y.csv", "x.csv"):
        d = write(tmp_path / "d.json", to_file_diagram(name))
        r = run(cli, "run", d, "--out-dir", out, "--overwrite", "-q")
        assert r.returncode == 2 and "symbolic link" in r.stderr, r.stderr
    assert tree(elsewhere) == []


def test_two_to_file_blocks_on_one_name_are_refused_by_validate_and_run(cli, tmp_path):
    doc = to_file_diagram("same.csv")
    doc["blocks"].append({"name": "log2", "type": "ToFile", "params": {"file": "./same.csv"}})
    doc["connections"].append(["s.y", "log2.u"])
    d = write(tmp_path / "d.json", doc)
    for cmd in (["validate", d], ["run", d, "-q"]):
        r = run(cli, *cmd, cwd=tmp_path)
        assert r.returncode == 2 and "both write" in r.stderr, r.stderr
    assert tree(tmp_path) == ["d.json"]


def test_a_sweep_needs_run_in_the_name_and_does_not_depend_on_jobs(cli, tmp_path):
    d = write(tmp_path / "d.json", to_file_diagram("same.csv"))
    r = run(cli, "sweep", d, "--set", "s.amplitude=[1,2,3]", "-q", cwd=tmp_path)
    assert r.returncode == 2 and "{run}" in r.stderr
    assert tree(tmp_path) == ["d.json"]
    d = write(tmp_path / "d.json", to_file_diagram("case_{run}.csv"))
    results = {}
    for jobs in (1, 2):
        out = tmp_path / f"jobs{jobs}"
        out.mkdir()
        r = run(cli, "sweep", d, "--set", "s.amplitude=[1,2,3]", "--jobs", jobs, "--out-dir", out,
                "-q")
        assert r.returncode == 0, r.stderr
        results[jobs] = {p.name: p.read_text() for p in out.iterdir()}
    assert sorted(results[1]) == ["case_0.csv", "case_1.csv", "case_2.csv"]
    assert results[1] == results[2]


def test_validate_lists_the_files_a_run_reads_and_writes(cli, tmp_path):
    (tmp_path / "table.csv").write_text("t,y\n0,1\n1,2\n")
    doc = to_file_diagram("log.csv")
    doc["blocks"].append({"name": "tab", "type": "FromTable", "params": {"file": "table.csv"}})
    d = write(tmp_path / "d.json", doc)
    r = run(cli, "validate", d)  # from another folder: the table is found beside the diagram
    assert r.returncode == 0, r.stderr
    assert f"reads {tmp_path}/table.csv" in r.stdout
    assert "writes log.csv in the current folder" in r.stdout
    r = run(cli, "validate", d, "--out-dir", tmp_path / "missing")
    assert r.returncode == 2 and "does not exist" in r.stdout


# --- 2. every path against FIFOs, devices, folders; write failures -----------------------

def path_commands(tmp_path, p):
    """Every command that takes a path, with `p` in the path's place."""
    d = write(tmp_path / "d.json", lag_diagram())
    snap = tmp_path / "snap.json"
    if not snap.exists():
        assert subprocess.run([str(BUILD / "core" / "blocksim"), "run", str(d), "-q",
                               "--save-state", str(snap)]).returncode == 0
    table_doc = lag_diagram()
    table_doc["blocks"].append({"name": "tab", "type": "FromTable", "params": {"file": str(p)}})
    table = write(tmp_path / "table.json", table_doc)
    lin = ["linearize", d, "--input", "u.y", "--output", "g.y"]
    return {
        "run --out": ["run", d, "--out", f"{p}.csv" if p == "folder" else p, "-q"],
        "run --save-state": ["run", d, "--save-state", p, "-q"],
        "run --initial-state": ["run", d, "--initial-state", p, "-q"],
        "trim --out": ["trim", d, "--out", p],
        "trim --save-state": ["trim", d, "--save-state", p],
        "linearize --out": [*lin, "--out", p],
        "sweep --out": ["sweep", d, "--set", "g.num=[[1],[2]]", "--out", p, "-q"],
        "sweep --cases": ["sweep", d, "--cases", p, "-q"],
        "FromTable file": ["run", table, "-q"],
        "run --out-dir": ["run", write(tmp_path / "tf.json", to_file_diagram("x.csv")),
                          "--out-dir", p, "-q"],
    }


@pytest.mark.parametrize("kind", ["fifo", "/dev/zero", "/dev/full", "folder"])
def test_every_cli_path_refuses_special_files_without_blocking(cli, tmp_path, specials, kind):
    p = specials[kind]
    for what, cmd in path_commands(tmp_path, p).items():
        out_path = what.endswith(("--out", "--save-state"))
        if kind == "folder" and what == "run --out-dir":
            continue  # a folder is what --out-dir takes
        r = run(cli, *cmd, timeout=20)
        assert r.returncode == 2, f"{what} {kind}: {r.returncode} {r.stderr}"
        assert "error" in r.stderr.lower() or "cannot" in r.stderr, f"{what}: {r.stderr}"
        if out_path:
            assert str(p) in r.stderr, f"{what}: {r.stderr}"
    if kind == "folder":
        assert list(specials["folder"].iterdir()) == []


@pytest.fixture
def read_only_folder(tmp_path):
    """A folder nobody may write into: a read-only tmpfs as root (root ignores permissions),
    else a folder without write permission."""
    ro = tmp_path / "ro"
    ro.mkdir()
    if os.geteuid() == 0:
        if subprocess.run(["mount", "-t", "tmpfs", "-o", "ro,size=64k", "tmpfs", str(ro)],
                          capture_output=True).returncode != 0:
            pytest.skip("cannot mount a read-only tmpfs here")
        yield ro
        subprocess.run(["umount", str(ro)])
    else:
        ro.chmod(stat.S_IRUSR | stat.S_IXUSR)
        yield ro
        ro.chmod(stat.S_IRWXU)


def test_a_read_only_folder_is_refused_before_the_run(cli, tmp_path, read_only_folder):
    ro = read_only_folder
    d = write(tmp_path / "d.json", lag_diagram())
    for cmd in (["run", d, "--out", ro / "r.csv"], ["run", d, "--save-state", ro / "s.json"],
                ["trim", d, "--out", ro / "t.json"]):
        r = run(cli, *cmd, timeout=20)
        assert r.returncode == 2 and "not writable" in r.stderr, r.stderr
    r = run(cli, "run", write(tmp_path / "t.json", to_file_diagram("x.csv")), "--out-dir", ro,
            "-q")
    assert r.returncode != 0 and "x.csv" in r.stderr, r.stderr
    assert list(ro.iterdir()) == []
    result = blocksim.load(d).simulate()
    for ext in (".csv", ".npz", ".h5", ".parquet", ".json"):
        with pytest.raises(blocksim.Error, match="not writable"):
            result.write(ro / f"r{ext}")
    with pytest.raises(blocksim.Error, match="not writable"):
        result.final_state.save(ro / "s.json")
    assert list(ro.iterdir()) == []


@pytest.mark.parametrize("kind", ["fifo", "/dev/zero", "/dev/full", "folder"])
def test_every_python_path_refuses_special_files_without_blocking(tmp_path, specials, kind):
    p = specials[kind]
    d = write(tmp_path / "d.json", lag_diagram())
    result = blocksim.load(d).simulate()
    attempts = {
        "Result.write": lambda: result.write(p),
        "Result.write .h5": lambda: result.write_hdf5(p),
        "Snapshot.save": lambda: result.final_state.save(p),
        "Snapshot.load": lambda: blocksim.Snapshot.load(p),
        "load": lambda: blocksim.load(p),
        "simulate(initial_state=)": lambda: blocksim.load(d).simulate(initial_state=p),
        "sweep(cases=)": lambda: blocksim.sweep(d, cases=p),
        "save": lambda: blocksim.load(d).save(p),
    }
    if kind != "folder":
        attempts["simulate(out_dir=)"] = lambda: blocksim.load(
            write(tmp_path / "t.json", to_file_diagram("x.csv"))).simulate(out_dir=p)
    for what, attempt in attempts.items():
        try:  # no hang either: the test's timeout would fail it
            attempt()
            pytest.fail(f"{what} accepted {p}")
        except blocksim.Error:
            pass
    if kind == "folder":
        assert list(specials["folder"].iterdir()) == []


def test_empty_paths_are_errors(cli, tmp_path):
    d = write(tmp_path / "d.json", lag_diagram())
    for flag in ("--out", "--save-state", "--initial-state", "--out-dir"):
        r = run(cli, "run", d, flag, "")
        assert r.returncode == 2 and "empty" in r.stderr, (flag, r.stderr)


def limit_file_size(nbytes):
    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (nbytes, nbytes))
    return apply


@pytest.mark.parametrize("ext", [".csv", ".json", ".npz", ".parquet", ".h5"])
def test_a_result_that_does_not_fit_is_an_error_and_leaves_no_file(cli, tmp_path, ext):
    d = write(tmp_path / "d.json", lag_diagram(t_end=100, output_step=1e-3))
    out = tmp_path / "out"
    out.mkdir()
    (out / f"r{ext}").write_bytes(b"previous")
    r = run(cli, "run", d, "--out", out / f"r{ext}", "-q", preexec=limit_file_size(20000))
    assert r.returncode == 2, (r.returncode, r.stderr)  # never a signal (HDF5 used to segfault)
    assert "File too large" in r.stderr and "nothing was written" in r.stderr, r.stderr
    assert tree(out) == [f"r{ext}"]
    assert (out / f"r{ext}").read_bytes() == b"previous"


def test_save_state_and_analysis_outputs_that_do_not_fit_are_errors(cli, tmp_path):
    d = write(tmp_path / "d.json", lag_diagram())
    small = limit_file_size(10)
    cases = {"save-state": ["run", d, "--save-state", tmp_path / "s.json", "-q"],
             "trim": ["trim", d, "--out", tmp_path / "t.json"],
             "trim --save-state": ["trim", d, "--save-state", tmp_path / "ts.json"],
             "linearize": ["linearize", d, "--input", "u.y", "--output", "g.y",
                           "--out", tmp_path / "l.json"]}
    for what, cmd in cases.items():
        r = run(cli, *cmd, preexec=small)
        assert r.returncode == 2 and "File too large" in r.stderr, (what, r.stderr)
        assert "saved the state" not in r.stderr
    assert tree(tmp_path) == ["d.json"]


def test_to_file_on_a_file_size_limit_fails_the_run_and_leaves_no_file(cli, tmp_path):
    d = write(tmp_path / "d.json", to_file_diagram("big.csv", t_end=100, max_step=0.001))
    r = run(cli, "run", d, "--out-dir", tmp_path, "-q", preexec=limit_file_size(20000))
    assert r.returncode == 1 and 'block "log"' in r.stderr and "File too large" in r.stderr
    assert tree(tmp_path) == ["d.json"]


@pytest.mark.skipif(os.geteuid() != 0 or shutil.which("mount") is None,
                    reason="mounting a small tmpfs needs root")
def test_a_full_disk_leaves_no_half_file(cli, tmp_path):
    disk = tmp_path / "disk"
    disk.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(disk)],
                      capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here")
    try:
        d = write(tmp_path / "d.json", lag_diagram(t_end=100, output_step=1e-3))
        for ext in (".csv", ".npz", ".h5", ".parquet", ".json"):
            r = run(cli, "run", d, "--out", disk / f"r{ext}", "-q")
            assert r.returncode == 2, (ext, r.stderr)
            assert "No space left on device" in r.stderr, r.stderr
            assert list(disk.iterdir()) == [], ext
        dt = write(tmp_path / "t.json", to_file_diagram("big.csv", t_end=100, max_step=0.001))
        r = run(cli, "run", dt, "--out-dir", disk, "-q")
        assert r.returncode == 1 and "No space left" in r.stderr, r.stderr
        assert list(disk.iterdir()) == []
    finally:
        subprocess.run(["umount", str(disk)])


# --- 3. crashes and hangs ---------------------------------------------------------------

def test_thread_limits_and_refused_threads(cli, tmp_path):
    d = write(tmp_path / "d.json", lag_diagram())
    r = run(cli, "sweep", d, "--set", "g.num=[[1],[2]]", "--jobs", 65536, "-q")
    assert r.returncode == 2 and "--jobs" in r.stderr
    # Under a 1 GB address-space limit most of 1000 thread stacks cannot be made: the cases run
    # on the threads that could be started.
    def small_memory():
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))
    r = run(cli, "sweep", d, "--set", "g.num=[[1],[2],[3],[4]]", "--jobs", 1000, "-q",
            preexec=small_memory, timeout=60)
    assert r.returncode in (0, 2), r.stderr
    assert "terminate called" not in r.stderr
    for workers in (10**9, 1.5, -1):
        with pytest.raises(blocksim.ParamError):
            blocksim.sweep(tmp_path / "d.json", {"g.num": [[1], [2]]}, workers=workers)


def test_a_huge_transfer_function_is_refused_at_once(cli, tmp_path):
    doc = lag_diagram()
    doc["blocks"][1]["params"]["den"] = [1.0] * 20001
    d = write(tmp_path / "d.json", doc)
    for cmd in (["validate", d], ["run", d, "-q"]):
        r = run(cli, *cmd, timeout=20)
        assert r.returncode == 2 and "beyond the limit of 1000" in r.stderr, r.stderr


def test_ensemble_memory_is_budgeted_before_it_is_allocated(cli, tmp_path):
    d = write(tmp_path / "d.json", lag_diagram())
    for args in (["--set", "g.num=[1]", "--set", "u.time=0:1:10000", "--set", "u.final=0:1:10000"],
                 ["--sample", "u.time=uniform(0,1)", "--n", 100000000]):
        r = run(cli, "sweep", d, *args, "-q", timeout=20)
        assert r.returncode == 2 and "GB, more than the budget" in r.stderr, r.stderr
    with pytest.raises(blocksim.ParamError, match="budget"):
        blocksim.sweep(d, {"u.time": "0:1:10000", "u.final": "0:1:10000"})
    with pytest.raises(blocksim.ParamError, match="budget"):
        blocksim.sweep(d, {"u.time": "0:1:1000"}, max_memory=1e-5)


# --- 4. leaks: what a diagram reads is not quoted ------------------------------------------

@pytest.mark.parametrize("content", [SECRET + "\n", "t,y\n" + SECRET + ",1\n",
                                     "\ufeff" + SECRET + "\n", "x" * 1_000_000 + "\n"])
def test_from_table_does_not_quote_the_files_it_is_pointed_at(cli, tmp_path, content):
    (tmp_path / "secret.csv").write_text(content)
    doc = lag_diagram()
    doc["blocks"].append({"name": "tab", "type": "FromTable", "params": {"file": "secret.csv"}})
    d = write(tmp_path / "d.json", doc)
    for cmd in (["validate", d], ["run", d]):
        r = run(cli, *cmd)
        assert r.returncode == 2
        assert "SUPERSECRET" not in r.stderr + r.stdout, r.stderr
        assert len(r.stderr) < 2000
    with pytest.raises(blocksim.DiagramError) as e:
        blocksim.load(d)
    assert "SUPERSECRET" not in str(e.value)


def test_from_table_on_a_folder_says_so(cli, tmp_path):
    (tmp_path / "table").mkdir()
    doc = lag_diagram()
    doc["blocks"].append({"name": "tab", "type": "FromTable", "params": {"file": "table"}})
    r = run(cli, "validate", write(tmp_path / "d.json", doc))
    assert r.returncode == 2 and "it is a folder, not a regular file" in r.stderr, r.stderr
    assert "9223372036854775807" not in r.stderr


# --- 5. strict strings and arguments --------------------------------------------------------

def test_nul_bytes_in_text_parameters_are_errors(cli, tmp_path):
    doc = lag_diagram()
    doc["blocks"].append({"name": "f", "type": "Fcn", "params": {"expr": "u\u0000+1"}})
    doc["connections"].append(["u.y", "f.u"])
    r = run(cli, "validate", write(tmp_path / "d.json", doc))
    assert r.returncode == 2 and "NUL byte" in r.stderr, r.stderr


def test_trim_free_signals_are_given_once(cli, tmp_path):
    d = write(tmp_path / "d.json", lag_diagram())
    r = run(cli, "trim", d, "--free", "u.y", "--free", "u.y")
    assert r.returncode == 2 and "given twice" in r.stderr, r.stderr


def test_python_blocks_must_fill_their_arrays(tmp_path):
    class Returns(blocksim.Block):
        def __init__(self):
            super().__init__()
            self.add_output("y")

        def output(self, ctx, port, y):
            return 5.0

    class Resizes(Returns):
        def output(self, ctx, port, y):
            y.resize(3, refcheck=False)

    for cls, words in ((Returns, "returned a value"), (Resizes, "was resized")):
        d = blocksim.Diagram()
        d.add_block("py", cls())
        d.add("Integrator", "x")
        d.connect("py.y", "x.u")
        with pytest.raises(blocksim.Error, match=words) as e:
            d.simulate(1.0)
        assert 'block "py"' in str(e.value)


# --- 6. only blocksim exceptions escape Python -------------------------------------------

def test_python_errors_are_blocksim_errors(tmp_path):
    d = blocksim.Diagram()
    g = d.add("Gain", "g")
    d.remove("g")
    with pytest.raises(blocksim.DiagramError):
        g.u
    assert isinstance(pytest.raises(AttributeError, lambda: g.u).value, blocksim.DiagramError)
    assert not hasattr(g, "u")
    with pytest.raises(blocksim.DiagramError):
        g["u"]
    path = write(tmp_path / "d.json", lag_diagram())
    with pytest.raises(blocksim.ParamError, match="every case gives the same parameters"):
        blocksim.sweep(path, cases=[{"g.num": [1]}, {"u.time": 2}])
    for cases in ("/etc/passwd", tmp_path / "missing.csv", tmp_path / "missing.parquet"):
        with pytest.raises(blocksim.ParamError):
            blocksim.sweep(path, cases=cases)
    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    with pytest.raises(blocksim.ParamError, match="not a regular file"):
        blocksim.sweep(path, cases=fifo)
    with pytest.raises(blocksim.ParamError, match="expected a dict"):
        blocksim.Snapshot.from_dict(object())


def test_python_out_dir_and_overwrite(tmp_path):
    d = blocksim.load(write(tmp_path / "d.json", to_file_diagram("log.csv")))
    out = tmp_path / "out"
    out.mkdir()
    d.simulate(out_dir=out)
    assert (out / "log.csv").exists()
    with pytest.raises(blocksim.ParamError, match="exists"):
        d.simulate(out_dir=out)
    d.simulate(out_dir=out, overwrite=True)
    with pytest.raises(blocksim.ParamError):
        d.simulate(out_dir="")
    with pytest.raises(blocksim.Error, match="out_dir"):  # a diagram cannot choose it
        blocksim.load(write(tmp_path / "e.json", to_file_diagram("log.csv", out_dir="/")))
    r = d.simulate(out_dir=out, overwrite=True)
    with pytest.raises(blocksim.Error, match="is a device"):
        r.write("/dev/full")
    np.testing.assert_allclose(np.loadtxt(out / "log.csv", delimiter=",", skiprows=1)[-1, 0], 1)


# --- 7. validate and plugins -------------------------------------------------------------

def test_validate_never_says_a_plain_ok_for_what_it_did_not_check(cli, tmp_path, specials):
    def with_plugin(lib):
        doc = lag_diagram()
        doc["plugins"] = [str(lib)]
        return write(tmp_path / "p.json", doc)
    r = run(cli, "validate", with_plugin(PLUGIN))
    assert r.returncode == 0 and "ok as far as checked" in r.stdout and "not loaded" in r.stdout
    empty = tmp_path / "empty.so"
    empty.write_bytes(b"")
    for lib in (tmp_path / "missing.so", empty, specials["fifo"], "/dev/zero",
                specials["folder"]):
        r = run(cli, "validate", with_plugin(lib), timeout=20)
        assert r.returncode == 2, (lib, r.stdout, r.stderr)
        assert "plugin" in r.stderr
        r = run(cli, "run", with_plugin(lib), "--allow-plugins", "-q", timeout=20)
        assert r.returncode == 2, (lib, r.stderr)


@pytest.mark.parametrize("ext", [".h5", ".npz", ".csv"])
def test_python_result_files_that_do_not_fit_are_errors_and_the_process_exits_cleanly(
        tmp_path, ext):
    pytest.importorskip("h5py")
    script = f"""
import resource, signal, sys
import blocksim
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
d = blocksim.load({str(write(tmp_path / "d.json", lag_diagram(t_end=100, output_step=1e-3)))!r})
r = d.simulate()
resource.setrlimit(resource.RLIMIT_FSIZE, (20000, 20000))
try:
    r.write({str(tmp_path / ("r" + ext))!r})
except blocksim.Error as e:
    print("ERROR", e)
"""
    p = subprocess.run([os.sys.executable, "-c", script], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr  # no segfault at exit (HDF5's shutdown once crashed)
    assert "ERROR" in p.stdout and "File too large" in p.stdout, p.stdout + p.stderr
    assert tree(tmp_path) == ["d.json"]
