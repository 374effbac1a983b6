from typing import Literal

Interpolation = Literal['catmull_rom', 'linear']

INTERPOLATION_VALUES: set[Interpolation] = { 'catmull_rom', 'linear',  }

def check_interpolation(value: str) -> Interpolation:
    if value in INTERPOLATION_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {INTERPOLATION_VALUES!r}")
