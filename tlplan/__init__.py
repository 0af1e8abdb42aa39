"""tlplan: A*-based temporal-logic path planning with relaxation preferences.

Layers (data flows one way):
``problem`` (YAML -> validated problem) -> ``env`` (transition systems) and
``logic``/``relax`` (DFA, WFSE, relaxed specification automaton) -> ``search``
(engines and heuristics) -> ``report`` (JSON, tables, plots).
"""

__version__ = "0.1.0"
