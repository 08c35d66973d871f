"""Maps of a compressor or turbine group: loaded once, scaled to each instance's design point.

An element's `map` parameter is a library map name (library/maps/<name>.yaml, docs/maps.md) or a
path to a map file. Each instance gets a ScaledMap from its design values (closed-form scalars,
hitecc.library.maps.design_scalars); instances are evaluated one map at a time (a group has a
handful of turbomachines, each on its own map), with all the arrays of that map's instances.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hitecc.errors import InputError, did_you_mean
from hitecc.library.gas.thermo.memo import Memo
from hitecc.library.maps import ScaledMap, SubIdleExtension, design_scalars, library_map, load_map
from hitecc.library.maps.mapfile import LIBRARY


def _map_path(group, i: int, kind: str) -> Path:
    name = str(group.params["map"][i])
    if "/" in name or name.endswith(".yaml"):
        return Path(name)
    path = library_map(name)
    if not path.is_file():
        known = sorted(p.stem for p in LIBRARY.glob("*.yaml"))
        hint = did_you_mean(name, known)
        raise group.error(i, f"no library map {name!r}" + (f" (did you mean {hint[0]!r}?)" if hint else ""),
                          param="map", allowed=", ".join(known) + ", or a path to a map file") from None
    return path


MAP_PARAMS_DOC = """map (library name or file), design_flow [kg/s] (corrected flow at the design point), design_PR,
design_eff, design_speed [rad/s] (mechanical speed at the design point), design_Tt [K] (inlet total temperature
there: the corrected-speed reference), map_speed, map_line (the map point the design sits at; 0: the file's)"""


DESIGN_KEYS = ("design_flow", "design_PR", "design_eff", "map_speed", "map_line")


# maps already read, by file and its size and modification time: a file names its element only in its errors,
# and a file that loaded once loads the same for every element (a batched Jacobian's replica builds the
# network's groups again: hitecc.assembly.replica)
_loaded_maps: dict[tuple, object] = {}


def _loaded_map(path: Path, element: str):
    stat = Path(path).stat()
    key = (str(Path(path).resolve()), stat.st_size, stat.st_mtime_ns)
    pmap = _loaded_maps.get(key)
    if pmap is None:
        pmap = _loaded_maps[key] = load_map(path, element=element)
    return pmap


def _scaled_map(group, i: int, spec, kind: str, path: Path) -> ScaledMap:
    """Instance i's map scaled to its design values (closed-form scalars); located errors."""
    p = group.params
    pmap = _loaded_map(path, spec.path)
    if pmap.kind != kind:
        raise group.error(i, f"map {pmap.name} is a {pmap.kind} map; this element needs a {kind} map",
                          param="map")
    speed_map = float(p["map_speed"][i]) or None
    line_map = float(p["map_line"][i]) or None
    try:
        scalars = design_scalars(pmap, Nc=1.0, Wc=float(p["design_flow"][i]), eff=float(p["design_eff"][i]),
                                 PR=float(p["design_PR"][i]), speed_map=speed_map, line_map=line_map,
                                 element=spec.path)
    except InputError as exc:
        where = "map_speed" if "map point" in exc.message and spec.param_locations.get("map_speed") else \
            "map_line" if "map point" in exc.message and spec.param_locations.get("map_line") else "design_flow"
        raise group.error(i, exc.message.split(": ", 1)[-1], param=where) from None
    return ScaledMap(pmap, scalars)


def scaled_maps(group, kind: str, params_fixed: bool = False) -> list[tuple[ScaledMap, np.ndarray]]:
    """(scaled map, instance indices) per distinct map and design point of the group (cached; with
    `params_fixed`, no design point varies the group's parameters, so the cache needs no check)."""
    cached = group.cache.get("maps")
    if cached is not None and params_fixed:
        return cached[1]
    # the design values may be varied by a design-point solve: the scalars follow them
    p = group.params
    key_all = [np.asarray(p[k], dtype=float).tolist() for k in DESIGN_KEYS]
    cached = group.cache.get("maps")
    if cached is not None and cached[0] == key_all:
        return cached[1]
    by_key: dict[tuple, list[int]] = {}
    scaled: dict[tuple, ScaledMap] = {}
    # one ScaledMap per (map file, design values), kept across rebuilds: a finite-difference column that
    # moves one instance's design value (a design solve's, or one copy's of a batched Jacobian:
    # hitecc.assembly.replica) rebuilds that instance's scalars only
    known = group.cache.setdefault("scaled_by_design", {})
    if len(known) > 4 * group.n + 64:
        known.clear()
    paths = group.cache.get("map_paths")
    if paths is None:  # a map name is a string parameter: no design solve varies it
        paths = group.cache["map_paths"] = [_map_path(group, i, kind) for i in range(group.n)]
    for i, spec in enumerate(group.specs):
        path = paths[i]
        design_values = tuple(float(p[k][i]) for k in DESIGN_KEYS)
        smap = known.get((str(path), design_values))
        if smap is None:
            smap = known[(str(path), design_values)] = _scaled_map(group, i, spec, kind, path)
        key = (str(path), smap.scalars)
        by_key.setdefault(key, []).append(i)
        scaled[key] = smap
    found = [(scaled[k], np.array(idx)) for k, idx in by_key.items()]
    group.cache["maps"] = (key_all, found)
    return found


# map values per (scaled map, exact bytes of speed and line): a finite-difference column that moves a
# pressure or the flow but neither the corrected speed nor the map line reuses them (the same numbers
# as a fresh evaluation; library/gas/thermo/memo.py). The key holds the ScaledMap itself, so a map
# rebuilt for new design values is a new key.
_map_memo = Memo(64)
MAP_FIELDS = ("flow", "PR", "eff", "outside_speed", "outside_line")


def _map_values(smap: ScaledMap, speed: np.ndarray, line: np.ndarray) -> tuple[np.ndarray, ...]:
    speed = np.asarray(speed, dtype=float)
    line = np.asarray(line, dtype=float)
    key = (smap, speed.tobytes() + line.tobytes())  # exact: two 1-d arrays of one length
    found = _map_memo.get(key)
    if found is None:
        found = smap.values(speed, line)
        for x in found:
            x.flags.writeable = False  # shared by the evaluations that hit this entry
        _map_memo.put(key, found)
    return found


def evaluate_maps(group, kind: str, speed: np.ndarray, line: np.ndarray,
                  params_fixed: bool = False) -> dict[str, np.ndarray]:
    """Scaled map values per instance (flow, PR, eff) and the off-map distances (for a group on one map, the
    memo's read-only arrays)."""
    found = scaled_maps(group, kind, params_fixed)
    if len(found) == 1 and found[0][1].size == group.n:  # one map for the whole group: its values as they are
        return dict(zip(MAP_FIELDS, _map_values(found[0][0], speed, line), strict=True))
    n = group.n
    out = {k: np.empty(n) for k in MAP_FIELDS}
    for smap, idx in found:
        for k, values in zip(MAP_FIELDS, _map_values(smap, speed[idx], line[idx]), strict=True):
            out[k][idx] = values
    return out


# -- sub-idle extension of compressor maps (`sub_idle: true`; library/maps/subidle.py, docs/maps.md) ------------
SUB_IDLE_FIELDS = ("Wc", "PR", "eff_map", "map_weight", "dh_model", "torque_model")


def sub_idle_extensions_of(group, kind: str, cache_key: str, params: tuple[str, ...], build,
                           params_fixed: bool = False, error_params: tuple[str, ...] = ()) -> list:
    """(extension, instance indices) per scaled map and values of the extension's `params`, for the
    instances of a `kind` group with `sub_idle: true` (cached under `cache_key`, rebuilt with the scaled
    maps when a design solve moves the design values). build(scaled map, **values) makes one; its
    ValueError becomes a located error at the parameter of `error_params` it names (else sub_idle)."""
    found = scaled_maps(group, kind, params_fixed)
    cached = group.cache.get(cache_key)
    if cached is not None and cached[0] is found:
        return cached[1]
    p = group.params
    on = np.asarray(p["sub_idle"]) == "true"
    by_key: dict[tuple, list[int]] = {}
    for smap, idx in found:
        for i in idx[on[idx]]:
            by_key.setdefault((smap, *(float(p[k][i]) for k in params)), []).append(i)
    out = []
    for (smap, *values), idx in by_key.items():
        try:
            ext = build(smap, **dict(zip(params, values, strict=True)))
        except ValueError as exc:
            named = next((k for k in error_params if k in str(exc)), "sub_idle")
            raise group.error(idx[0], str(exc), param=named) from None
        out.append((ext, np.array(idx)))
    group.cache[cache_key] = (found, out)
    return out


def sub_idle_extensions(group, params_fixed: bool = False) -> list[tuple[SubIdleExtension, np.ndarray]]:
    """(SubIdleExtension, instance indices) per scaled map and extension parameters, for the compressors
    with `sub_idle: true`."""
    return sub_idle_extensions_of(
        group, "compressor", "sub_idle", ("zero_speed_loss", "sub_idle_blend"),
        lambda smap, zero_speed_loss, sub_idle_blend: SubIdleExtension(smap, blend=sub_idle_blend,
                                                                       zero_speed_loss=zero_speed_loss),
        params_fixed)


def evaluate_sub_idle(group, speed: np.ndarray, line: np.ndarray, at: dict[str, np.ndarray],
                      params_fixed: bool = False) -> dict[str, np.ndarray]:
    """Per instance: Wc, PR, eff_map (what the map share of the work divides by: the map's efficiency,
    floored smoothly at 0.1), map_weight s (1: the map alone), dh_model and torque_model (the similarity
    model's corrected enthalpy rise and its torque form). Instances without the extension keep their map
    values `at` (evaluate_maps) with weight 1."""
    n = group.n
    out = {"Wc": at["flow"].copy(), "PR": at["PR"].copy(), "eff_map": at["eff"].copy(), "map_weight": np.ones(n),
           "dh_model": np.zeros(n), "torque_model": np.zeros(n)}
    for ext, idx in sub_idle_extensions(group, params_fixed):
        values = ext.evaluate(speed[idx], line[idx])
        for k in SUB_IDLE_FIELDS:
            out[k][idx] = values[k]
    return out
