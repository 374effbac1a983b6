from typing import Literal

Distance = Literal['l1', 'l2']

DISTANCE_VALUES: set[Distance] = { 'l1', 'l2',  }

def check_distance(value: str) -> Distance:
    if value in DISTANCE_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {DISTANCE_VALUES!r}")
