from typing import Literal

ImageObjectChannels = Literal[1, 3, 4]

IMAGE_OBJECT_CHANNELS_VALUES: set[ImageObjectChannels] = { 1, 3, 4,  }

def check_image_object_channels(value: int) -> ImageObjectChannels:
    if value in IMAGE_OBJECT_CHANNELS_VALUES:
        return value
    raise TypeError(f"Unexpected value {value!r}. Expected one of {IMAGE_OBJECT_CHANNELS_VALUES!r}")
