"""The names of the coefficient matrices, defined once for every layer above.

``M q'' + B q' + C q = F + Kh h + Bh h'`` (CONTRACT.md, C-1): the matrices in
that order, and the load vector's name.
"""

__all__ = ["MATRIX_NAMES", "SQUARE_NAMES", "LOAD_NAME"]

#: The coefficient matrices, in the order of C-1.
MATRIX_NAMES = ("M", "B", "C", "Kh", "Bh")
#: The square ones (coordinates by coordinates).
SQUARE_NAMES = ("M", "B", "C")
#: The load vector (the weights).
LOAD_NAME = "F"
