"""Axis names and values in words: the column headings, table cells and group titles of a
study's report and of ``swarmsearch study``'s table of cells."""

from __future__ import annotations

import json
from typing import Any


_LABELS = {
    "fleet.vehicles": "vehicles",
    "search.turn_range_deg": "heading changes",
    "search.tbhc_s": "TBHC",
    "sensor.pcc": "p",
    "sensor.detection_p": "P(detection)",
    "sensor.target_radius_m": "sensor radius",
    "sensor.target_radius_ft": "sensor radius",
    "sensor.obstacle_radius_m": "obstacle sensor radius",
    "mission.duration_s": "mission",
    "obstacles.count": "obstacles",
    "obstacles.shared_map": "shared obstacle map",
    "targets.memory": "target memory",
    "lane.zones": "zones",
    "lane.width_m": "lane width",
    "lane.width_ft": "lane width",
    "lane.length_m": "lane length",
    "lane.length_ft": "lane length",
    "fleet.search_speed_mps": "search speed",
    "failures.rate_per_h": "failures per hour",
    "failures.release_p": "P(launch failure)",
    "failures.on_failure": "failed vehicle",
    "failures.reporting": "finds reported",
    # land (kind = "land-puca")
    "targets.count": "targets",
    "avoidance.policy": "avoidance",
    "boundary.policy": "boundary",
    "boundary.reset_bias": "fence resets bias",
    "fleet.speed_mps": "speed",
    "field.side_m": "field side",
}


# V.B's names of the land field's fence handling (with its state-based avoidance: BRSB, SBSB)
_BOUNDARY = {"reflect": "boundary reflection (BR)", "state-based": "state-based boundary (SB)"}


def axis_label(path: str) -> str:
    """A short column heading for an axis (its dotted path when there is no better one)."""
    return _LABELS.get(path, path)


def _plain(value: Any) -> str:
    if isinstance(value, dict) and "policy" in value:
        # a [search] section given whole (the search-strategies study's axis): "levy (levy_mu 2, ...)"
        rest = ", ".join(f"{k} {_plain(v)}" for k, v in value.items() if k != "policy")
        return f"{value['policy']} ({rest})" if rest else str(value["policy"])
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, (int, str)):
        return str(value)
    return json.dumps(value)


def _duration(seconds: Any) -> str:
    if not isinstance(seconds, (int, float)) or isinstance(seconds, bool):
        return _plain(seconds)
    if seconds % 3600 == 0:
        return f"{seconds / 3600:g} h"
    if seconds % 60 == 0:
        return f"{seconds / 60:g} min"
    return f"{seconds:g} s"


def format_value(path: str, value: Any) -> str:
    """An axis value as a table cell: ``±90°``, ``9 s``, ``4 h``, ``0.7``..."""
    if path == "search.turn_range_deg" and isinstance(value, (int, float)):
        return f"±{value:g}°"
    if path == "search.tbhc_s" and isinstance(value, (int, float)):
        return f"{value:g} s"
    if path == "mission.duration_s":
        return _duration(value)
    if path.endswith("_m") and isinstance(value, (int, float)) and not isinstance(value, bool):
        return f"{value:g} m"
    if path.endswith("_ft") and isinstance(value, (int, float)) and not isinstance(value, bool):
        return f"{value:g} ft"
    if path.endswith("_mps") and isinstance(value, (int, float)) and not isinstance(value, bool):
        return f"{value:g} m/s"
    return _plain(value)


def vehicles_text(count: int) -> str:
    """``count`` and the noun in agreement: "1 vehicle", "30 vehicles"."""
    return f"{count} vehicle{'' if count == 1 else 's'}"


def describe(path: str, value: Any) -> str:
    """An axis value as words for a heading: ``25 vehicles``, ``4-hour mission``, ``p = 0.7``."""
    if path == "fleet.vehicles":
        return vehicles_text(value)
    if path == "targets.count":
        return f"{value} targets"
    if path == "boundary.policy" and value in _BOUNDARY:
        return _BOUNDARY[value]
    if path == "avoidance.policy" and isinstance(value, str):
        return f"{value} avoidance"
    if path == "obstacles.count":
        return "no obstacles" if value == 0 else f"{value} obstacles"
    if path == "obstacles.shared_map" and isinstance(value, bool):
        return "shared obstacle map" if value else "no shared obstacle map"
    if path == "mission.duration_s" and isinstance(value, (int, float)) and value % 3600 == 0:
        return f"{value / 3600:g}-hour mission"
    if path == "search.turn_range_deg":
        return f"heading changes {format_value(path, value)}"
    if path == "search.tbhc_s":
        return f"TBHC {format_value(path, value)}"
    if path == "sensor.pcc":
        return f"p = {format_value(path, value)}"
    return f"{axis_label(path)} {format_value(path, value)}"
