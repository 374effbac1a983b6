from typing import Literal

PolygonMorph = Literal['arap', 'intrinsic', 'linear']

POLYGON_MORPH_VALUES: set[PolygonMorph] = { 'arap', 'intrinsic', 'linear',  }

def check_polygon_morph(value: str) -> PolygonMorph:
    if value in POLYGON_MORPH_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {POLYGON_MORPH_VALUES!r}")
