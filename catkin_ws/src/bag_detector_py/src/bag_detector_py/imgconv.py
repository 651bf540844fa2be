"""sensor_msgs/Image fields <-> RGB numpy, without ROS or cv_bridge (unit-testable)."""
import numpy as np

from .yolo import InputImageError

_CHANNELS = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1}
SUPPORTED_ENCODINGS = tuple(_CHANNELS)


def image_to_rgb(data, width, height, encoding, step):
    """Raw image bytes -> HxWx3 uint8 RGB (a copy). Raises InputImageError on an
    unsupported encoding, an empty image or a buffer that does not match its size."""
    if encoding not in _CHANNELS:
        raise InputImageError("unsupported image encoding %r (supported: %s)" % (encoding, ", ".join(SUPPORTED_ENCODINGS)))
    if width <= 0 or height <= 0:
        raise InputImageError("empty image (%dx%d)" % (width, height))
    ch = _CHANNELS[encoding]
    if step < width * ch:
        raise InputImageError("step %d is smaller than width*channels = %d" % (step, width * ch))
    buf = np.frombuffer(data, np.uint8)
    if buf.size < step * height:
        raise InputImageError("image data has %d bytes, expected step*height = %d" % (buf.size, step * height))
    a = buf[:step * height].reshape(height, step)[:, :width * ch].reshape(height, width, ch)
    if encoding == "rgb8":
        return a.copy()
    if encoding == "bgr8":
        return a[..., ::-1].copy()
    if encoding == "rgba8":
        return a[..., :3].copy()
    if encoding == "bgra8":
        return a[..., 2::-1].copy()
    return np.repeat(a, 3, axis=2)
