from typing import Literal

MeshMorph = Literal['arap', 'intrinsic', 'linear']

MESH_MORPH_VALUES: set[MeshMorph] = { 'arap', 'intrinsic', 'linear',  }

def check_mesh_morph(value: str) -> MeshMorph:
    if value in MESH_MORPH_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {MESH_MORPH_VALUES!r}")
