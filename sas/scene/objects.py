"""Reading a scene's ``[objects.*]`` tables: shapes, sizes, mass, colour and parts.

Each shape reads only its own size keys, so a key of another shape (``size_m`` on a
cylinder) is refused as unknown, like a typo. Sizes must be positive, a container's walls
thinner than half its size, and every number finite (:class:`sas.io.typed.Fields`).
"""

from __future__ import annotations

from typing import Any

from sas.io.typed import Fields
from sas.predicates.state import ShapeKind
from sas.scene.model import ObjectSpec, Part, Shape

#: The largest size (m), mass (kg) and density (kg/m³) a scene's object may have.
MAX_SIZE_M = 10.0
MAX_MASS_KG = 1000.0
MAX_DENSITY_KG_M3 = 100_000.0
MAX_COORDINATE_M = 100.0
#: Friction coefficients (sliding, torsional, rolling) lie in [0, 10].
MAX_FRICTION = 10.0


def read_object(name: str, spec: Fields) -> ObjectSpec:
    """The object ``name`` of table ``spec`` (every key checked, :meth:`Fields.done` called)."""
    shape = read_shape(spec) if spec.has("shape") else None
    at_m = (
        _pair(spec.numbers("at_m", 2, -MAX_COORDINATE_M, MAX_COORDINATE_M))
        if spec.has("at_m")
        else None
    )
    areas = spec.strings("areas", () if at_m is not None else None)
    if spec.has("mass_kg") and spec.has("density_kg_m3"):
        raise spec.error("give mass_kg or density_kg_m3, not both")
    mass = spec.number("mass_kg", 0.0, 0.0, MAX_MASS_KG, True) if spec.has("mass_kg") else None
    density = spec.number("density_kg_m3", 1000.0, 0.0, MAX_DENSITY_KG_M3, True)
    free = spec.flag("free", True)
    graspable = spec.flag("graspable", free)
    if graspable and not free:
        raise spec.error("a fixed object (free = false) cannot be graspable", "graspable")
    friction = (
        _triple(spec.numbers("friction", 3, 0.0, MAX_FRICTION)) if spec.has("friction") else None
    )
    obj = ObjectSpec(
        name,
        areas,
        shape,
        at_m,
        mass,
        density,
        _colour(spec, "colour"),
        free,
        graspable,
        spec.number("clearance_m", 0.0, 0.0, MAX_SIZE_M),
        friction,
        tuple(_part(part) for part in spec.table_list("parts")),
    )
    if obj.parts and shape is None:
        raise spec.error("parts need the object's own shape", "shape")
    names = [p.name for p in obj.parts]
    if len(set(names)) != len(names):
        raise spec.error(f"part names must differ, not {', '.join(names)}", "parts")
    spec.done()
    return obj


def read_shape(spec: Fields) -> Shape:
    """The shape of table ``spec``: its ``shape`` key and that shape's size keys."""
    kind = ShapeKind(spec.string("shape", None, tuple(k.value for k in ShapeKind)))
    if kind in (ShapeKind.CYLINDER, ShapeKind.PLATE):
        return Shape(kind, radius_m=_size(spec, "radius_m"), height_m=_size(spec, "height_m"))
    if kind is ShapeKind.SPHERE:
        return Shape(kind, radius_m=_size(spec, "radius_m"))
    size = _triple(spec.numbers("size_m", 3, 0.0, MAX_SIZE_M))
    for k, value in enumerate(size):
        if value <= 0.0:
            raise spec.error(f"size_m[{k}] must be positive, not {value:g}", "size_m")
    if kind is ShapeKind.BOX:
        return Shape(kind, size_m=size)
    wall = _size(spec, "wall_m")
    if wall >= min(size[0], size[1]) / 2 or wall >= size[2]:
        raise spec.error(f"walls {wall:g} m thick leave no room inside {list(size)}", "wall_m")
    return Shape(kind, size_m=size, wall_m=wall)


def _part(spec: Fields) -> Part:
    part = Part(
        spec.string("name"),
        read_shape(spec),
        _triple(spec.numbers("at_m", 3, -MAX_SIZE_M, MAX_SIZE_M))
        if spec.has("at_m")
        else (0.0, 0.0, 0.0),
        _colour(spec, "colour"),
        spec.flag("collides", True),
        spec.string("shown_by", ""),
    )
    spec.done()
    return part


def _size(spec: Fields, key: str) -> float:
    return spec.number(key, None, 0.0, MAX_SIZE_M, low_open=True)


def _colour(spec: Fields, key: str) -> tuple[float, float, float]:
    if not spec.has(key):
        return (0.5, 0.5, 0.5)
    return _triple(spec.numbers(key, 3, 0.0, 1.0))


def _pair(values: tuple[float, ...]) -> tuple[float, float]:
    return (values[0], values[1])


def _triple(values: tuple[float, ...]) -> tuple[float, float, float]:
    return (values[0], values[1], values[2])


def object_to_data(obj: ObjectSpec) -> dict[str, Any]:
    """``obj`` as the TOML table it is read from (defaults included)."""
    data: dict[str, Any] = {"areas": list(obj.areas)}
    if obj.at_m is not None:
        data["at_m"] = list(obj.at_m)
    if obj.shape is not None:
        data |= shape_to_data(obj.shape)
    if obj.mass_kg is not None:
        data["mass_kg"] = obj.mass_kg
    else:
        data["density_kg_m3"] = obj.density_kg_m3
    data |= {
        "colour": list(obj.colour),
        "free": obj.free,
        "graspable": obj.graspable,
        "clearance_m": obj.clearance_m,
    }
    if obj.friction is not None:
        data["friction"] = list(obj.friction)
    if obj.parts:
        data["parts"] = [
            {"name": p.name, **shape_to_data(p.shape), "at_m": list(p.at_m)}
            | {"colour": list(p.colour), "collides": p.collides}
            | ({"shown_by": p.shown_by} if p.shown_by else {})
            for p in obj.parts
        ]
    return data


def shape_to_data(shape: Shape) -> dict[str, Any]:
    """The keys of ``shape``."""
    data: dict[str, Any] = {"shape": shape.kind.value}
    if shape.kind in (ShapeKind.CYLINDER, ShapeKind.PLATE):
        return data | {"radius_m": shape.radius_m, "height_m": shape.height_m}
    if shape.kind is ShapeKind.SPHERE:
        return data | {"radius_m": shape.radius_m}
    data["size_m"] = list(shape.size_m)
    if shape.kind is ShapeKind.CONTAINER:
        data["wall_m"] = shape.wall_m
    return data
