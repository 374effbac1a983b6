from typing import Literal

AutoMethod = Literal['auto']

AUTO_METHOD_VALUES: set[AutoMethod] = { 'auto',  }

def check_auto_method(value: str) -> AutoMethod:
    if value in AUTO_METHOD_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {AUTO_METHOD_VALUES!r}")
