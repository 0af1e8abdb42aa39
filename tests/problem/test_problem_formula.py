"""Formula errors are reported with the problem's file and line and the parser's caret."""

import pytest

pytest.importorskip("tlplan.logic.formula")

FORMULA_LINE = 'formula: "F bread_s & F ice_cream_s"'


def test_syntax_error_with_caret(files, base):
    msg = files.error(base.replace(FORMULA_LINE, 'formula: "F (bread_s &"'))
    assert msg == (
        "problem.yaml:6: formula: missing operand at the end of the formula\n  F (bread_s &\n              ^"
    )


def test_not_cosafe(files, base):
    msg = files.error(base.replace(FORMULA_LINE, "formula: G bread_s"))
    assert msg.startswith("problem.yaml:6: formula: not syntactically co-safe: 'G bread_s'")
    assert msg.endswith("\n  G bread_s\n  ^")


def test_formula_on_its_own_lines(files, base):
    msg = files.error(base.replace(FORMULA_LINE, "formula: >-\n  F bread_s &\n  F Ice"))
    assert msg.startswith("problem.yaml:6: formula: ")
    assert "\n  F bread_s & F Ice\n" in msg


def test_atoms_come_from_the_parser(files, base):
    assert files.load(base).formula_atoms == ("bread_s", "ice_cream_s")
