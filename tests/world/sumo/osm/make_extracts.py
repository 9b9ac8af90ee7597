"""Write the two small OpenStreetMap extracts the tests import (hand-made here, not downloaded):
a 3 x 3 grid of residential streets 110 m apart, a signalised centre junction and a building in
each of the four blocks; ``grid_tagged.osm`` tags sidewalks and the signal's crossing,
``grid_untagged.osm`` tags neither (netconvert guesses them).

    python tests/world/sumo/osm/make_extracts.py tests/world/sumo/osm
"""

from __future__ import annotations

import sys
from pathlib import Path

LAT0, LON0 = 48.1000, 11.5000
DLAT, DLON = 0.00099, 0.00148  # about 110 m each way at 48 deg north
STREET = ('<tag k="highway" v="residential"/>', '<tag k="maxspeed" v="30"/>')
SIDEWALKS = '<tag k="sidewalk" v="both"/>'
SIGNAL = '<tag k="highway" v="traffic_signals"/>'
SIGNAL_CROSSING = '<tag k="crossing" v="traffic_signals"/>'


def _node(nid: int, lat: float, lon: float, tags: str = "") -> str:
    return f'  <node id="{nid}" lat="{lat:.7f}" lon="{lon:.7f}" version="1">{tags}</node>'


def _way(wid: int, refs: list[int], tags: str) -> str:
    nds = "".join(f'<nd ref="{r}"/>' for r in refs)
    return f'  <way id="{wid}" version="1">{nds}{tags}</way>'


def grid(tagged: bool) -> str:
    """The extract's XML."""
    nodes, ways, ids = [], [], {}
    for i in range(3):
        for j in range(3):
            ids[i, j] = len(ids) + 1
            tags = (SIGNAL + (SIGNAL_CROSSING if tagged else "")) if (i, j) == (1, 1) else ""
            nodes.append(_node(ids[i, j], LAT0 + i * DLAT, LON0 + j * DLON, tags))
    street = "".join(STREET) + (SIDEWALKS if tagged else "")
    for k in range(3):
        ways.append(_way(100 + k, [ids[k, j] for j in range(3)], street))
        ways.append(_way(110 + k, [ids[i, k] for i in range(3)], street))
    nid = 100
    for bi in range(2):
        for bj in range(2):
            lat, lon = LAT0 + (bi + 0.2) * DLAT, LON0 + (bj + 0.2) * DLON
            corners = [(0, 0), (0, 0.6), (0.6, 0.6), (0.6, 0)]
            first = nid
            for a, b in corners:
                nodes.append(_node(nid, lat + a * DLAT, lon + b * DLON))
                nid += 1
            building = '<tag k="building" v="yes"/>'
            ways.append(_way(200 + 2 * bi + bj, [*range(first, nid), first], building))
    bounds = (
        f'  <bounds minlat="{LAT0 - 0.0002:.7f}" minlon="{LON0 - 0.0003:.7f}" '
        f'maxlat="{LAT0 + 2 * DLAT + 0.0002:.7f}" maxlon="{LON0 + 2 * DLON + 0.0003:.7f}"/>'
    )
    head = '<?xml version="1.0" encoding="UTF-8"?>\n'
    head += '<osm version="0.6" generator="asildrive tests (hand-made)">\n'
    return head + "\n".join([bounds, *nodes, *ways]) + "\n</osm>\n"


def main(folder: Path) -> None:
    (folder / "grid_tagged.osm").write_text(grid(True))
    (folder / "grid_untagged.osm").write_text(grid(False))


if __name__ == "__main__":
    main(Path(sys.argv[1]))
