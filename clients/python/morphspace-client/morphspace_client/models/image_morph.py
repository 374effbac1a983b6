from typing import Literal

ImageMorph = Literal['linear', 'warp', 'warp_tps']

IMAGE_MORPH_VALUES: set[ImageMorph] = { 'linear', 'warp', 'warp_tps',  }

def check_image_morph(value: str) -> ImageMorph:
    if value in IMAGE_MORPH_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {IMAGE_MORPH_VALUES!r}")
