from typing import Literal

Kind = Literal['image', 'mesh', 'polygon', 'vector']

KIND_VALUES: set[Kind] = { 'image', 'mesh', 'polygon', 'vector',  }

def check_kind(value: str) -> Kind:
    if value in KIND_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {KIND_VALUES!r}")
