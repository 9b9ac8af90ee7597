"""``asildrive scenario``: scenarios in ASAM OpenSCENARIO (import a .xosc, export a template)."""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Annotated

import typer

from asildrive.cli.app import err, out

scenario_app = typer.Typer(
    no_args_is_help=True, help="Scenarios in OpenSCENARIO 1.3: import a .xosc, export a template."
)


def register(app: typer.Typer) -> None:
    app.add_typer(scenario_app, name="scenario")


@scenario_app.command("import")
def scenario_import(
    source: Annotated[Path, typer.Argument(help="An OpenSCENARIO file (.xosc).")],
    out_file: Annotated[
        Path | None, typer.Option("--out", help="The scenario YAML to write (default: stdout).")
    ] = None,
    category: Annotated[
        str | None, typer.Option(help="The scenario category (default: read from the content).")
    ] = None,
) -> None:
    """Read an OpenSCENARIO file into our scenario YAML (``run --scenario FILE.yaml``)."""
    import yaml

    from asildrive.world.scenario import ScenarioError, parse_scenario_text
    from asildrive.world.xosc.read import import_scenario

    if category is not None:
        from asildrive.messages import ScenarioCategory

        valid = [c.value for c in ScenarioCategory]
        if category not in valid:
            raise ScenarioError(f"unknown category {category!r} (choose from: {', '.join(valid)})")
    data, notes = import_scenario(source, category)
    if data.get("network") and out_file is not None:
        data["network"] = os.path.relpath(data["network"], out_file.resolve().parent)
    header = f"# imported from {source} by asildrive scenario import\n" + "".join(
        f"# note: {n}\n" for n in notes
    )
    text = header + yaml.safe_dump(data, sort_keys=False)
    parse_scenario_text(text, str(out_file or source.with_suffix(".yaml")))  # it must load
    if out_file is None:
        sys.stdout.write(text)  # the YAML as is (the notes are its comments)
        return
    for note in notes:
        err.print(f"note: {note}", markup=False, highlight=False, soft_wrap=True)
    out_file.parent.mkdir(parents=True, exist_ok=True)
    out_file.write_text(text, encoding="utf-8")
    out.print(
        f"wrote {out_file}; run it: asildrive run --scenario {out_file} --out RUN", soft_wrap=True
    )


@scenario_app.command("export")
def scenario_export(
    name: Annotated[str, typer.Argument(help="A named scenario (asildrive scenarios).")],
    out_file: Annotated[Path, typer.Option("--out", help="The .xosc file to write.")],
    seed: Annotated[int, typer.Option(help="The seed the template is resolved for.")] = 0,
    net: Annotated[Path | None, typer.Option(help="Another SUMO network (.net.xml).")] = None,
) -> None:
    """Write a scenario, as a seed resolves it, as OpenSCENARIO 1.3 with its road network as
    OpenDRIVE beside it."""
    from asildrive.errors import UserError
    from asildrive.world.factory import check_world
    from asildrive.world.scenario import load_scenario
    from asildrive.world.xosc.write import export_scenario

    if out_file.suffix != ".xosc":
        raise UserError(f"--out must be a .xosc file, got {out_file}")
    check_world(net=net)
    load_scenario(name, seed)
    written = export_scenario(name, seed, out_file, net)
    out.print(f"wrote {written['xosc']} and its road network {written['xodr']}")
