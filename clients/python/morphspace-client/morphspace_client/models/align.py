from typing import Literal

Align = Literal['none', 'pca']

ALIGN_VALUES: set[Align] = { 'none', 'pca',  }

def check_align(value: str) -> Align:
    if value in ALIGN_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {ALIGN_VALUES!r}")
