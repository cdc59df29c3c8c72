"""The pipeline: the registry of outputs, in-memory inputs, byte-identical files, atomic writes."""

import json
import os

import numpy as np
import pytest

from tactstiff import friction, io, pipeline
from tactstiff.__main__ import main

FIG2 = "fig2_orientation_uncertainty"


def test_registry_names_every_committed_output():
    committed = {p.stem for p in io.FIGURES_DIR.glob("*.png")}
    figures = {n for n, o in pipeline.OUTPUTS.items() if o.files == "figure"}
    assert figures == committed
    tables = {n for n, o in pipeline.OUTPUTS.items() if o.files == "table"}
    assert tables == {p.stem for p in io.DATA_DIR.glob("*.md")}


def test_every_dependency_is_a_node_and_the_graph_has_no_cycle():
    seen: set[str] = set()

    def visit(name, path=()):
        assert name not in path, f"cycle {(*path, name)}"
        for dep in pipeline.NODES[name].needs.values():
            assert dep in pipeline.NODES
            visit(dep, (*path, name))
        seen.add(name)

    for name in pipeline.NODES:
        visit(name)
    assert seen == set(pipeline.NODES)


def test_only_one_output_writes_its_four_files_identical_to_the_committed(tmp_path):
    names = pipeline.run(
        [FIG2], figures_dir=tmp_path / "f", data_dir=tmp_path / "d", progress=False
    )
    assert names == [FIG2]
    written = sorted(p.name for p in (tmp_path / "f").iterdir()) + sorted(
        p.name for p in (tmp_path / "d").iterdir()
    )
    assert written == [f"{FIG2}.png", f"{FIG2}.svg", f"{FIG2}.csv", f"{FIG2}.json"]
    for sub, folder in (("f", io.FIGURES_DIR), ("d", io.DATA_DIR)):
        for path in (tmp_path / sub).iterdir():
            assert path.read_bytes() == (folder / path.name).read_bytes(), path.name


def test_written_table_holds_the_package_values(tmp_path):
    pipeline.run([FIG2], figures_dir=tmp_path, data_dir=tmp_path, progress=False)
    table = io.read_csv(tmp_path / f"{FIG2}.csv")
    finite = np.isfinite(table["d_over_rf"]) & (table["d_over_rf"] > 0)
    expected = friction.limiting_orientation(table["mu"][finite], table["d_over_rf"][finite], 1.0)
    np.testing.assert_allclose(table["limiting_orientation_deg"][finite], expected, rtol=1e-9)
    sidecar = json.loads((tmp_path / f"{FIG2}.json").read_text())
    assert sidecar["columns"] == ["d_over_rf", "mu", "limiting_orientation_deg"]
    assert sidecar["parameters"]["equation"] == "eqs 1-2"


def test_reruns_are_byte_identical(tmp_path):
    for sub in ("a", "b"):
        pipeline.run([FIG2], figures_dir=tmp_path / sub, data_dir=tmp_path / sub, progress=False)
    for path in sorted((tmp_path / "a").iterdir()):
        assert path.read_bytes() == (tmp_path / "b" / path.name).read_bytes(), path.name


def test_progress_line_per_output_with_time(tmp_path, capsys):
    pipeline.run([FIG2], figures_dir=tmp_path, data_dir=tmp_path)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"[1/1] {FIG2}: ") and err[0].endswith(" s")


def test_dependencies_flow_in_memory(monkeypatch):
    calls = []

    def study(run):
        calls.append(run)
        return "RESULT"

    node = pipeline.Output("fig5_grasp_no_tactile", study, needs={"run": "paper_runs"})
    monkeypatch.setitem(pipeline.NODES, node.name, node)
    cache = {"paper_runs": "RUN"}
    assert pipeline.compute(node.name, cache) == "RESULT"
    assert pipeline.compute(node.name, cache) == "RESULT"
    assert calls == ["RUN"]  # took the cached run, once; nothing simulated, nothing read


def test_the_design_study_takes_the_sec52_limits_from_memory(monkeypatch):
    from tactstiff import design_rates
    from tactstiff.simulation.stability import StiffnessLimits

    rates = np.array([25.0, 50.0, 100.0, 200.0])
    k = np.array([[0.3, 0.4, 0.6, 0.9]])  # stand-ins: the design rows must carry them
    fake = StiffnessLimits(
        ("tactile_filtered",), rates, k, 1.05 * k, k, k, k, k > 0, rates, k[..., None]
    )
    computed = []

    def alone(scheme, rate):
        computed.append((scheme, rate))
        return 1.5, 1.6

    monkeypatch.setattr(design_rates, "stiffness_limit", alone)
    assert pipeline.NODES["design_tradeoff"].needs == {"limits": "stiffness_limits"}
    result = pipeline.compute("design_tradeoff", {"stiffness_limits": fake})
    assert set(computed) == {("tactile_filtered", 500.0)}  # only the servo rate is new
    np.testing.assert_array_equal(result.stiffness_map["k_max"], [0.3, 0.4, 0.6, 0.9, 1.5])
    assert result.design(8, 8, "paper")["k_max"]["tactile_filtered"] == 0.3
    assert result.design(8, 8, "improved")["k_max"]["tactile_filtered"] == 0.9


def test_the_design_outputs_are_the_committed_ones_and_rerun_identically(tmp_path):
    for sub in ("a", "b"):
        out = tmp_path / sub
        pipeline.run(["design_tradeoff"], figures_dir=out, data_dir=out, progress=False)
    names = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert names == [f"design_tradeoff.{x}" for x in ("csv", "json", "png", "svg")]
    for name in names:
        data = (tmp_path / "a" / name).read_bytes()
        assert data == (tmp_path / "b" / name).read_bytes(), name
        folder = io.FIGURES_DIR if name.endswith(("png", "svg")) else io.DATA_DIR
        assert data == (folder / name).read_bytes(), f"{name} differs from the committed file"


def test_unknown_output_is_one_clear_error(tmp_path):
    with pytest.raises(ValueError, match=r"unknown output 'fig9'.*fig2_orientation_uncertainty"):
        pipeline.run(["fig9"], figures_dir=tmp_path, data_dir=tmp_path)
    assert not list(tmp_path.iterdir())  # nothing written


def test_cli_only_and_out(tmp_path, capsys):
    assert main(["figures", "--only", FIG2, "--out", str(tmp_path), "--quiet"]) == 0
    assert (tmp_path / "figures" / f"{FIG2}.png").exists()
    assert (tmp_path / "data" / f"{FIG2}.csv").exists()
    assert main(["figures", "--only", "nope", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: tactstiff figures: --only: unknown output 'nope'")
    assert err.count("\n") == 1


def test_readme_markers_are_required(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("# no table here\n")
    with pytest.raises(ValueError, match="markers"):
        pipeline.write_readme_table(readme, evaluations=[])
    readme.write_text(f"a\n{pipeline.README_START}\nold\n{pipeline.README_END}\nb\n")
    pipeline.write_readme_table(readme, evaluations=[])
    text = readme.read_text()
    assert "old" not in text and text.startswith("a\n") and text.endswith("b\n")
    assert "| Sec. | quantity | paper | tactstiff |" in pipeline.readme_table(text)


def test_two_processes_write_the_same_files(tmp_path):
    names = [FIG2, "fig6_grasp_tactile"]  # one beside the simulation, one after it
    for jobs in (1, 2):
        out = tmp_path / f"jobs{jobs}"
        assert (
            pipeline.run(names, figures_dir=out, data_dir=out, jobs=jobs, progress=False) == names
        )
    one, two = sorted((tmp_path / "jobs1").iterdir()), sorted((tmp_path / "jobs2").iterdir())
    assert [p.name for p in one] == [p.name for p in two] and len(one) == 8
    for a, b in zip(one, two, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name
    with pytest.raises(ValueError, match="jobs must be 1 or 2"):
        pipeline.run(names, figures_dir=tmp_path, data_dir=tmp_path, jobs=3)


_ORPHAN = """
import multiprocessing, os, sys, time

def child(path):
    from tactstiff import pipeline
    pipeline._end_with_parent(poll_s=0.1)
    with open(path, "w") as fh:
        fh.write(str(os.getpid()))
    time.sleep(20)
    open(path + ".late", "w").close()  # an orphan would write this

if __name__ == "__main__":
    p = multiprocessing.get_context("spawn").Process(target=child, args=(sys.argv[1],))
    p.start()
    while not os.path.exists(sys.argv[1]):
        time.sleep(0.05)
    os._exit(0)  # the parent dies without joining (as when killed)
"""


def test_a_pipeline_child_ends_with_its_parent(tmp_path):
    import subprocess
    import sys
    import time

    script = tmp_path / "orphan.py"
    script.write_text(_ORPHAN)
    marker = tmp_path / "child.pid"
    subprocess.run([sys.executable, str(script), str(marker)], check=True, timeout=60)
    pid = int(marker.read_text())
    for _ in range(50):  # the watcher polls every 0.1 s
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.1)
    else:
        raise AssertionError("the child outlived its parent")
    assert not (tmp_path / "child.pid.late").exists()
