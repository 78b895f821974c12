"""Dataset loaders yielding one :class:`Sample` type: R3D, CubiCasa5K and synthetic plans."""

from .sample import Sample
from .r3d import R3D
from .cubicasa import CubiCasa5K
from .synthetic import SyntheticPlans
from .cvcfp import CVCFP

__all__ = ["Sample", "R3D", "CubiCasa5K", "CVCFP", "SyntheticPlans", "open_dataset"]


def open_dataset(spec: str, *, split: str = "train"):
    """Open ``r3d:PATH``, ``cubicasa:PATH``, ``cvc-fp:PATH`` or ``synth:PATH`` (a folder written by
    ``floortopo synth``); ``split`` applies to R3D (train, test) and CVC-FP (all, train, val)."""
    from ..errors import UnknownComponentError

    kind, _, path = spec.partition(":")
    loaders = {"r3d": lambda: R3D(path, split=split), "cubicasa": lambda: CubiCasa5K(path),
               "synth": lambda: SyntheticPlans(path),
               "cvc-fp": lambda: CVCFP(path, split=split)}
    if kind not in loaders:
        raise UnknownComponentError("dataset kind", kind, loaders)
    return loaders[kind]()
