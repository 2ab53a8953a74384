"""The io layer: matrices and formulas in and out, knowing nothing of vehicles.

======================  ==============================================================
:mod:`.formula`         the restricted formula grammar (no eval, no sympify of user text)
:mod:`.formula_syntax`  its tokens and parser; exact numbers
:mod:`.formula_limits`  what a formula would expand to, bounded before sympy sees it
:mod:`.matrixfile`      matrices from a paper or another program, in any format below
:mod:`.matrixkeys`      a matrices file's keys validated: shapes, names, entries, limits
:mod:`.matrixtype`      the ``MatrixFile`` type, and its rows in a vehicle's order
:mod:`.latex`           matrices in LaTeX as this program and papers write them
:mod:`.latexentry`      one LaTeX entry in the paper's notation, read into a formula
:mod:`.exports`         ``.npz``, ``.mat`` and CSV files of matrices, both ways
:mod:`.matlab`          a bounded reader of MATLAB 5/7 files (scipy's can crash on bad ones)
:mod:`.formats`         text, JSON, LaTeX and HTML renderers of matrices and systems
======================  ==============================================================
"""
