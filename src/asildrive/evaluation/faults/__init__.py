"""The fault-injection suite (``asildrive fault-suite``, issue 15): ``catalogue`` (the faults and
the suite's scenarios), ``inject`` (how each fault is injected without touching the orchestrator),
``metrics`` (a cell's metrics from its trace), ``suite`` (the cells on the batch executor) and
``report`` (``faults.json`` and ``table.md``)."""
