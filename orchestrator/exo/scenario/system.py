"""A mutable description of a co-simulation system, assembled before the master is built."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from orchestrator.cosim.component import Component
from orchestrator.cosim.connections import Connection, parse_connection
from orchestrator.cosim.master import Master, MasterConfig

__all__ = ["SystemBuilder"]


@dataclass
class SystemBuilder:
    """Components (in stepping order), connections, start values, stop signals, records.

    Extensions edit it in their ``build`` hook; :meth:`master` then checks everything at once.
    """

    components: list[Component] = field(default_factory=list)
    connections: list[Connection] = field(default_factory=list)
    start_values: dict[str, dict[str, object]] = field(default_factory=dict)
    stop_signals: dict[str, str] = field(default_factory=dict)
    record: list[str] | None = None

    def names(self) -> list[str]:
        """Component names in stepping order."""
        return [c.name for c in self.components]

    def component(self, name: str) -> Component:
        """The component called ``name`` (``KeyError`` if there is none)."""
        for c in self.components:
            if c.name == name:
                return c
        raise KeyError(f"no component named {name!r} (have {', '.join(self.names())})")

    def add(self, component: Component, *, before: str | None = None,
            after: str | None = None) -> Component:
        """Insert a component at the end, or before/after the named one; returns it."""
        if before is not None:
            self.components.insert(self.names().index(before), component)
        elif after is not None:
            self.components.insert(self.names().index(after) + 1, component)
        else:
            self.components.append(component)
        return component

    def connect(self, src: str, dst: str) -> None:
        """Add ``src -> dst`` (``comp.var`` names)."""
        self.connections.append(parse_connection((src, dst)))

    def source_of(self, dst: str) -> str | None:
        """The output feeding input ``dst``, or ``None``."""
        for c in self.connections:
            if c.dst == dst:
                return c.src
        return None

    def reroute(self, dst: str, new_src: str) -> str | None:
        """Feed input ``dst`` from ``new_src`` instead; returns the old source (or None)."""
        old = None
        kept = []
        for c in self.connections:
            if c.dst == dst:
                old = c.src
            else:
                kept.append(c)
        self.connections = kept + [parse_connection((new_src, dst))]
        return old

    def insert_between(self, pairs: Sequence[tuple[str, str, str]]) -> None:
        """For each ``(dst, new_in, new_out)``: ``old_src -> new_in`` and ``new_out -> dst``.

        Puts a block (already added) in the path of existing connections, e.g.
        ``("controller.y_ref[1]", "stab.q_in[1]", "stab.q_out[1]")``.
        """
        for dst, new_in, new_out in pairs:
            old = self.reroute(dst, new_out)
            if old is not None:
                self.connect(old, new_in)

    def master(self, config: MasterConfig) -> Master:
        """Build the master (checks all names, causalities and types together)."""
        return Master(self.components, self.connections, config=config,
                      start_values=self.start_values, record=self.record,
                      stop_signals=self.stop_signals)

    def free(self) -> None:
        """Free every component (when the master is never built or run)."""
        for c in self.components:
            try:
                c.free()
            except Exception:  # noqa: BLE001, S110 (best effort on an already failing path)
                pass
