"""boxgrasp: grasp planning for soft hands by bounding-box decomposition, numpy in and numpy
out. The functions and classes are the Rust extension's (`boxgrasp.boxgrasp`); `boxgrasp.ray`
labels datasets on a Ray cluster."""

from .boxgrasp import *  # noqa: F401,F403
from .boxgrasp import __version__  # noqa: F401
from . import boxgrasp as _extension

__doc__ = _extension.__doc__ or __doc__
if hasattr(_extension, "__all__"):
    __all__ = _extension.__all__
