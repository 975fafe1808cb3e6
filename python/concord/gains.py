"""concord.gains: the typed gains of the gains contract (docs/gains_format.md).

``load(path)`` reads a gains file written by ``concord design -o`` (or by
``save``) with the one reader the command line uses, which re-checks the
certificate; it returns an ``IsmcGains`` (Chapter 2) or ``LqrConsensusGains``
(Chapter 6) and raises ValueError naming the field when the file is refused.
``save(gains, path)`` writes the same file, atomically.
"""

import os

from ._concord import gains as _g

IsmcGains = _g.IsmcGains
LqrConsensusGains = _g.LqrConsensusGains


def _path(path, name="path"):
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"{name} must be a str or os.PathLike, got {type(path).__name__}")
    return os.fspath(path)


def load(path):
    """Reads and re-checks a gains file; returns IsmcGains or LqrConsensusGains."""
    return _g._load(_path(path))


def save(gains, path):
    """Writes `gains` as a gains file at `path` (the command line's writer)."""
    path = _path(path)
    if isinstance(gains, IsmcGains):
        _g._save_ismc(gains, path)
    elif isinstance(gains, LqrConsensusGains):
        _g._save_lqr(gains, path)
    else:
        raise TypeError(f"gains must be IsmcGains or LqrConsensusGains, got {type(gains).__name__}")
