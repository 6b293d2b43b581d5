"""bench/plotting.py, the one module the generated docs pages draw and
tabulate with: exact Markdown tables, the same SVG bytes from the same
numbers, and docs/accuracy.md's tables current with the committed CSV."""

import pathlib
import sys

import pytest

from conftest import REPO

pytest.importorskip("matplotlib")
sys.path.insert(0, str(REPO / "bench"))
sys.path.insert(0, str(REPO / "bench" / "accuracy"))
import plot  # noqa: E402  bench/accuracy/plot.py
import plotting  # noqa: E402
import report  # noqa: E402  bench/report.py
from doc_section import BEGIN, END  # noqa: E402


def test_markdown_table_is_exact():
    assert plotting.markdown_table(["a", "b"], [[1, "x"], [2.5, None]]) == (
        "| a | b |\n| --- | --- |\n| 1 | x |\n| 2.5 | None |"
    )


def test_accuracy_figures_are_the_same_bytes_each_time(tmp_path: pathlib.Path):
    runs, _, _, _ = plot.load(REPO / "bench" / "accuracy" / "accuracy.csv")
    for name in ("a", "b"):
        plot.plot_press(runs, tmp_path / f"press_{name}.svg", 500)
        plot.plot_vibration(runs, tmp_path / f"vibration_{name}.svg")
    for fig in ("press", "vibration"):
        a, b = (tmp_path / f"{fig}_a.svg").read_text(), (tmp_path / f"{fig}_b.svg").read_text()
        assert a == b
        assert a.startswith("<?xml") and "<svg" in a
        for label in plot.LABEL.values():  # every integrator in the legend
            assert label in a, (fig, label)
    assert "Cube press" in (tmp_path / "press_a.svg").read_text()
    assert "real time" in (tmp_path / "vibration_a.svg").read_text()


def test_accuracy_page_tables_match_the_committed_csv():
    runs, refs, scales, probes = plot.load(REPO / "bench" / "accuracy" / "accuracy.csv")
    text = plot.build(runs, refs, scales, probes, {}, 500.0)
    doc = (REPO / "docs" / "accuracy.md").read_text()
    generated = doc[doc.index(BEGIN) + len(BEGIN) : doc.index(END)].strip("\n")
    # the first line is the run's metadata (date, machine), not in the CSV
    assert text.strip("\n").split("\n")[1:] == generated.split("\n")[1:]


def test_ns_per_spring_figure_names_each_series(tmp_path: pathlib.Path):
    bench = {}
    for i, mesh in enumerate(report.MESHES):
        springs = 10 ** (3 + i)
        bench[f"free/{mesh}/all"] = {"springs": springs, "ns/spring": 5.0 + i}
        bench[f"reference/{mesh}"] = {"springs": springs, "ns/spring": 8.0 + i}
    path = tmp_path / "ns.svg"
    report.plot_ns_per_spring(bench, [], path)
    svg = path.read_text()
    assert "libtofu, all features (free block)" in svg and "plain reference loop" in svg
    assert "Bullet" not in svg  # no such runs: no such line
