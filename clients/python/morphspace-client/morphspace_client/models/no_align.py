from typing import Literal

NoAlign = Literal['none']

NO_ALIGN_VALUES: set[NoAlign] = { 'none',  }

def check_no_align(value: str) -> NoAlign:
    if value in NO_ALIGN_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {NO_ALIGN_VALUES!r}")
