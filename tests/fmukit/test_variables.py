"""The variable table: array expansion, type-grouped value references, lookups, errors."""

from __future__ import annotations

import pickle

import pytest
from fmpy import read_model_description

from fmukit.errors import DeclarationError
from fmukit.variables import Declaration, VariableTable


def _table() -> VariableTable:
    """A hand-numbered table: a String and a Boolean declared before the Reals."""
    return VariableTable([
        Declaration("mode", "String", "parameter", None, "mode", "a"),
        Declaration("y", "Real", "output", "m", size=2, description=lambda k: f"y{k} [m]"),
        Declaration("on", "Boolean", "output", None, "on"),
        Declaration("u", "Real", "input", "N", "force [N]", 0.5),
        Declaration("k", "Real", "parameter", "1", size=3, start=(1.0, 2.0, 3.0),
                    description="gain [1]"),
        Declaration("n", "Integer", "parameter", None, "count", 4),
    ])


def test_arrays_expand_and_value_references_group_by_type():
    """Arrays become name[1..n] with per-element descriptions and starts; value references
    run Reals, Booleans, Integers, Strings, each in declaration order."""
    t = _table()
    assert [(v.vr, v.name) for v in t] == [
        (0, "y[1]"), (1, "y[2]"), (2, "u"), (3, "k[1]"), (4, "k[2]"), (5, "k[3]"),
        (6, "on"), (7, "n"), (8, "mode")]
    assert [t[i].description for i in (0, 1, 3)] == ["y1 [m]", "y2 [m]", "gain [1]"]
    assert [t[i].start for i in (3, 4, 5)] == [1.0, 2.0, 3.0]
    assert t.span("y") == slice(0, 2) and t.span("k") == slice(3, 6)
    assert t.span("u") == slice(2, 3)
    assert t.block("Real") == range(6) and t.block("Boolean") == range(6, 7)
    assert t.block("Integer") == range(7, 8) and t.block("String") == range(8, 9)
    assert t.vr("k[2]") == 4 and t.by_name()["mode"] == 8 and t.name(99) == "<vr 99>"
    assert t.select(type="Real", causality="parameter") == [3, 4, 5]
    assert t.names(causality="output") == ("y[1]", "y[2]", "on")


def test_variability_follows_causality_and_type():
    """Parameters are fixed, other Reals continuous, other types discrete."""
    t = _table()
    assert [t[t.vr(n)].variability for n in ("k[1]", "u", "y[1]", "on", "n", "mode")] == [
        "fixed", "continuous", "continuous", "discrete", "fixed", "fixed"]


@pytest.mark.parametrize("decls, name", [
    ([Declaration("a", "Real", "input", "m"), Declaration("a", "Real", "output", "m")], "a"),
    ([Declaration("x", "Real", "input", "m", size=2),
      Declaration("x[2]", "Real", "output", "m")], r"x\[2\]"),
    ([Declaration("b", "Float", "input", "m")], "b"),
    ([Declaration("c", "Real", "input", None)], "c"),
    ([Declaration("d", "Real", "parameter", "m", size=2, start=(1.0,))], "d"),
    ([Declaration("e", "Real", "local", "m")], "e"),
])
def test_bad_declarations_are_refused_naming_the_variable(decls, name):
    """Duplicate names, unknown types or causalities, a Real without unit and a start list
    of the wrong length raise DeclarationError naming the variable (and it pickles)."""
    with pytest.raises(DeclarationError, match=name) as info:
        VariableTable(decls)
    back = pickle.loads(pickle.dumps(info.value))
    assert vars(back) == vars(info.value) and str(back) == str(info.value)


@pytest.mark.parametrize("table_module, fixture", [
    ("plant_fmu.fmu_variables", "plant_fmu_path"),
    ("controller_fmu.variables", "controller_fmu_path"),
])
def test_built_fmus_number_their_variables_as_the_table(table_module, fixture, request):
    """In each built FMU every variable's value reference, type, causality, variability and
    unit are the table's."""
    import importlib

    table = importlib.import_module(table_module).TABLE
    md = read_model_description(str(request.getfixturevalue(fixture)))
    got = [(v.valueReference, v.name, v.type, v.causality, v.variability, v.unit)
           for v in md.modelVariables]
    assert got == [(v.vr, v.name, v.type, v.causality, v.variability, v.unit) for v in table]
