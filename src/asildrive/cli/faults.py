"""``asildrive fault-suite``: the fault-injection suite (see ``evaluation/faults``)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import out
from asildrive.cli.options import AddressOpt, ExecutorOpt, JobsOpt, where


def register(app: typer.Typer) -> None:
    app.command("fault-suite")(fault_suite)


def fault_suite(
    out_dir: Annotated[Path, typer.Option("--out", help="Folder for faults.json and table.md.")],
    scenarios: Annotated[
        str | None,
        typer.Option(help="Comma-separated suite scenarios (default: all of them)."),
    ] = None,
    faults: Annotated[
        str | None, typer.Option(help="Comma-separated faults (default: the whole catalogue).")
    ] = None,
    seed: Annotated[int, typer.Option(help="The seed of every cell.")] = 1,
    policies: Annotated[
        Path, typer.Option(help="PPO policies (curve/, speed/) of the checkpoint faults.")
    ] = Path("results/policies"),
    traces: Annotated[
        bool, typer.Option("--traces", help="Keep every cell's trace (failing cells keep theirs).")
    ] = False,
    jobs: JobsOpt = None,
    executor: ExecutorOpt = "local",
    address: AddressOpt = None,
) -> None:
    """Every fault on every scenario: collisions, red lights, time to safe state, recovery."""
    from asildrive.cli.benchmark import _provenance
    from asildrive.evaluation.faults import report
    from asildrive.evaluation.faults.catalogue import FAULTS, SCENARIOS, FaultSuiteError, choose
    from asildrive.evaluation.faults.suite import run_suite

    chosen_scenarios = choose(scenarios, SCENARIOS, "scenario")
    chosen_faults = choose(faults, FAULTS, "fault")
    if out_dir.exists() and not out_dir.is_dir():
        raise FaultSuiteError(f"--out {out_dir} is a file, not a folder")
    strategies = {FAULTS[f].strategy for f in chosen_faults} - {"base"}
    missing = [
        c
        for c in ("curve", "speed")
        if c in strategies and not (policies / c / "policy.npz").is_file()
    ]
    if missing:
        raise FaultSuiteError(
            f"the checkpoint faults need trained policies: no {missing[0]}/policy.npz under "
            f"{policies} (give --policies, or leave those faults out)"
        )
    batch = where(executor, jobs, address)
    provenance = _provenance()
    cells = run_suite(
        out_dir,
        chosen_scenarios,
        chosen_faults,
        seed=seed,
        where=batch,
        policies=policies.resolve(),
        keep_traces=traces,
    )
    doc = report.document(cells, chosen_scenarios, chosen_faults, seed, provenance)
    report.write(out_dir, doc)
    t = doc["totals"]
    out.print(
        f"{t['passed']} of {t['cells']} cells pass ({t['failed']} fail, {t['errors']} errors); "
        f"faults.json and table.md in {out_dir}"
    )
    for cell in cells:
        if not cell.get("pass"):
            out.print(f"FAIL {cell['fault']} on {cell['scenario']}: {cell.get('cause')}")
