"""Gear calculator: the numbers of ``locodyn gear tvms --json``."""

import json
from typing import Any, Dict

from . import _native
from ._calc import arrays, clean, dumps

__all__ = ["tvms"]


def tvms(**kwargs: Any) -> Dict[str, Any]:
    """Time-varying mesh stiffness of a spur pair over its mesh cycle (potential-energy method
    with the Sainsot fillet-foundation term), its contact ratio and the ISO 6336-1 method B
    cross-check. Keyword arguments are the CLI's flags with underscores and their units in the
    name (``module_mm``, ``teeth_pinion``, ``teeth_gear``, ``pressure_angle_deg``,
    ``face_width_mm``, ``speed_kmh``, ``pinion_torque_nm``, ...; defaults: the locomotive's gear).

    Returns the summary ``--json`` prints (without ``out_dir``), with the mesh-stiffness table
    of tvms.csv under ``"table"`` as numpy arrays (``time_s``, ``stiffness_n_m``,
    ``pair_n_m`` with one column per tooth pair, ...).
    """
    summary, table = _native.gear_tvms(dumps(clean(kwargs)))
    out = json.loads(summary)
    out["table"] = arrays(json.loads(table))
    return out
