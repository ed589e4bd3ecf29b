"""The lens array and sheet rows (drlf.schema("integral")) in both front ends: every number just
outside its range, NaN and infinity, given to `drlf integral` / `drlf lenticular` as a flag and to
lf.integral / lf.lenticular as a keyword, is refused with the same message apart from how each
names the field (the values just inside are the library's test, lens_array_test.cc)."""

import math

import pytest

import drlf
from conftest import run_cli

# Each row's command, and the lens it is tried on (a print small enough to make at once).
CASES = {
    "lens.pitch_mm": ("lenticular", "lpi60"),
    "lens.focal_mm": ("lenticular", "lpi60"),
    "lens.dpi": ("lenticular", "lpi60"),
    "integral.array_width": ("integral", "hex1mm"),
    "lenticular.views": ("lenticular", "lpi60"),
}


def refused_values(row):
    lo, hi, lo_open, _ = row["range"][:4]
    if row["kind"] == "integer":  # Python's int keywords refuse 2.5 and NaN as a TypeError
        return [int(lo) - 1, int(hi) + 1]
    return [hi * (1 + 1e-6), -1.0, math.nan, math.inf] + ([lo] if lo_open else [])


def split(text):
    name, _, message = text.partition(": ")
    return name, message


def python_refusal(sample, command, lens, keyword, value):
    kwargs = dict(lens=lens, sheet=(20, 10), dpi=300, focus_depth=40)
    kwargs[keyword] = value
    with pytest.raises(ValueError) as e:
        getattr(sample, command)(**kwargs)
    return split(str(e.value))


def cli_refusal(cli, sample_dir, tmp_path, command, lens, flag, value):
    text = {math.inf: "inf"}.get(value, "nan" if math.isnan(value) else repr(value))
    base = {"--lens": lens, "--sheet": "20x10", "--dpi": "300", "--focus-depth": "40", flag: text}
    args = [a for pair in base.items() for a in pair]
    p = run_cli(cli, "-q", command, sample_dir, "-o", tmp_path / "p.png", *args)
    assert p.returncode in (1, 2), p.stderr  # 2: an integer flag, refused as it is parsed
    assert not (tmp_path / "p.png").exists()
    return split(p.stderr.strip().splitlines()[-1].removeprefix("drlf: error: "))


@pytest.mark.parametrize("path", sorted(CASES))
def test_integral_rows_refuse_alike_in_the_cli_and_python(path, cli, sample, sample_dir,
                                                          tmp_path):
    row = next(r for r in drlf.schema("integral") if r["path"] == path)
    command, lens = CASES[path]
    for value in refused_values(row):
        py = python_refusal(sample, command, lens, row["keyword"], value)
        on_cli = cli_refusal(cli, sample_dir, tmp_path, command, lens, row["flag"], value)
        assert py[0] == row["keyword"] and on_cli[0] == row["flag"], (value, py, on_cli)
        assert on_cli[1] == py[1], (value, py, on_cli)
        assert py[1].startswith("expected "), py


def test_every_numeric_integral_row_is_tried():
    numeric = {r["path"] for r in drlf.schema("integral")
               if r["kind"] in ("number", "integer") and r["flag"] and r["keyword"]}
    assert numeric == set(CASES)
