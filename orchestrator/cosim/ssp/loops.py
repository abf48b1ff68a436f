"""Algebraic loops: cycles of connections through outputs with direct feedthrough.

Graph over ``component.variable`` nodes: an edge for every connection (output -> input)
and, inside an FMU, from an input to every output that depends on it directly
(``ModelStructure/Outputs``: a listed ``dependencies`` attribute is exact; a missing one, or
an output not listed, depends on every input). A fixed-step master cannot solve a cycle.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from fmpy.model_description import ModelDescription

__all__ = ["feedthrough", "find_cycle"]


def feedthrough(md: ModelDescription) -> dict[str, set[str]]:
    """Inputs each output depends on directly, by name."""
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    listed = {u.variable.name: u for u in md.outputs}
    out: dict[str, set[str]] = {}
    for v in md.modelVariables:
        if v.causality != "output":
            continue
        u = listed.get(v.name)
        if u is None or u.dependencies is None:
            out[v.name] = set(inputs)
        else:
            out[v.name] = {d.name for d in u.dependencies if d.causality == "input"}
    return out


def find_cycle(models: Mapping[str, ModelDescription],
               connections: Sequence[tuple[str, str]]) -> list[str] | None:
    """A cycle as a list of ``comp.var`` nodes (first == last), or ``None``.

    Parameters
    ----------
    models : mapping
        Model description of every component by name.
    connections : sequence of (src, dst)
        ``("comp.output", "comp.input")`` pairs.
    """
    graph: dict[str, list[str]] = {}
    for src, dst in connections:
        graph.setdefault(src, []).append(dst)
    for comp, md in models.items():
        for out, ins in feedthrough(md).items():
            for i in ins:
                graph.setdefault(f"{comp}.{i}", []).append(f"{comp}.{out}")
    state: dict[str, int] = {}  # 1 on the stack, 2 done
    for start in list(graph):
        if state.get(start):
            continue
        stack: list[tuple[str, int]] = [(start, 0)]
        path: list[str] = [start]
        state[start] = 1
        while stack:
            node, i = stack[-1]
            nxt = graph.get(node, [])
            if i < len(nxt):
                stack[-1] = (node, i + 1)
                n = nxt[i]
                if state.get(n) == 1:
                    return path[path.index(n):] + [n]
                if not state.get(n):
                    state[n] = 1
                    stack.append((n, 0))
                    path.append(n)
            else:
                state[node] = 2
                stack.pop()
                path.pop()
    return None
