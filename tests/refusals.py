"""The check every refusal test makes: the block raises camber.errors.InputError naming the field
at fault, and its 'allowed' text says what would have been accepted."""

from contextlib import contextmanager

import pytest

from camber.errors import InputError


@contextmanager
def refused(field, allowed=None):
    """The block raises an InputError whose ``field`` is ``field`` and, where ``allowed`` is
    given, whose ``allowed`` contains it; yields pytest's ExceptionInfo for further checks."""
    with pytest.raises(InputError) as info:
        yield info
    assert info.value.field == field
    if allowed is not None:
        assert allowed in info.value.allowed
