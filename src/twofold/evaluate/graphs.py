"""Cycles in small directed graphs: Boolean expressions, same-depth glue, overlap constraints."""

from __future__ import annotations

from collections.abc import Mapping, Sequence


def find_cycle(graph: Mapping[int, Sequence[tuple[int, int]]]) -> list[int] | None:
    """The labels of the edges along one cycle, in order, or None when the graph has no cycle.

    ``graph[v]`` lists the edges leaving node v as (target node, edge label).
    """
    state: dict[int, int] = {}  # 1 while on the current path, 2 when finished
    path_nodes: list[int] = []
    path_labels: list[int] = []

    def visit(v: int) -> list[int] | None:
        state[v] = 1
        path_nodes.append(v)
        for w, label in graph.get(v, ()):
            if state.get(w) == 1:
                return path_labels[path_nodes.index(w):] + [label]
            if w not in state:
                path_labels.append(label)
                found = visit(w)
                if found is not None:
                    return found
                path_labels.pop()
        path_nodes.pop()
        state[v] = 2
        return None

    for v in list(graph):
        if v not in state and (found := visit(v)) is not None:
            return found
    return None
