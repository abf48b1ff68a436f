"""The version-neutral slave logic: value stores, fixed parameters, the FMU-state envelope.

A toy model (``y = k * u``, held over a step) stands for the plant and the controller; the
same checks run through FMI on the real FMUs in tests/plant_fmu and tests/controller_fmu.
"""

from __future__ import annotations

import json
import pickle
from typing import Any

import pytest

from fmukit.errors import FixedParameterError, NotSettableError, StateError, VariableTypeError
from fmukit.slave import SlaveLogic
from fmukit.variables import Declaration, VariableTable


class _Gain:
    def __init__(self, k: float, n: int) -> None:
        self.k, self.n, self.y, self.steps = k, n, 0.0, 0

    def step(self, u: float) -> None:
        self.y, self.steps = self.k * u + self.steps * 1e-3, self.steps + 1


class _Toy(SlaveLogic):
    TABLE = VariableTable([
        Declaration("u", "Real", "input", "1", "input [1]", 0.0),
        Declaration("y", "Real", "output", "1", "output [1]"),
        Declaration("k", "Real", "parameter", "1", "gain [1]", 2.0),
        Declaration("n", "Integer", "parameter", None, "count", 1),
    ])
    MODEL_NAME = "Toy"
    MODEL_STATE_KEY = "gain"

    def __init__(self) -> None:
        self._init_values()
        self.builds = 0

    def _build_model(self, parameters: dict[str, Any]) -> _Gain:
        self.builds += 1
        return _Gain(parameters["k"], parameters["n"])

    def _copy_outputs(self) -> None:
        self._real[self.TABLE.vr("y")] = self._model.y

    def _save_model(self) -> str:
        return json.dumps([self._model.y, self._model.steps])

    def _load_model(self, text: str) -> None:
        self._model.y, self._model.steps = json.loads(text)

    def step(self) -> float:
        self._model.step(float(self._real[self.TABLE.vr("u")]))
        self._copy_outputs()
        return self.get_values("Real", [self.TABLE.vr("y")])[0]


def _started(k: float = 3.0) -> _Toy:
    s = _Toy()
    s.set_values("Real", [2], [k])
    s._enter_initialization()
    s._exit_initialization()
    return s


def test_parameters_are_fixed_after_initialisation():
    """A parameter may be set before initialisation (the model is built from it) and is
    refused afterwards with FixedParameterError naming it; inputs stay settable."""
    s = _started(k=3.0)
    assert s._model.k == 3.0 and s.builds == 1
    with pytest.raises(FixedParameterError, match="parameter k is fixed") as info:
        s.set_values("Real", [2], [4.0])
    assert info.value.name == "k"
    with pytest.raises(FixedParameterError, match="parameter n is fixed"):
        s.set_values("Integer", [3], [2])
    s.set_values("Real", [0], [1.5])
    assert s.step() == 4.5 and s.parameters() == {"k": 3.0, "n": 1}


def test_wrong_references_and_outputs_are_refused():
    """An output is not settable and a value reference of another type is refused, each
    with an error that carries the variable."""
    s = _Toy()
    with pytest.raises(NotSettableError, match="variable y is an output") as out:
        s.set_values("Real", [1], [0.0])
    with pytest.raises(VariableTypeError, match="value reference 3 is not a Real") as typ:
        s.get_values("Real", [3])
    for exc in (out.value, typ.value):
        back = pickle.loads(pickle.dumps(exc))
        assert vars(back) == vars(exc) and str(back) == str(exc)


def test_outputs_read_in_initialization_mode_build_the_model():
    """Reading an output before the exit of Initialization Mode builds the model once from
    the parameters set so far; reading an input does not."""
    s = _Toy()
    s._enter_initialization()
    assert s.get_values("Real", [0]) == [0.0] and s.builds == 0
    assert s.get_values("Real", [1]) == [0.0] and s.builds == 1
    s._exit_initialization()
    assert s.builds == 1


def test_state_envelope_round_trips_into_a_fresh_instance():
    """state -> bytes -> a fresh instance's restore continues exactly as the original; the
    envelope holds the values, the flags and the model's state under MODEL_STATE_KEY."""
    a = _started()
    for u in (1.0, 2.0):
        a.set_values("Real", [0], [u])
        a.step()
    data = a.state_to_bytes(a.state())
    env = json.loads(data)
    assert set(env) == {"values", "initialized", "params_dirty", "gain"}
    assert env["values"]["Real"] == [2.0, 6.001, 3.0] and env["values"]["Integer"] == [1]
    first = [a.step() for _ in range(3)]
    b = _Toy()
    b.restore(b.state_from_bytes(data))
    assert b._initialized and b._model.k == 3.0
    assert [b.step() for _ in range(3)] == first


@pytest.mark.parametrize("data, reason", [
    (b"\xff", "is not Toy JSON"),
    (b'{"values": {}}', "lacks the Toy fields"),
])
def test_bad_state_bytes_are_refused_at_restore(data, reason):
    """Bytes that are not a Toy envelope deserialise without raising and make restore raise
    StateError with the reason."""
    s = _Toy()
    state = s.state_from_bytes(data)
    with pytest.raises(StateError, match=reason):
        s.restore(state)
