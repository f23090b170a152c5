"""Static rendering: every node with its kind, key params, decorators, guards and origin."""

from __future__ import annotations

import shutil
import subprocess

import tactree
from tactree.trees.render import render_dot, render_text
from tests.conftest import TASK_SPECS


def test_text_render_shows_every_node_and_its_details() -> None:
    spec = tactree.load(TASK_SPECS / "harness_demo.yaml")
    text = render_text(spec)
    for node in spec.tree.walk():
        assert node.label() in text
    assert "⟦use place_with_recovery⟧" in text and "⟦use route_branch⟧" in text
    assert "recovery · timeout 120 s" in text
    assert "hold: force_below(arm=left, limit=28.0, debounce=0.1)" in text  # the default guard of route and push_down
    assert "pre: force_below(limit=5N)" in text and "post: grasped" in text
    assert "out → $lu11_grasp_z" in text
    assert "parallel policy=all" in text


def test_text_render_of_the_operation_list_names_the_operation_codes() -> None:
    text = render_text(tactree.load(TASK_SPECS / "fig3_14_lu11.yaml"))
    for code, skill in (("PC", "place_connector"), ("PD", "push_down"), ("R", "route"), ("G", "grasp_wires"), ("T", "tape")):
        assert f"[skill {skill} ({code})]" in text


def test_dot_render_is_valid_graphviz_with_one_vertex_per_node() -> None:
    spec = tactree.load(TASK_SPECS / "harness_demo.yaml")
    dot = render_dot(spec)
    assert dot.count("label=<<b>") == len(spec.tree.walk())
    assert dot.count(" -> ") == len(spec.tree.walk()) - 1
    exe = shutil.which("dot")
    assert exe is not None, "Graphviz `dot` is installed by scripts/bootstrap.sh"
    proc = subprocess.run([exe, "-Tsvg"], input=dot, capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    assert "Search seat of LU11" in proc.stdout
