"""The io layer: matrices and formulas in and out, knowing nothing of vehicles.

====================  ==============================================================
:mod:`.formula`       the restricted formula grammar (no eval, no sympify of user text)
:mod:`.matrixfile`    matrices from a paper or another program (JSON, TOML)
:mod:`.formats`       text, JSON, LaTeX and HTML renderers of matrices and systems
====================  ==============================================================
"""
