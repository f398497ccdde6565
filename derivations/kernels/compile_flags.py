"""Numba's compile flags hashed and compared without a property call per option.

Numba keys what it builds for each @overload function by the compile's flags (numba.core.targetconfig's
TargetConfig). Their hash is of their option names alone, the same for any flags of a class, so each lookup
compares flags by value, and each comparison builds both flags' values by one property call per option: a fifth
of a cold compile's time on the packets' kernel (py-spy's samples). ``install`` gives TargetConfig the same hash
and the same equality, from each flags' set values over its class's defaults, where they agree with Numba's own on
a probe (else it leaves Numba as it is).
"""

from numba.core import targetconfig
from numba.core.compiler import Flags

_defaults, _hashes = {}, {}


def _values(self):
    """TargetConfig.values: each option's value, the flags' own where set, else its default."""
    kind = type(self)
    if kind not in _defaults:
        _defaults[kind] = {name: option.default for name, option in kind.options.items()}
    values = dict(_defaults[kind])
    values.update(self._values)
    return values


def _hash(self):
    """TargetConfig.__hash__: of the sorted option names, as Numba's is (its sorted values dict is its keys)."""
    kind = type(self)
    if kind not in _hashes:
        _hashes[kind] = hash(tuple(sorted(kind.options)))
    return _hashes[kind]


def _equal(self, other):
    """TargetConfig.__eq__: the same values (``_values``)."""
    if not isinstance(other, targetconfig.TargetConfig):
        return NotImplemented
    return self is other or _values(self) == _values(other)


def _agrees():
    """Whether ``_values`` and ``_hash`` give Numba's own values and hash on flags with some options set."""
    probe = Flags()
    probe.nrt, probe.error_model = True, "numpy"
    kind = targetconfig.TargetConfig
    return _values(probe) == kind.values(probe) and _hash(probe) == kind.__hash__(probe)


def install():
    """TargetConfig's values, hash and equality replaced by ``_values``, ``_hash`` and ``_equal`` (once), where
    ``_agrees``."""
    kind = targetconfig.TargetConfig
    if kind.values is not _values and _agrees():
        kind.values, kind.__hash__, kind.__eq__ = _values, _hash, _equal
