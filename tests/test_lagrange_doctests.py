"""The examples in lagrange's docstrings stay true."""

import doctest

import pytest

import lagrange.algebra
import lagrange.engine


@pytest.mark.parametrize("module", [lagrange.engine, lagrange.algebra], ids=lambda m: m.__name__)
def test_docstring_examples(module):
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0
