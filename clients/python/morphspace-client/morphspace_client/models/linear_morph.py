from typing import Literal

LinearMorph = Literal['linear']

LINEAR_MORPH_VALUES: set[LinearMorph] = { 'linear',  }

def check_linear_morph(value: str) -> LinearMorph:
    if value in LINEAR_MORPH_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {LINEAR_MORPH_VALUES!r}")
