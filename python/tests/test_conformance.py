"""The front ends' conformance, on Python's side: every input of the one table
(src/drlf/view/testdata/conformance.json) given as a keyword of drlf.View, accepted or refused as
the table says, refused with a ValueError whose message is the command line's and the view
file's apart from how it names the field (apps/drlf/conformance_cli_test.cc checks those two
against each other, against the same table). The schema (drlf.schema) names the keyword."""

import json
import math
import os

import pytest

import drlf
from conftest import ROOT, run_cli

TABLE = os.path.join(ROOT, "src", "drlf", "view", "testdata", "conformance.json")


def inputs():
    with open(TABLE) as f:
        return json.load(f)["inputs"]


def native(value):
    """The table's stand-ins for numbers JSON cannot hold."""
    return {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}.get(value, value) \
        if isinstance(value, str) else value


def row(path):
    rows = [r for r in drlf.schema("view") if r["path"] == path]
    assert rows, f"no schema row {path}"
    return rows[0]


def message_after(text, name):
    prefix = name + ": "
    assert text.startswith(prefix), f"{text!r} does not name {name}"
    return text[len(prefix):]


def python_result(entry, sample):
    """None when accepted, else the message after the keyword."""
    r = row(entry["field"])
    value = native(entry["value"])
    try:
        if r["keyword"]:
            kw = {r["keyword"]: value}
            if entry.get("plane_set"):
                kw["focus_planes"] = (10.0, 100.0, 4)
            drlf.View(**kw)
        else:  # data_cameras.focal_scale: the light field is scaled, not the view
            sample.with_data_focal_scale(value)
    except ValueError as e:
        text = str(e)
        return message_after(text, text.split(":")[0])
    return None


@pytest.mark.parametrize("entry", inputs(), ids=lambda e: f"{e['field']}={e['value']}")
def test_python_accepts_and_refuses_as_the_table_says(entry, sample):
    refused = python_result(entry, sample)
    assert (refused is None) == entry["accept"], refused


def test_python_refuses_with_the_command_lines_message(cli, sample_dir, sample, tmp_path):
    checked = 0
    for entry in inputs():
        if entry["accept"]:
            continue
        r = row(entry["field"])
        context = ["--focus-planes", "10:100:4"] if entry.get("plane_set") else []
        value = entry["value"] if isinstance(entry["value"], str) else json.dumps(entry["value"])
        p = run_cli(cli, "render", sample_dir, "-o", tmp_path / "out.png", "--dry-run", *context,
                    f"{r['flag']}={value}")
        assert p.returncode in (1, 2), p.stderr
        line = p.stderr.strip().splitlines()[-1]
        cli_message = message_after(line.removeprefix("drlf: error: "), r["flag"])
        assert python_result(entry, sample) == cli_message, entry
        checked += 1
    assert checked > 20


def test_keywords_and_enum_names_are_the_schemas():
    """The View's keywords and the names it takes are the schema's (one definition)."""
    rows = drlf.schema("view")
    keywords = {r["keyword"] for r in rows if r["keyword"]}
    doc = drlf.View.__doc__
    for k in keywords:
        assert k in doc, f"View's help does not mention {k}"
    vig = row("aperture.vignetting")
    assert set(vig["names"]) == {"raw", "renormalize", "renormalise"}
    assert vig["choices"] == "raw or renormalize"
    assert row("aperture.size")["range"][:4] == (0.0, 1000.0, True, False)
    depth = {r["keyword"]: r for r in drlf.schema("depth")}
    assert depth["planes"]["default"] == "64"
    with pytest.raises(ValueError, match="^name: expected view, depth, autofocus, integral or export, got 'nope'"):
        drlf.schema("nope")


def test_autofocus_keywords_and_defaults_are_the_schemas():
    """lf.autofocus and lf.click_to_focus take the autofocus rows' keywords, with their defaults."""
    import re
    docs = drlf.LightField.autofocus.__doc__ + drlf.LightField.click_to_focus.__doc__
    for r in drlf.schema("autofocus"):
        if not r["keyword"]:
            continue
        m = re.search(r"\b%s: [^=,)]+?(?: = ([^,)]+))?[,)]" % r["keyword"], docs)
        assert m, f"lf.autofocus/click_to_focus take no {r['keyword']}"
        if r["default"]:
            assert m.group(1) == r["default"], (r["keyword"], m.group(1), r["default"])


def test_core_stub_view_keywords_are_the_schemas():
    """python/drlf/_drlf.pyi's View(...) names exactly the schema's keywords, and its Literal
    names are each enum's canonical names."""
    import ast
    with open(os.path.join(os.path.dirname(drlf.__file__), "_drlf.pyi")) as f:
        tree = ast.parse(f.read())
    view = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "View")
    init = next(n for n in view.body if isinstance(n, ast.FunctionDef) and n.name == "__init__")
    stub = {a.arg: a.annotation for a in init.args.kwonlyargs}
    rows = drlf.schema("view")
    assert set(stub) == {r["keyword"] for r in rows if r["keyword"]}
    # The other functions that take the view's keywords list them too (render twice: overloads).
    from drlf._signatures import VIEW_KEYWORD_FUNCTIONS
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    for qualname in VIEW_KEYWORD_FUNCTIONS:
        cls, name = qualname.split(".")
        for f in (n for n in classes[cls].body if isinstance(n, ast.FunctionDef) and n.name == name):
            kwonly = {a.arg for a in f.args.kwonlyargs} - {"weights"}
            assert kwonly == set(stub), qualname
    for r in rows:
        if r["kind"] != "enum" or r["keyword"] == "aperture":
            continue
        literal = {n.value for n in ast.walk(stub[r["keyword"]]) if isinstance(n, ast.Constant)
                   and isinstance(n.value, str)}
        canonical = {c.strip() for c in r["choices"].replace(" or ", ", ").split(",")}
        assert literal == canonical, r["keyword"]


def stated_default_focus_set(tmp_path, depth):
    """A small sample whose manifest states its own default focus depth."""
    path = tmp_path / "stated"
    drlf.synth(str(path), rows=4, cols=4, size=(64, 48), supersample=1)
    manifest = path / "lightfield.json"
    data = json.loads(manifest.read_text())
    data["default_focus_depth"] = depth
    manifest.write_text(json.dumps(data))
    return path


def test_default_focus_is_the_data_sets_stated_one_in_python_and_the_cli(cli, tmp_path):
    """A view whose focus is "default" on a set that states its default focus: Python and
    `drlf render` draw the plane the set states (the one rule, DefaultFocusDisparity), not the
    middle of the suggested range."""
    import numpy as np
    path = stated_default_focus_set(tmp_path, 30.0)
    lf = drlf.open(str(path))
    view = drlf.View(focus="default", aperture="disc", aperture_size=3)
    py = lf.render(view)
    stated = lf.render(drlf.View(focus_depth=30.0, aperture="disc", aperture_size=3))
    np.testing.assert_array_equal(py, stated)
    # The saved view names the stated plane, not the middle of the suggested range.
    saved = lf.resolve_view(view).to_dict()["focus"]
    assert saved["type"] == "disparity"
    assert saved["disparity"] == pytest.approx(lf.disparity_model.disparity_from_depth(30.0))
    near, far = lf.focus_range
    middle = lf.render(drlf.View(focus_disparity=(near + far) / 2, aperture="disc",
                                 aperture_size=3))
    assert np.abs(py - middle).max() > 0.01  # the middle plane is another picture
    out = tmp_path / "cli.pfm"
    p = run_cli(cli, "render", path, "-o", out, "--aperture", "disc", "--aperture-size", "3")
    assert p.returncode == 0, p.stderr
    np.testing.assert_allclose(drlf.read_image(str(out)), py, rtol=0, atol=1e-6)
